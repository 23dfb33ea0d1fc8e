// The haptic cue in the tick: recorded per frame, zero outside the SOI, replayed bit for bit, and streamed
// over loopback UDP packet for packet as recorded.
#include "trainer/session/haptic_cue.hpp"

#include <unistd.h>

#include <atomic>
#include <catch2/catch.hpp>
#include <thread>

#include "haptics/packet.hpp"
#include "haptics/receiver.hpp"
#include "haptics/udp.hpp"
#include "haptics/udp_sink.hpp"
#include "input/autopilot.hpp"
#include "input/cruise_pilot.hpp"
#include "input/human_operator.hpp"
#include "recordings/analysis/recorded_cue.hpp"
#include "recordings/json/pilot_script.hpp"
#include "recordings/json/scenario_file.hpp"
#include "recordings/scenario/scenario.hpp"
#include "recordings/session/extra_fields.hpp"
#include "trainer/render/charts/heatmap.hpp"
#include "trainer/render/charts/line_plot.hpp"
#include "trainer/session/camera_sensor.hpp"
#include "trainer/session/recorded.hpp"
#include "trainer/session/replay.hpp"
#include "trainer/world/world.hpp"

namespace {

using namespace pav;

recordings::Scenario headon(haptics::Law law, double duration_s) {
  auto sc = recordings::loadScenario(PAV_SOURCE_DIR "/assets/scenarios/paper-headon.json");
  sc.duration_s = duration_s;
  sc.haptics.law = law;
  return sc;
}

recordings::Session fly(const recordings::Scenario& sc, std::vector<haptics::CueSink*> sinks = {},
                        std::optional<double> pace = std::nullopt) {
  input::CruisePilot pilot(sc.pilot, sc.vehicle);
  trainer::HapticsCue cue(sc.haptics, sc.control_hz, &pilot, std::move(sinks));
  trainer::RecordedRequest rq;
  rq.scenario = sc;
  rq.pilot = &pilot;
  rq.handle_signals = false;
  rq.pace = pace;
  rq.keep_frames = true;
  rq.components.push_back(&cue);
  auto result = trainer::runRecorded(rq);
  cue.end(false);
  return std::move(result.session);
}

// A free loopback port for this process (tests may run in parallel).
int freePort() {
  for (int p = 40000 + static_cast<int>(::getpid() % 20000);; ++p) {
    try {
      haptics::UdpReceiver probe("127.0.0.1", p, "--port");
      return p;
    } catch (const std::invalid_argument&) {
    }
  }
}

}  // namespace

TEST_CASE("haptics: every law's cue is recorded, zero outside the SOI, and replays bit for bit",
          "[functional]") {
  for (const auto law : {haptics::Law::kForce, haptics::Law::kStiffness, haptics::Law::kVibration}) {
    INFO(haptics::lawName(law));
    auto sc = headon(law, 9.0);
    // The assist brakes well before the time to collision falls below 3 s; without it the alert must fire.
    if (law == haptics::Law::kVibration) sc.assist = false;
    const auto s = fly(sc);
    double t_enter = -1.0;
    for (const auto& e : s.events)
      if (e.type == recordings::events::kSoiEnter && t_enter < 0) t_enter = e.t_s;
    REQUIRE(t_enter > 0.0);
    double max_intensity = 0.0;
    for (const auto& f : s.frames) {
      const auto cue = recordings::recordedCue(f);
      REQUIRE(cue);
      REQUIRE(cue->law == law);
      if (f.t_s < t_enter) REQUIRE(cue->intensity == 0.0);  // nothing in the SOI: nothing felt
      max_intensity = std::max(max_intensity, cue->intensity);
    }
    CHECK(max_intensity > (law == haptics::Law::kVibration ? 0.9 : 0.1));  // the approach is felt
    const auto r = trainer::replaySession(s);
    CHECK(r.divergence == "");
    CHECK(r.frames_compared == s.frames.size());
  }
}

