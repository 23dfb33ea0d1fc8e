// Sessions of any length: the streaming writer, the summary of a session that holds no frames, the SAX
// reader, journal to session, recover and export in one pass. Oracles: the in-memory writer (sessionJson),
// the summary over all frames, the committed fixtures' bytes and frames (the frame-by-frame summary against
// its reference: running_summary_test.cpp).
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "input/autopilot.hpp"
#include "input/cruise_pilot.hpp"
#include "recordings/analysis/analysis.hpp"
#include "recordings/analysis/metrics.hpp"
#include "recordings/analysis/running_summary.hpp"
#include "recordings/analysis/session_read.hpp"
#include "recordings/json/scenario_file.hpp"
#include "recordings/scenario/config_error.hpp"
#include "recordings/session/journal.hpp"
#include "recordings/session/session_files.hpp"
#include "recordings/session/session_io.hpp"
#include "recordings/session/unfinished_writer.hpp"
#include "support/config_error_of.hpp"
#include "trainer/session/camera_sensor.hpp"
#include "trainer/session/runner.hpp"
#include "trainer/world/world.hpp"

namespace fs = std::filesystem;
using pav::recordings::ConfigError;
using pav::recordings::Event;
using pav::recordings::Frame;
using pav::recordings::Session;

namespace {

fs::path dir() {
  return pav::test::scratchFolder("pav_session_stream_");
}

using pav::test::slurp;
using pav::test::spit;

const auto& kFixtures = pav::test::kSessionFixtures;

fs::path fixture(const char* name) {
  return pav::test::sessionFixture(name);
}

// The summary as the file writes it: equal text is equal bits (shortest round-trip doubles, null for none).
std::string summaryText(const pav::recordings::Summary& summary) {
  Session s;
  s.summary = summary;
  const std::string all = pav::recordings::sessionJson(s);
  return all.substr(all.find("\"summary\""));
}

pav::recordings::Scenario headon(double duration_s) {
  auto sc = pav::recordings::loadScenario(PAV_SOURCE_DIR "/assets/scenarios/paper-headon.json");
  sc.duration_s = duration_s;
  return sc;
}

}  // namespace

TEST_CASE("a session flown without holding its frames has the summary of one that holds them",
          "[functional]") {
  // Oracle: the same flight with keep_frames (summarize over the frames). Climb-over with the cruise pilot,
  // a collision without the assist, the careless pilot's reversals.
  for (int variant = 0; variant < 3; ++variant) {
    INFO("variant " << variant);
    auto sc = headon(variant == 2 ? 12.0 : 30.0);
    if (variant == 1) sc.assist = false;
    const auto world = pav::trainer::buildWorld(sc);
    Session kept, streamed;
    for (bool keep : {true, false}) {
      std::unique_ptr<pav::input::Pilot> pilot;
      if (variant == 2) {
        pilot = std::make_unique<pav::input::CarelessPilot>(pav::input::CarelessParams{}, sc.vehicle);
      } else {
        pilot = std::make_unique<pav::input::CruisePilot>(sc.pilot, sc.vehicle);
      }
      const auto sensor = pav::trainer::makeSensor(sc, world);
      pav::trainer::OdePlant plant(sc, world);
      pav::trainer::SessionParts parts{sc, world, *sensor, plant, pilot.get()};
      parts.keep_frames = keep;
      (keep ? kept : streamed) = pav::trainer::runSession(parts);
    }
    CHECK(streamed.frames.empty());
    REQUIRE_FALSE(kept.frames.empty());
    CHECK(summaryText(streamed.summary) == summaryText(kept.summary));
    if (variant == 0) CHECK(kept.summary.climbed_over);
    if (variant == 1) CHECK(kept.summary.collisions > 0);
  }
}

TEST_CASE("the streaming writer writes the bytes of sessionJson, and the fixtures' frames and events",
          "[unit]") {
  for (const char* name : kFixtures) {
    INFO(name);
    const auto s = pav::recordings::readSession(fixture(name).string());
    const auto out = dir() / name;
    fs::remove(out);
    pav::recordings::writeSession(s, out.string());
    const std::string bytes = slurp(out);
    CHECK(bytes == pav::recordings::sessionJson(s));
    // Read and written again, frames and events keep every byte (the header and summary may have gained keys
    // since the fixture was recorded).
    const auto body = [](const std::string& text) {
      const auto from = text.find("\"frames\": [");
      return text.substr(from, text.find("\"summary\"") - from);
    };
    CHECK(body(bytes) == body(slurp(fixture(name))));
  }
}

TEST_CASE("a writer destroyed before finish leaves nothing, an earlier file untouched", "[unit]") {
  pav::test::checkUnfinishedWriterLeavesEarlier(dir() / "unfinished.json");
}

namespace {

struct Count final : pav::recordings::SessionVisitor {
  void header(const Session& h) override { name = h.scenario.name; }
  void frame(const Frame& f) override {
    ++frames;
    last_tick = f.tick;
  }
  void event(const Event&) override { ++events; }
  void status(const std::string& s) override { status_ = s; }
  std::string name, status_;
  std::size_t frames = 0, events = 0;
  std::int64_t last_tick = -1;
};

std::string refusal(const fs::path& p) {
  Count c;
  return pav::test::configErrorOf([&] { pav::recordings::readSession(p.string(), c); });
}

}  // namespace

