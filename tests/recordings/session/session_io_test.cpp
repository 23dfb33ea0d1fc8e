#include "recordings/session/session_io.hpp"

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <limits>

#include "recordings/analysis/metrics.hpp"
#include "recordings/analysis/session_read.hpp"
#include "recordings/scenario/config_error.hpp"
#include "recordings/session/journal.hpp"

namespace fs = std::filesystem;
using pav::recordings::ConfigError;

namespace {

fs::path dir() {
  const auto d = fs::temp_directory_path() / ("pav_session_io_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}

pav::recordings::Session sample(std::size_t n_frames) {
  pav::recordings::Session s;
  s.software_version = "test";
  s.participant = "P07";
  s.condition = "haptic";
  s.scenario.obstacles.push_back({});
  for (std::size_t i = 0; i < n_frames; ++i) {
    pav::recordings::Frame f;
    f.tick = static_cast<std::int64_t>(i) * 5;
    f.t_s = static_cast<double>(i) * 0.005;
    f.p_WB = {0.1 * static_cast<double>(i), -0.0, 1.0 / 3.0};
    f.pilot.pitch_rad = 0.123456789012345678;
    f.pilot_raw = {0.5, -0.25, 0.0, std::numeric_limits<double>::quiet_NaN()};
    f.closest_point_m = i % 2 ? std::optional<double>(2.5) : std::nullopt;
    s.frames.push_back(f);
  }
  s.events.push_back({5, 0.005, "soi_enter", "1 points in the SOI"});
  s.summary = pav::recordings::summarize(s.scenario, s.frames, s.events, "completed");
  return s;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

}  // namespace

TEST_CASE("a session reads back bit for bit", "[functional]") {
  const auto path = (dir() / "s.json").string();
  const auto s = sample(50);
  pav::recordings::writeSession(s, path);
  const auto back = pav::recordings::readSession(path);
  REQUIRE(back.frames.size() == 50);
  for (std::size_t i = 0; i < 50; ++i)
    REQUIRE(pav::recordings::frameDifference(s.frames[i], back.frames[i]).empty());
  CHECK(std::signbit(back.frames[3].p_WB.y()));  // -0.0 keeps its sign
  CHECK(back.participant == "P07");
  CHECK(back.condition == "haptic");
  CHECK(back.events.size() == 1);
  CHECK(pav::recordings::sessionJson(back) == pav::recordings::sessionJson(s));
}

TEST_CASE("bad session files name the file and the place", "[functional]") {
  const auto d = dir();
  const auto good = pav::recordings::sessionJson(sample(3));
  struct Case {
    const char* name;
    std::string text;
    const char* expect;
  };
  std::string wrong_version = good;
  wrong_version.replace(wrong_version.find("\"format_version\": 1"), 19, "\"format_version\": 7");
  std::string bad_frame = good;
  bad_frame.replace(bad_frame.find("\"n_in_soi\":0"), 12, "\"n_in_soi\":-4");
  const Case cases[] = {
      {"truncated", good.substr(0, good.size() / 2), "malformed JSON"},
      {"empty", "", "malformed JSON"},
      {"version", wrong_version, "header.format_version = 7"},
      {"frame", bad_frame, "frames[0].n_in_soi = -4"},
      {"not_session",
       R"({"header": {"format": "something-else"}, "frames": [], "events": [], "summary": {}})",
       "is not a pavtrainer session"},
      // A valid header and nothing after it (the streaming reader reads the header first).
      {"missing", good.substr(0, good.find(",\n\"frames\"")) + "}", "frames"},
  };
  for (const auto& c : cases) {
    const auto path = (d / (std::string(c.name) + ".json")).string();
    std::ofstream(path) << c.text;
    INFO(c.name);
    REQUIRE_THROWS_AS(pav::recordings::readSession(path), ConfigError);
    REQUIRE_THROWS_WITH(pav::recordings::readSession(path),
                        Catch::Contains(path) && Catch::Contains(c.expect));
  }
}

TEST_CASE("the journal holds every flushed frame, a torn last line is dropped and reported", "[functional]") {
  const auto path = (dir() / "j.json.journal").string();
  const auto s = sample(0);
  {
    pav::recordings::Journal journal(path, s);
    for (const auto& f : sample(250).frames) journal.frame(f);  // 1.245 s: flushed at 0.5 s and 1.0 s
    journal.event({10, 0.05, "collision", "obstacle 1"});
    // No destructor flush: the process dies here (kill -9 keeps only what reached the file).
    const auto flushed = slurp(path);
    std::ofstream(path + ".crash", std::ios::binary)
        << flushed << "{\"frame\":{\"tick\":12";  // torn mid-write
  }
  const auto crash = path + ".crash";
  const auto rec = pav::recordings::recoverJournal(crash);
  CHECK(rec.torn_last_line);
  CHECK_THAT(rec.torn_detail, Catch::Contains("no newline"));
  CHECK(rec.session.summary.status == "aborted");
  CHECK(rec.session.frames.size() == 201);  // frames up to t = 1.0 s were flushed
  CHECK(rec.session.participant == "P07");
  SECTION("a complete journal recovers every frame and event") {
    const auto full = pav::recordings::recoverJournal(path);  // the destructor flushed the rest
    CHECK_FALSE(full.torn_last_line);
    CHECK(full.session.frames.size() == 250);
    CHECK(full.session.events.size() == 1);
  }
  SECTION("a file that is not a journal") {
    const auto other = (dir() / "other.journal").string();
    std::ofstream(other) << "{\"hello\": 1}\n";
    REQUIRE_THROWS_WITH(pav::recordings::recoverJournal(other), Catch::Contains("not a pavtrainer journal"));
    std::ofstream(other) << "garbage\n{\"frame\": {}}\n";
    REQUIRE_THROWS_WITH(pav::recordings::recoverJournal(other), Catch::Contains("line 1"));
  }
  SECTION("corruption in the middle is an error, not a silent cut") {
    auto text = slurp(path);
    text.insert(text.find("\n{\"frame\"") + 1, "oops\n");
    const auto corrupt = (dir() / "corrupt.journal").string();
    std::ofstream(corrupt, std::ios::binary) << text;
    REQUIRE_THROWS_WITH(pav::recordings::recoverJournal(corrupt), Catch::Contains("line 2"));
  }
}
