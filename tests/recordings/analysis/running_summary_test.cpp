// The frame-by-frame summary (the one home of the metrics formulas; summarize folds it) against a reference
// written from docs/metrics.md over the whole span of frames, one quantity at a time, on hand-built traces, a
// street of boxes and the committed fixtures. Equal text is equal bits (shortest round-trip doubles).
#include "recordings/analysis/running_summary.hpp"

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "core/random.hpp"
#include "recordings/analysis/metrics.hpp"
#include "recordings/analysis/session_read.hpp"
#include "recordings/session/session_io.hpp"

using namespace pav::recordings;

namespace {

// --- The reference: each quantity of docs/metrics.md in a pass of its own over every frame.

// Each frame holds until the next; the last one for the period before it.
std::vector<double> holdTimes(const std::vector<Frame>& f) {
  std::vector<double> dt(f.size(), 0.0);
  for (std::size_t i = 0; i < f.size(); ++i) {
    if (i + 1 < f.size())
      dt[i] = f[i + 1].t_s - f[i].t_s;
    else if (i > 0)
      dt[i] = f[i].t_s - f[i - 1].t_s;
  }
  return dt;
}

// Turns of a signal by more than th from its last extreme.
int turnsOf(const std::vector<double>& x, double th) {
  int turns = 0, trend = 0;
  double ext = x.empty() ? 0.0 : x.front();
  for (const double v : x) {
    const double move = v - ext;
    if (trend == 0 && std::abs(move) > th) {
      trend = move > 0 ? 1 : -1;
      ext = v;
    } else if (trend != 0 && move * trend > 0) {
      ext = v;
    } else if (trend != 0 && std::abs(move) > th) {
      ++turns;
      trend = -trend;
      ext = v;
    }
  }
  return turns;
}

// Minima confirmed by a rise of more than h.
int valleysOf(const std::vector<double>& c, double h) {
  int valleys = 0;
  bool down = true;
  double ext = c.empty() ? 0.0 : c.front();
  for (const double v : c) {
    const bool further = down ? v < ext : v > ext;
    const bool back = down ? v > ext + h : v < ext - h;
    if (further || back) ext = v;
    if (back) valleys += down, down = !down;
  }
  return valleys;
}

int signFlips(const std::vector<double>& v, double eps) {
  int flips = 0, last = 0;
  for (const double x : v) {
    const int s = (x > eps) - (x < -eps);
    if (s == 0) continue;
    flips += last != 0 && s != last;
    last = s;
  }
  return flips;
}

template <class F>
std::vector<double> series(const std::vector<Frame>& frames, F get) {
  std::vector<double> out;
  for (const auto& f : frames) out.push_back(get(f));
  return out;
}

Metrics referenceMetrics(const Scenario& sc, const std::vector<Frame>& f, const std::vector<Event>& ev,
                         const MetricsOptions& o) {
  Metrics m;
  std::int64_t hit = std::numeric_limits<std::int64_t>::max();
  for (const auto& e : ev)
    if (e.type == events::kCollision) ++m.collisions, hit = std::min(hit, e.tick);
  if (f.empty()) return m;
  const auto dt = holdTimes(f);
  double total = 0, r2 = 0, p2 = 0, assist = 0, pilot = 0;
  int assisted = 0, opposed = 0;
  const double tilt = sc.vehicle.limits.max_tilt_rad;
  std::vector<double> held, in_soi;
  for (std::size_t i = 0; i < f.size(); ++i) {
    total += dt[i];
    r2 += f[i].pilot_raw[0] * f[i].pilot_raw[0] * dt[i];
    p2 += f[i].pilot_raw[1] * f[i].pilot_raw[1] * dt[i];
    const double a = std::abs(f[i].avoidance.roll_rad) + std::abs(f[i].avoidance.pitch_rad);
    assist += a * dt[i];
    pilot += (std::abs(f[i].pilot.roll_rad) + std::abs(f[i].pilot.pitch_rad)) * dt[i];
    const auto against = [&](double p, double q) {
      return p * q < 0 && std::min(std::abs(p), std::abs(q)) > 0.01 * tilt;
    };
    if (a > 0) {
      ++assisted;
      opposed += against(f[i].pilot.roll_rad, f[i].avoidance.roll_rad) ||
                 against(f[i].pilot.pitch_rad, f[i].avoidance.pitch_rad);
    }
    if (!f[i].clearance_m) continue;
    const double c = *f[i].clearance_m;
    if (!m.min_separation_m || c < *m.min_separation_m) m.min_separation_m = c;
    if (c < o.clearance_threshold_m) m.time_below_clearance_s += dt[i];
    if (i > 0 && f[i - 1].clearance_m && c > 0 && !f[i].in_contact && f[i].t_s > f[i - 1].t_s) {
      const double closing = (*f[i - 1].clearance_m - c) / (f[i].t_s - f[i - 1].t_s);
      if (closing > 0 && (!m.min_ttc_s || c / closing < *m.min_ttc_s)) m.min_ttc_s = c / closing;
    }
    if (f[i].n_in_soi > 0) in_soi.push_back(c);
    if (f[i].n_in_soi > 0 && !f[i].in_contact && f[i].tick < hit &&
        f[i].v_WB_W.head<2>().norm() <= o.stopped_speed_mps)
      held.push_back(c);
  }
  if (total > 0) {
    m.stick_rms_roll = std::sqrt(r2 / total);
    m.stick_rms_pitch = std::sqrt(p2 / total);
    m.stick_reversal_rate_hz =
        (turnsOf(series(f, [](const Frame& x) { return x.pilot_raw[0]; }), o.reversal_threshold) +
         turnsOf(series(f, [](const Frame& x) { return x.pilot_raw[1]; }), o.reversal_threshold)) /
        total;
  }
  m.assist_share = assist + pilot > 0 ? assist / (assist + pilot) : 0.0;
  if (assisted > 0) m.disagreement = static_cast<double>(opposed) / assisted;
  m.bounces = std::max(valleysOf(in_soi, o.bounce_hysteresis_m) - 1, 0);
  m.force_sign_reversals =
      signFlips(series(f, [](const Frame& x) { return x.F_rep_B.x(); }), o.force_epsilon) +
      signFlips(series(f, [](const Frame& x) { return x.F_rep_B.y(); }), o.force_epsilon);
  if (!held.empty()) {
    std::sort(held.begin(), held.end());
    m.standoff_m = held[held.size() / 2];
  }
  const double hull = sc.vehicle.arm_radius_m;
  for (const auto& x : f) {
    const bool past =
        !sc.obstacles.empty() && std::all_of(sc.obstacles.begin(), sc.obstacles.end(), [&](const auto& b) {
          return x.p_WB.x() > b.center_W.x() + 0.5 * b.size_m.x() + hull;
        });
    if (past) {
      m.completion_time_s = x.t_s;
      break;
    }
  }
  return m;
}

// The slowest point so far in the SOI.
StopPoint slowest(const Frame& x, const MetricsOptions& o) {
  StopPoint p;
  p.t_s = x.t_s;
  p.speed_mps = x.v_WB_W.x();
  p.in_contact = x.in_contact;
  p.stopped = p.speed_mps <= o.stopped_speed_mps && !p.in_contact;
  p.p_WB = x.p_WB;
  p.clearance_m = x.clearance_m.value_or(0.0);
  p.closest_point_m = x.closest_point_m.value_or(0.0);
  return p;
}

Summary referenceSummary(const Scenario& sc, const std::vector<Frame>& f, const std::vector<Event>& ev,
                         const std::string& status, const MetricsOptions& o = {}) {
  Summary s;
  s.status = status;
  s.metrics = referenceMetrics(sc, f, ev, o);
  s.collisions = s.metrics.collisions;
  s.min_clearance_m = s.metrics.min_separation_m;
  bool unknown = false, any = false;
  for (const auto& e : ev) {
    s.ground_contacts += e.type == events::kGroundContact;
    if (e.type != events::kCollision && e.type != events::kGroundContact) continue;
    any = true;
    if (!e.impact)
      unknown = true;
    else if (!s.max_impact_speed_mps || e.impact->speed_mps > *s.max_impact_speed_mps)
      s.max_impact_speed_mps = e.impact->speed_mps;
  }
  if (any)
    s.outcome = unknown || (s.max_impact_speed_mps && *s.max_impact_speed_mps > o.contact_max_speed_mps)
                    ? "CRASH"
                    : "CONTACT";
  DebriefAccumulator debrief;
  for (const auto& x : f) {
    if (x.closest_point_m && (!s.min_closest_point_m || *x.closest_point_m < *s.min_closest_point_m))
      s.min_closest_point_m = x.closest_point_m;
    s.max_altitude_m = std::max(s.max_altitude_m, x.p_WB.z());
    if (x.n_in_soi > 0 && (!s.stop || x.v_WB_W.x() < s.stop->speed_mps)) s.stop = slowest(x, o);
    debrief.frame(x);
  }
  if (!f.empty()) {
    s.in_contact_at_end = f.back().in_contact;
    s.duration_s = f.back().t_s;
    s.final_position_W = f.back().p_WB;
  }
  const double hull = sc.vehicle.arm_radius_m;
  s.passed_obstacles = s.metrics.completion_time_s && !sc.obstacles.empty() &&
                       std::all_of(sc.obstacles.begin(), sc.obstacles.end(), [&](const auto& b) {
                         return s.final_position_W.x() > b.center_W.x() + 0.5 * b.size_m.x() + hull;
                       });
  if (s.passed_obstacles && s.collisions == 0) {
    bool over = false, below = false;
    for (const auto& x : f)
      for (const auto& b : sc.obstacles) {
        const Eigen::Vector3d d = (x.p_WB - b.center_W).cwiseAbs() - 0.5 * b.size_m;
        if (d.x() >= 0.0 || d.y() >= 0.0) continue;
        over = true;
        below = below || x.p_WB.z() - hull < b.center_W.z() + 0.5 * b.size_m.z();
      }
    s.climbed_over = over && !below;
  }
  s.debrief = debrief.finish(s);
  return s;
}

// --- The summary as the file writes it: equal text is equal bits.
std::string summaryText(const Summary& summary) {
  Session s;
  s.summary = summary;
  const std::string all = sessionJson(s);
  return all.substr(all.find("\"summary\""));
}

Summary running(const Session& s, const std::string& status) {
  RunningSummary r(s.scenario);
  for (const auto& f : s.frames) r.frame(f);
  for (const auto& e : s.events) r.event(e);
  return r.summary(status);
}

void checkAgainstReference(const Session& s, const std::string& status) {
  const auto reference = summaryText(referenceSummary(s.scenario, s.frames, s.events, status));
  CHECK(summaryText(running(s, status)) == reference);
  // summarize and computeMetrics over a span fold the same summary.
  CHECK(summaryText(summarize(s.scenario, s.frames, s.events, status)) == reference);
  Summary m;
  m.status = status;
  m.metrics = computeMetrics(s.scenario, s.frames, s.events);
  Summary r;
  r.status = status;
  r.metrics = referenceMetrics(s.scenario, s.frames, s.events, {});
  CHECK(summaryText(m) == summaryText(r));
}

}  // namespace