TEST_CASE("the streaming reader hands over what readSession reads, one frame at a time", "[unit]") {
  for (const char* name : kFixtures) {
    INFO(name);
    const auto whole = pav::recordings::readSession(fixture(name).string());
    Count c;
    pav::recordings::readSession(fixture(name).string(), c);
    CHECK(c.name == whole.scenario.name);
    CHECK(c.frames == whole.frames.size());
    CHECK(c.events == whole.events.size());
    CHECK(c.last_tick == whole.frames.back().tick);
    CHECK(c.status_ == whole.summary.status);
  }
  // Any layout of the same JSON (here: pretty-printed by another tool, keys reordered after the header).
  const std::string text = slurp(fixture("headon-points-3.5s.json"));
  const auto head = text.find("\"frames\"");
  const auto events = text.find("\"events\"");
  const auto summary = text.find("\"summary\"");
  std::string reordered = text.substr(0, head) + text.substr(summary, text.rfind('}') - summary) + ",\n" +
                          text.substr(events, summary - events) + text.substr(head, events - head);
  reordered.erase(reordered.find_last_not_of(",\n ") + 1);
  reordered += "\n}\n";
  const auto p = dir() / "reordered.json";
  spit(p, reordered);
  Count c;
  pav::recordings::readSession(p.string(), c);
  CHECK(c.frames == 701);
}

TEST_CASE("the streaming reader keeps the bounds: nesting, duplicate keys, truncation, header anywhere",
          "[unit]") {
  const std::string text = slurp(fixture("headon-points-3.5s.json"));
  const auto frames_at = text.find("\"frames\": [") + 11;
  const auto write = [&](const char* name, const std::string& body) {
    const auto p = dir() / name;
    spit(p, body);
    return p;
  };
  // 10^5 levels inside an ignored key and inside a frame: refused while parsing, no stack overflow.
  const std::string deep = std::string(100000, '[') + std::string(100000, ']');
  CHECK_THAT(refusal(write("deep1.json", "{\"zz\": " + deep + ", " + text.substr(1))),
             Catch::Contains("nested too deep"));
  CHECK_THAT(refusal(write("deep2.json", text.substr(0, frames_at) + deep + "," + text.substr(frames_at))),
             Catch::Contains("nested too deep"));
  // A duplicate key in a frame.
  const auto tick = text.find("{\"tick\":", frames_at);
  CHECK_THAT(refusal(write("dup.json", text.substr(0, tick + 1) + "\"t\":0," + text.substr(tick + 1))),
             Catch::Contains("duplicate key"));
  // Frames before the header.
  const auto header_end = text.find(",\n\"frames\"");
  const std::string header = text.substr(2, header_end - 2);  // "header": {...}
  const std::string rest = text.substr(header_end + 2);       // "frames": ... }
  {  // the header after the frames (keys sorted by another tool): read twice, the same frames
    Count c;
    pav::recordings::readSession(
        write("late-header.json", "{" + rest.substr(0, rest.rfind('}')) + ", " + header + "}").string(), c);
    CHECK(c.frames == 701);
    CHECK(c.name == "paper-headon");
  }
  // Truncated anywhere: refused, the file named.
  for (std::size_t cut : {text.size() / 3, text.size() - 5}) {
    CHECK_THAT(refusal(write("cut.json", text.substr(0, cut))), Catch::Contains("cut.json"));
  }
  // The unchanged file reads (the refusals above are the edits').
  CHECK_THAT(refusal(fixture("headon-points-3.5s.json")), Catch::Equals("(no error)"));
}

TEST_CASE("recover in one pass writes what recoverJournal and writeSession write", "[functional]") {
  const auto s = pav::recordings::readSession(fixture("headon-careless-3.5s.json").string());
  const auto journal = dir() / "j.json.journal";
  fs::remove(journal);
  {
    pav::recordings::Journal j(journal.string(), s);
    std::size_t k = 0;
    for (const auto& f : s.frames) {
      j.frame(f);
      while (k < s.events.size() && s.events[k].tick <= f.tick) j.event(s.events[k++]);
    }
    j.flush(true);
  }
  const auto whole = dir() / "whole.json";
  const auto streamed = dir() / "streamed.json";
  fs::remove(whole);
  fs::remove(streamed);
  const auto rec = pav::recordings::recoverJournal(journal.string());
  pav::recordings::writeSession(rec.session, whole.string());
  const auto one_pass = pav::recordings::recoverJournalTo(journal.string(), streamed.string());
  CHECK(one_pass.frames == s.frames.size());
  CHECK(one_pass.lines == rec.lines);
  CHECK(slurp(streamed) == slurp(whole));
  SECTION("journal to session: the frames copied as the journal holds them") {
    const auto copied = dir() / "copied.json";
    fs::remove(copied);
    pav::recordings::writeSessionFromJournal(rec.session, journal.string(), copied.string(),
                                             rec.session.frames.size());
    CHECK(slurp(copied) == slurp(whole));
    fs::remove(copied);
    CHECK_THROWS_WITH(pav::recordings::writeSessionFromJournal(rec.session, journal.string(), copied.string(),
                                                               rec.session.frames.size() + 1),
                      Catch::Contains("the journal is kept"));
    CHECK_FALSE(fs::exists(copied));
  }
}

TEST_CASE("export in two passes writes framesCsv's bytes", "[unit]") {
  for (const char* name : kFixtures) {
    INFO(name);
    const auto s = pav::recordings::readSession(fixture(name).string());
    pav::recordings::FramesCsv csv;
    csv.setPhysicsHz(s.scenario.physics_hz);  // t from the tick, as export does
    for (const auto& f : s.frames) csv.scan(f);
    std::string out = csv.header();
    for (const auto& f : s.frames) csv.row(f, out);
    CHECK(out == pav::recordings::framesCsv(s));
  }
}