TEST_CASE("haptics: force cue pushes the stick back while the cube is ahead", "[functional]") {
  const auto s = fly(headon(haptics::Law::kForce, 9.0));
  double min_pitch = 0.0;
  for (const auto& f : s.frames) min_pitch = std::min(min_pitch, recordings::recordedCue(f)->axes[1]);
  CHECK(min_pitch < -0.1);  // F_rep toward -x: the stick is pushed back (nose up, slow down)
}

TEST_CASE("haptics: a tampered cue is a replay divergence naming the field", "[functional]") {
  auto s = fly(headon(haptics::Law::kForce, 6.0));
  for (auto& e : s.frames[900].extra)
    if (e.name == recordings::haptic_fields::kCuePitch) *e.value += 1e-9;
  const auto r = trainer::replaySession(s);
  REQUIRE(r.first_divergence);
  CHECK(*r.first_divergence == 900);
  CHECK_THAT(r.divergence, Catch::Contains("extra.haptics.cue_pitch"));
}

TEST_CASE("haptics UDP: a loopback receiver decodes every packet of the approach as recorded",
          "[functional]") {
  const int port = freePort();
  haptics::UdpReceiver rx("127.0.0.1", port, "--port");
  std::vector<std::vector<std::uint8_t>> got;
  std::atomic<bool> done = false;
  std::thread reader([&] {
    std::vector<std::uint8_t> buf(2048);
    while (!done) {
      if (const auto n = rx.receive(buf, 0.05)) {
        got.emplace_back(buf.begin(), buf.begin() + static_cast<std::ptrdiff_t>(std::min(*n, buf.size())));
        if (got.back().size() == haptics::kPacketSize && (got.back()[6] & haptics::kFlagSessionEnd))
          done = true;
      }
    }
  });
  const auto sc = headon(haptics::Law::kForce, 7.0);
  haptics::UdpCueSink sink({"127.0.0.1", port}, sc.haptics);
  // Paced at 10x real time (2 kHz packets): the reader keeps up; a burst of 1400 at once would overrun the
  // socket buffer, which is the listener's loss statistic, not this test's subject.
  const auto s = fly(sc, {&sink}, 10.0);
  sink.end(s.frames.back().t_s, false);
  for (int i = 0; i < 100 && !done; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  done = true;
  reader.join();

  REQUIRE(got.size() == s.frames.size() + 1);  // every tick, and the session-end packet
  haptics::Receiver receiver;
  for (std::size_t i = 0; i < got.size(); ++i) {
    INFO("packet " << i);
    const auto p = haptics::decode(got[i]);
    REQUIRE(p);                 // checksum valid
    REQUIRE(p->sequence == i);  // contiguous
    REQUIRE(receiver.offer(got[i], static_cast<double>(i) * 0.005, 0) ==
            haptics::Receiver::Verdict::kAccepted);
    if (i == s.frames.size()) {
      CHECK((p->flags & haptics::kFlagSessionEnd) != 0);
      CHECK(p->force_n == std::array<float, 3>{0.0f, 0.0f, 0.0f});
      continue;
    }
    const auto& f = s.frames[i];
    const auto expect =
        haptics::packetFor(*recordings::recordedCue(f), sc.haptics, f.t_s, static_cast<std::uint32_t>(i));
    REQUIRE(p->sim_time_s == f.t_s);
    REQUIRE(p->force_n == expect.force_n);  // the recorded cue, bit for bit through float
    REQUIRE(p->torque_nm == expect.torque_nm);
    REQUIRE(p->flags == expect.flags);
    REQUIRE(std::isfinite(p->force_n[0]));
  }
  CHECK(receiver.stats().lost == 0);
  CHECK(receiver.stats().session_end);
}

namespace {

// The careless pilot of assets/pilots/careless.json flown by the human-operator model (participant defaults:
// 0.25 s delay, 0.1 s lag, remnant 0.02, haptic yield 0.5), on the head-on, with and without the force cue.
recordings::Session carelessFlight(haptics::Law law, bool assist) {
  auto sc = headon(law, 12.0);
  sc.assist = assist;
  const auto spec = recordings::loadPilotScript(PAV_SOURCE_DIR "/assets/pilots/careless.json");
  input::OperatorParams op;
  op.seed = 7;
  input::HumanOperatorPilot pilot(std::make_unique<input::CarelessPilot>(spec.careless, sc.vehicle), op,
                                  sc.vehicle);
  std::optional<trainer::HapticsCue> cue;
  std::vector<trainer::SessionComponent*> parts;
  if (law != haptics::Law::kOff) parts.push_back(&cue.emplace(sc.haptics, sc.control_hz, &pilot));
  const trainer::World world = trainer::buildWorld(sc);
  const auto sensor = trainer::makeSensor(sc, world);
  return trainer::runSession(sc, world, pilot, *sensor, parts);
}

}  // namespace

TEST_CASE("study: the careless operator who feels the force cue keeps more clearance than without it",
          "[functional]") {
  // With the assist on (how the trainer flies): the hand yielding to the cue adds to the assist's braking.
  const auto off = carelessFlight(haptics::Law::kOff, true);
  const auto force = carelessFlight(haptics::Law::kForce, true);
  const double c_off = off.summary.min_clearance_m.value(), c_force = force.summary.min_clearance_m.value();
  WARN("assist on: min clearance off " << c_off << " m, force " << c_force << " m");
  CHECK(c_force > c_off + 0.1);
  CHECK(force.summary.collisions <= off.summary.collisions);
  // Without the assist the cue alone (gain 1, yield 0.5) does not save this pilot: recorded, not asserted.
  const auto bare_off = carelessFlight(haptics::Law::kOff, false);
  const auto bare_force = carelessFlight(haptics::Law::kForce, false);
  WARN("assist off: collisions off " << bare_off.summary.collisions << ", force "
                                     << bare_force.summary.collisions);

  // The figure of docs/haptics-study.md: written beside the test binary, copied to docs/img by hand.
  std::vector<double> t, clear_off, clear_force, vx_off, vx_force, cue_pitch, stick_off, stick_force;
  for (std::size_t i = 0; i < off.frames.size() && i < force.frames.size(); ++i) {
    const auto& a = off.frames[i];
    const auto& b = force.frames[i];
    t.push_back(a.t_s);
    clear_off.push_back(a.clearance_m.value_or(std::nan("")));
    clear_force.push_back(b.clearance_m.value_or(std::nan("")));
    vx_off.push_back(a.v_WB_W.x());
    vx_force.push_back(b.v_WB_W.x());
    cue_pitch.push_back(recordings::recordedCue(b)->axes[1]);
    stick_off.push_back(a.pilot_raw[1]);
    stick_force.push_back(b.pilot_raw[1]);
  }
  const std::array<std::uint8_t, 3> grey{110, 110, 110}, blue{20, 90, 200}, red{200, 40, 40};
  std::vector<trainer::PlotPanel> panels(3);
  panels[0] = {"clearance (hull to the cube's surface)",
               {{"off", clear_off, grey, true}, {"force cue", clear_force, blue, false}},
               0.0,
               3.0,
               {},
               "clearance [m]"};
  panels[1] = {
      "forward speed", {{"off", vx_off, grey, true}, {"force cue", vx_force, blue, false}}, -0.5, 3.5, {},
      "v_x [m/s]"};
  panels[2] = {"pitch: the cue on the stick and the operator's stick",
               {{"stick, off", stick_off, grey, true},
                {"stick, force cue", stick_force, blue, false},
                {"force cue (pitch)", cue_pitch, red, false}},
               -1.0,
               1.0,
               {},
               "pitch [full scale]"};
  const int width = 1000, panel_h = 180;
  const auto rgb = trainer::renderLinePlot(
      "careless operator on the head-on, assist on: haptic force cue vs off (gain 1, yield 0.5)", t, panels,
      width, panel_h);
  trainer::writeRgbPng("haptics-careless.png", rgb, width, trainer::linePlotHeight(3, panel_h));
}
