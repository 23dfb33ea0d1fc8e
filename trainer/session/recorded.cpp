#include "trainer/session/recorded.hpp"

#include <pthread.h>
#include <signal.h>

#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <stdexcept>

#include "recordings/scenario/config_error.hpp"
#include "recordings/session/journal.hpp"
#include "recordings/session/output_policy.hpp"
#include "recordings/session/session_io.hpp"
#include "trainer/session/camera_sensor.hpp"
#include "trainer/session/optical_axes.hpp"
#include "trainer/session/pacer.hpp"
#include "trainer/session/plant.hpp"
#include "trainer/version/version.hpp"
#include "trainer/world/world.hpp"

namespace pav::trainer {
namespace {

// SIGINT / SIGTERM end the session cleanly: the StopOnSignal component polls this flag each control tick.
volatile std::sig_atomic_t g_signal = 0;
extern "C" void onSignal(int sig) {
  g_signal = sig;
}

/// Installs the handlers for its lifetime and puts back whatever was installed before (a test framework's, a
/// batch driver's).
class SignalScope {
 public:
  SignalScope() {
    g_signal = 0;
    struct sigaction on {};
    on.sa_handler = onSignal;
    sigemptyset(&on.sa_mask);
    sigaction(SIGINT, &on, &old_int_);
    sigaction(SIGTERM, &on, &old_term_);
  }
  ~SignalScope() {
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
  }
  SignalScope(const SignalScope&) = delete;
  SignalScope& operator=(const SignalScope&) = delete;

 private:
  struct sigaction old_int_ {
  }, old_term_{};
};

/// Ends the session at the first control tick after SIGINT / SIGTERM, and remembers which signal ended it
/// (one arriving after the last tick ends nothing: the session completed).
class StopOnSignal final : public SessionComponent {
 public:
  bool wantsStop() override {
    if (g_signal != 0 && stopped_by_ == 0) stopped_by_ = static_cast<int>(g_signal);
    return stopped_by_ != 0;
  }
  int stoppedBy() const { return stopped_by_; }

 private:
  int stopped_by_ = 0;
};

/// Every frame and event into the journal as it happens: a crash loses at most the unflushed tail.
class JournalWriter final : public SessionComponent {
 public:
  explicit JournalWriter(recordings::Journal& journal) : journal_(journal) {}
  void onFrame(const recordings::Frame& f) override { journal_.frame(f); }
  void onEvent(const recordings::Event& e) override { journal_.event(e); }

 private:
  recordings::Journal& journal_;
};

/// Counts the frames flown (the session does not hold them unless asked to).
class FrameCounter final : public SessionComponent {
 public:
  void onFrame(const recordings::Frame&) override { ++n_; }
  std::size_t count() const { return n_; }

 private:
  std::size_t n_ = 0;
};

/// Holds SIGINT and SIGTERM back while the finished session is assembled: a second Ctrl-C then takes effect
/// once the session is complete and its journal removed, instead of killing the process between the two
/// (which would leave a temporary file, and a journal that blocks the next run).
class HoldSignals {
 public:
  HoldSignals() {
    sigset_t set;
    sigemptyset(&set);
    sigaddset(&set, SIGINT);
    sigaddset(&set, SIGTERM);
    pthread_sigmask(SIG_BLOCK, &set, &old_);
  }
  ~HoldSignals() { pthread_sigmask(SIG_SETMASK, &old_, nullptr); }
  HoldSignals(const HoldSignals&) = delete;
  HoldSignals& operator=(const HoldSignals&) = delete;

 private:
  sigset_t old_{};
};

/// Waits for the wall clock after each frame. The wall clock decides when the next tick may run, never what
/// it computes.
class Pacing final : public SessionComponent {
 public:
  explicit Pacing(double speed) : pacer_(speed) {}
  void onFrame(const recordings::Frame& f) override { pacer_(f.t_s); }
  const RealTimePacer& pacer() const { return pacer_; }