TEST_CASE("the frame-by-frame summary equals the reference over all frames", "[unit]") {
  SECTION("hand-built traces: stop and bounces, reversals, sign changes, NaN, one frame, none") {
    Session s;
    s.scenario.obstacles.push_back({});  // a 2 m cube at (10, 0, 1)
    s.scenario.obstacles.push_back({});
    s.scenario.obstacles.back().center_W = {30, 0, 2};
    for (int i = 0; i < 3000; ++i) {
      Frame f;
      f.tick = i * 5;
      f.t_s = i * 0.005;
      const double t = f.t_s;
      f.p_WB = {2.5 * t, 0.3 * std::sin(t), 1.0 + 0.4 * t};
      f.v_WB_W = {std::cos(3 * t), 0.01, 0.0};
      f.pilot_raw = {0.5 * std::sin(7 * t), 0.3 * std::cos(5 * t), 0, 0.5};
      f.pilot.roll_rad = 0.1 * std::sin(7 * t);
      f.pilot.pitch_rad = 0.05;
      f.avoidance.roll_rad = i % 7 == 0 ? -0.02 : 0.0;
      f.avoidance.pitch_rad = i > 400 ? -0.01 * std::sin(t) : 0.0;
      f.F_rep_B = {std::sin(11 * t), std::cos(13 * t), 0};
      f.n_in_soi = i > 300 && i < 2500 ? 12 : 0;
      if (i % 11) f.clearance_m = 2.0 + std::sin(4 * t);
      if (i % 3) f.closest_point_m = 1.5 + std::cos(t);
      if (i == 1234) f.pilot_raw[0] = std::numeric_limits<double>::quiet_NaN();
      s.frames.push_back(f);
    }
    s.events.push_back({100, 0.5, events::kCollision, "obstacle 0"});
    s.events.push_back({200, 1.0, events::kGroundContact, "ground"});
    for (const char* status : {"completed", "aborted"}) checkAgainstReference(s, status);
    s.events.clear();  // no collision: climbed_over is asked
    checkAgainstReference(s, "completed");
    s.frames.resize(1);
    checkAgainstReference(s, "completed");
    s.frames.clear();
    checkAgainstReference(s, "completed");
  }
  SECTION("a street of 300 boxes: climbed_over looks only at the boxes near x, with the same answer") {
    pav::core::Rng rng(7);
    Session s;
    for (int k = 0; k < 300; ++k) {
      ObstacleSpec b;
      b.id = k + 1;
      b.center_W = {rng.uniform(0.0, 200.0), rng.uniform(-20.0, 20.0), 1.0};
      b.size_m = {rng.uniform(0.5, 8.0), rng.uniform(0.5, 8.0), rng.uniform(0.5, 3.0)};
      s.scenario.obstacles.push_back(b);
    }
    for (int i = 0; i < 4000; ++i) {
      Frame f;
      f.tick = i * 5;
      f.t_s = i * 0.005;
      f.p_WB = {0.06 * i, 15.0 * std::sin(0.002 * i), 4.0 + 3.0 * std::sin(0.01 * i)};
      s.frames.push_back(f);
    }
    int climbed = 0;
    for (double swing : {0.0, 3.0, 5.0}) {  // over every top; dipping below some; through the boxes
      for (auto& f : s.frames) f.p_WB.z() = 5.0 + swing * std::sin(0.001 * static_cast<double>(f.tick));
      const auto reference = referenceSummary(s.scenario, s.frames, s.events, "completed");
      CHECK(reference.passed_obstacles);
      climbed += reference.climbed_over;
      CHECK(summaryText(running(s, "completed")) == summaryText(reference));
    }
    CHECK(climbed == 1);  // the first only: both answers are tested
  }
}

TEST_CASE("the committed fixtures' summaries equal the reference over their frames", "[functional]") {
  for (const char* name : {"headon-points-3.5s.json", "headon-careless-3.5s.json",
                           "experiment-forward-backward-4s.json", "pedestrian-stereo-1.5s.json"}) {
    INFO(name);
    const auto s = readSession(std::string(PAV_SOURCE_DIR) + "/tests/fixtures/sessions/" + name);
    checkAgainstReference(s, s.summary.status);
  }
}