 private:
  RealTimePacer pacer_;
};

void provenance(recordings::Session& s, const RecordedRequest& rq) {
  s.what_if = rq.what_if;
  s.pilot_script_path = rq.pilot_script_path;
  s.pilot_script_json = rq.pilot_script_json;
  s.participant_model = rq.participant_model;
  if (rq.lesson) {
    s.lesson_path = rq.lesson->spec().file;
    s.lesson_json = rq.lesson->spec().json;
  }
}

}  // namespace

std::string utcNow() {
  std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  if (const char* epoch = std::getenv("SOURCE_DATE_EPOCH"); epoch && *epoch) {
    char* end = nullptr;
    errno = 0;
    const long long v = std::strtoll(epoch, &end, 10);
    // Up to 9999-12-31T23:59:59Z: a larger value has no four-digit year (it printed -1126091476-01-00...).
    constexpr long long kLastSecond = 253402300799LL;
    if (*end == '\0' && errno == 0 && v >= 0 && v <= kLastSecond) {
      now = static_cast<std::time_t>(v);
    } else {
      std::fprintf(stderr,
                   "pavtrainer: warning: SOURCE_DATE_EPOCH = %.40s: not a number of seconds in [0, %lld] "
                   "(1970 to 9999): ignored, the clock stamps the session\n",
                   epoch, kLastSecond);
    }
  }
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

void stamp(recordings::Session& s, const SessionStamp& st, const std::string& created_utc) {
  s.software_version = kVersion;
  s.software_commit = kCommit;
  s.created_utc = created_utc;
  s.scenario_path = st.scenario_path;
  s.participant = st.participant;
  s.condition = st.condition;
  s.replay_of = st.replay_of;
  s.overrides = st.overrides;
  s.study = st.study;
}

RecordedResult runRecorded(const RecordedRequest& rq) {
  const recordings::Scenario& sc = rq.scenario;
  if (!rq.record_path.empty()) {
    // Before any work: an existing session or a crash's journal at the path is kept (unless overwrite).
    recordings::checkOutputs(
        {}, {{"record_path", rq.record_path, recordings::OutputKind::kSessionWithJournal}}, rq.overwrite);
  }
  requireVisibleObstacles(sc, rq.stamp.scenario_path);
  const World world = buildWorld(sc);
  const auto sensor = makeSensor(sc, world);
  // Before the journal: a component that cannot start (no display) refuses the run with nothing written.
  std::vector<SessionComponent*> world_components;
  if (rq.world_components) world_components = rq.world_components(sc, world);
  const std::string created = utcNow();

  std::vector<SessionComponent*> components;
  std::optional<recordings::Journal> journal;
  std::optional<JournalWriter> journal_writer;
  if (!rq.record_path.empty()) {
    auto header = sessionHeader(sc, rq.pilot, *sensor);
    stamp(header, rq.stamp, created);
    provenance(header, rq);
    journal.emplace(rq.record_path + ".journal", header);
    components.push_back(&journal_writer.emplace(*journal));
  }
  FrameCounter counter;
  components.push_back(&counter);
  components.insert(components.end(), rq.components.begin(), rq.components.end());
  components.insert(components.end(), world_components.begin(), world_components.end());
  std::optional<Pacing> pacing;
  if (rq.pace) components.push_back(&pacing.emplace(*rq.pace));
  StopOnSignal stop;
  std::optional<SignalScope> signals;
  if (rq.handle_signals) {
    signals.emplace();
    components.push_back(&stop);
  }

  RecordedResult out;
  if (rq.pilot) {
    OdePlant plant(sc, world);
    SessionParts parts{sc, world, *sensor, plant, rq.pilot, components};
    parts.keep_frames = rq.keep_frames;
    parts.end_on_collision = rq.end_on_collision;
    out.session = runSession(parts);
  } else {
    out.session = runOpticalAxes(sc, world, *sensor, components, rq.keep_frames);
  }
  out.frames = counter.count();
  out.signal = stop.stoppedBy();
  std::optional<HoldSignals> hold;
  if (rq.handle_signals && !rq.record_path.empty()) hold.emplace();  // before our handlers go
  signals.reset();
  if (pacing) {
    out.pace_overruns = pacing->pacer().overruns();
    out.pace_max_lag_s = pacing->pacer().maxLag_s();
  }
  stamp(out.session, rq.stamp, created);
  provenance(out.session, rq);
  if (rq.lesson) out.session.summary.lesson = rq.lesson->result(out.session.summary.status);
  if (!rq.record_path.empty()) {
    // The session file is assembled from the journal (frames) and the session (header, events, summary),
    // in pieces: memory does not grow with the session's length, and the bytes are writeSession's.
    journal->flush(true);
    recordings::writeSessionFromJournal(out.session, journal->path(), rq.record_path, out.frames);
    journal->finishAndRemove();  // the complete session supersedes the journal
  }
  return out;
}

}  // namespace pav::trainer
