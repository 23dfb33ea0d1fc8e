// The frame's one field list (recordings/session/frame_fields.hpp) against its consumers: the bytes the
// writer wrote before the list existed, the schema, the reader, frameDifference and the CSV export.
#include "recordings/session/frame_fields.hpp"

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "recordings/analysis/analysis.hpp"
#include "recordings/analysis/metrics.hpp"
#include "recordings/analysis/session_read.hpp"
#include "recordings/json/schema_validator.hpp"
#include "recordings/scenario/config_error.hpp"

namespace fs = std::filesystem;
using pav::recordings::FieldInfo;
using pav::recordings::Frame;
using pav::recordings::FrameExtra;
using pav::recordings::Presence;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// A frame with every kind of value the writer special-cases: -0.0, NaN, inf, 1e-300, exponents, null.
Frame oddFrame() {
  Frame f;
  f.tick = 12345;
  f.t_s = 12.345;
  f.p_WB = {1.0 / 3.0, -0.0, 1e-300};
  f.v_WB_W = {kNaN, kInf, -2.5};
  f.rpy_rad = {0.1, -0.2, 3.141592653589793};
  f.pilot = {0.01, -0.02, 0.0, 39.2266};
  f.avoidance = {-0.0, -0.7853981633974483, 0.0, 78.45};
  f.total = {0.01, -0.7653981633974483, 0.0, 78.45};
  f.pilot_raw = {0.5, -1.0, 0.0, kNaN};
  f.pilot_connected = false;
  f.F_rep_B = {1e22, -7.5e-5, 0.0};
  f.F_capped_B = {10.0, -7.5e-5, 0.0};
  f.n_points = 500;
  f.n_in_soi = 17;
  f.n_nonfinite = 3;
  f.closest_point_m = 1.361;
  f.in_contact = true;
  return f;
}

// Keys the visitor writes, and those it always writes.
struct Keys {
  std::vector<std::string> all, always;
  template <class T>
  void operator()(const FieldInfo& i, const T&) {
    all.emplace_back(i.key);
    if (i.presence == Presence::kAlways) always.emplace_back(i.key);
  }
};

pav::recordings::Session withFrames(std::vector<Frame> frames) {
  pav::recordings::Session s;
  s.software_version = "test";
  s.created_utc = "2026-12-15T09:00:00Z";
  s.scenario.obstacles.push_back({});
  s.frames = std::move(frames);
  s.summary = pav::recordings::summarize(s.scenario, s.frames, s.events, "completed");
  return s;
}

fs::path tempPath(const std::string& name) {
  const auto d = fs::temp_directory_path() / ("pav_frame_fields_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d / name;
}

std::vector<std::string> csvRow(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream in(line);
  for (std::string c; std::getline(in, c, ',');) cells.push_back(c);
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

}  // namespace

TEST_CASE("the field list writes the bytes the hand-written writer wrote", "[unit]") {
  // Written by recordings/session/session.cpp at fb7ab89, before the field list: sessions recorded since must
  // keep every byte of every field that existed then.
  Frame f = oddFrame();
  const std::string common =
      R"({"tick":12345,"t":12.345,"position":[0.3333333333333333,-0.0,1e-300],"velocity":[null,null,-2.5],)"
      R"("attitude_rpy":[0.1,-0.2,3.141592653589793],"pilot":{"roll":0.01,"pitch":-0.02,"yaw_rate":0,)"
      R"("thrust":39.2266},"avoidance":{"roll":-0.0,"pitch":-0.7853981633974483,"yaw_rate":0,"thrust":78.45},)"
      R"("total":{"roll":0.01,"pitch":-0.7653981633974483,"yaw_rate":0,"thrust":78.45},"pilot_raw":[0.5,-1,0,null],)"
      R"("pilot_connected":false,"sensor_valid":true,"f_rep":[1e+22,-7.5e-05,0],"f_capped":[10,-7.5e-05,0],)"
      R"("n_points":500,"n_in_soi":17,"n_nonfinite":3,"closest_point":1.361,"clearance":null,"in_contact":true)";
  CHECK(pav::recordings::frameText(f) == common + "}");
  f.F_rep_C = Eigen::Vector3d(0.5, 0.25, -1.0);
  f.control_C = Eigen::Vector3d(1e-7, 2.0, -3.0);
  CHECK(pav::recordings::frameText(f) ==
        common + R"(,"f_rep_optical":[0.5,0.25,-1],"control_optical":[1e-07,2,-3]})");
  CHECK(
      pav::recordings::frameText(Frame{}) ==
      R"({"tick":0,"t":0,"position":[0,0,0],"velocity":[0,0,0],"attitude_rpy":[0,0,0],)"
      R"("pilot":{"roll":0,"pitch":0,"yaw_rate":0,"thrust":0},"avoidance":{"roll":0,"pitch":0,"yaw_rate":0,)"
      R"("thrust":0},"total":{"roll":0,"pitch":0,"yaw_rate":0,"thrust":0},"pilot_raw":[0,0,0,0],)"
      R"("pilot_connected":true,"sensor_valid":true,"f_rep":[0,0,0],"f_capped":[0,0,0],"n_points":0,)"
      R"("n_in_soi":0,"n_nonfinite":0,"closest_point":null,"clearance":null,"in_contact":false})");

  SECTION("new fields go where the list puts them, extra last") {
    Frame g = oddFrame();
    g.n_beyond_braking = 2;
    g.extra = {{"haptics.force", 0.5}, {"lesson.step", std::nullopt}, {"traffic.n", kNaN}};
    const std::string text = pav::recordings::frameText(g);
    CHECK(text.find(R"("n_nonfinite":3,"n_beyond_braking":2,"closest_point":1.361)") != std::string::npos);
    CHECK(text.ends_with(
        R"("in_contact":true,"extra":{"haptics.force":0.5,"lesson.step":null,"traffic.n":null}})"));
  }
}

TEST_CASE("every visited key is a frame property of the schema, and every property a visited key", "[unit]") {
  const auto schema = pav::test::sessionSchemaJson();
  const auto& frame = schema.at("definitions").at("frame");
  std::set<std::string> properties, required;
  for (const auto& [key, value] : frame.at("properties").items()) properties.insert(key);
  for (const auto& key : frame.at("required")) required.insert(key.get<std::string>());
  Keys keys;
  pav::recordings::visitFields(Frame{}, keys);
  CHECK(std::set<std::string>(keys.all.begin(), keys.all.end()) == properties);
  CHECK(keys.all.size() == properties.size());  // no key visited twice
  // Required are exactly the fields always written; the others may be absent (older or other sessions).
  CHECK(std::set<std::string>(keys.always.begin(), keys.always.end()) == required);
  CHECK(frame.at("additionalProperties") == false);
}

TEST_CASE("a frame with extras round-trips, appears in the CSV and passes the schema", "[functional]") {
  std::vector<Frame> frames(4);
  for (std::size_t i = 0; i < frames.size(); ++i) {
    frames[i].tick = static_cast<std::int64_t>(i) * 5;
    frames[i].t_s = static_cast<double>(i) * 0.005;
    frames[i].n_beyond_braking = i;
  }
  // A component's fields in its own order (not alphabetical), one added later, one null, one NaN.
  frames[1].extra = {{"traffic.nearest_m", 4.25}, {"haptics.force_n", -0.0}};
  frames[2].extra = {{"traffic.nearest_m", std::nullopt}, {"haptics.force_n", 1e-9}, {"lesson.passed", 1.0}};
  frames[3].extra = {{"haptics.force_n", kNaN}};
  const auto s = withFrames(frames);
  const auto path = tempPath("extras.json").string();
  pav::recordings::writeSession(s, path);

  const auto back = pav::recordings::readSession(path);
  REQUIRE(back.frames.size() == 4);
  for (std::size_t i = 0; i < 4; ++i) {
    INFO("frame " << i);
    CHECK(pav::recordings::frameDifference(s.frames[i], back.frames[i]).empty());
    CHECK(back.frames[i].n_beyond_braking == i);
  }
  REQUIRE(back.frames[2].extra.size() == 3);
  CHECK(back.frames[2].extra[0].name == "traffic.nearest_m");  // the file's order, not the alphabet's
  CHECK_FALSE(back.frames[2].extra[0].value.has_value());
  CHECK(back.frames[2].extra[2].name == "lesson.passed");
  CHECK(std::signbit(*back.frames[1].extra[1].value));
  CHECK_FALSE(back.frames[3].extra[0].value.has_value());  // NaN is written as null
  CHECK(back.frames[0].extra.empty());
  CHECK(pav::recordings::sessionJson(back) == pav::recordings::sessionJson(s));

  const pav::test::SchemaValidator v;
  const auto j = nlohmann::json::parse(pav::recordings::sessionJson(s));
  INFO(v.errors(j));
  CHECK(v.errors(j).empty());
  auto bad = j;
  bad["frames"][1]["extra"]["Haptics"] = 1.0;  // names are lower case
  CHECK_FALSE(v.errors(bad).empty());
  bad = j;
  bad["frames"][1]["extra"]["haptics.force_n"] = "strong";
  CHECK_FALSE(v.errors(bad).empty());

  // The CSV: one column per name in first-seen order, empty where a frame lacks it or has no value.
  std::istringstream csv(pav::recordings::framesCsv(back));
  std::string line;
  std::getline(csv, line);
  const auto header = csvRow(line);
  REQUIRE(header.size() >= 4);
  CHECK(header[0] == "t");
  CHECK(std::vector<std::string>(header.end() - 3, header.end()) ==
        std::vector<std::string>{"traffic.nearest_m", "haptics.force_n", "lesson.passed"});
  CHECK(std::find(header.begin(), header.end(), "n_beyond_braking") != header.end());
  CHECK(std::find(header.begin(), header.end(), "f_rep_optical_x") == header.end());  // no frame has it
  std::vector<std::vector<std::string>> rows;
  while (std::getline(csv, line)) rows.push_back(csvRow(line));
  REQUIRE(rows.size() == 4);
  for (const auto& r : rows) CHECK(r.size() == header.size());
  const auto last3 = [](const std::vector<std::string>& r) {
    return std::vector<std::string>(r.end() - 3, r.end());
  };
  CHECK(last3(rows[0]) == std::vector<std::string>{"", "", ""});
  CHECK(last3(rows[1]) == std::vector<std::string>{"4.25", "-0", ""});
  CHECK(last3(rows[2]) == std::vector<std::string>{"", "1e-09", "1"});
  CHECK(last3(rows[3]) == std::vector<std::string>{"", "", ""});
}

TEST_CASE("the CSV keeps a strictly increasing time, optical columns when a frame has them", "[unit]") {
  std::vector<Frame> frames(3);
  frames[1].t_s = 0.005;
  frames[2].t_s = 0.005;  // a repeated time is left out
  frames[1].F_rep_C = Eigen::Vector3d(1.0, 2.0, 3.0);
  frames[2].F_rep_C = Eigen::Vector3d(7.0, 8.0, 9.0);
  frames[1].extra = {{"x", 5.0}};  // the name of a frame column: told apart
  const std::string csv = pav::recordings::framesCsv(withFrames(frames));
  std::istringstream in(csv);
  std::string line;
  std::getline(in, line);
  const auto header = csvRow(line);
  CHECK(header[0] == "t");
  CHECK(header[1] == "tick");
  CHECK(std::find(header.begin(), header.end(), "f_rep_optical_z") != header.end());
  CHECK(std::find(header.begin(), header.end(), "control_optical_x") == header.end());
  CHECK(header.back() == "extra.x");
  std::vector<std::string> lines;
  while (std::getline(in, line)) lines.push_back(line);
  REQUIRE(lines.size() == 2);
  CHECK(csvRow(lines[0]).size() == header.size());
  CHECK(lines[1].find(",1,2,3,5") != std::string::npos);
}

TEST_CASE("a field added after format 1's release: absent in old sessions, not compared there",
          "[functional]") {
  Frame recorded = oddFrame();  // as a session recorded before n_beyond_braking existed
  Frame replayed = recorded;
  replayed.n_beyond_braking = 3;
  replayed.extra = {{"haptics.force_n", 0.25}};

  // The old frame's text, read back: the key is missing, and that reads as absent.
  const std::string old_text = pav::recordings::frameText(recorded);
  REQUIRE(old_text.find("n_beyond_braking") == std::string::npos);
  auto s = withFrames({recorded});
  const auto path = tempPath("old.json").string();
  pav::recordings::writeSession(s, path);
  const auto back = pav::recordings::readSession(path);
  CHECK_FALSE(back.frames[0].n_beyond_braking.has_value());
  CHECK(back.frames[0].extra.empty());

  // Replay of the old frame passes; the other way round the new field is missing and named.
  CHECK(pav::recordings::frameDifference(back.frames[0], replayed).empty());
  CHECK(pav::recordings::frameDifference(replayed, back.frames[0]) ==
        "n_beyond_braking: recorded 3, replayed (absent)");
  Frame later = replayed;
  later.n_beyond_braking = 4;
  CHECK(pav::recordings::frameDifference(replayed, later) == "n_beyond_braking: recorded 3, replayed 4");
  later = replayed;
  later.extra[0].value = std::nullopt;
  CHECK(pav::recordings::frameDifference(replayed, later) ==
        "extra.haptics.force_n: recorded 0.25, replayed null");
  later.extra.clear();
  CHECK(pav::recordings::frameDifference(replayed, later) ==
        "extra.haptics.force_n: recorded 0.25, replayed (absent)");
  // Fields that existed from the start are compared as before, NaN and null alike.
  later = replayed;
  later.v_WB_W.x() = -kNaN;
  CHECK(pav::recordings::frameDifference(replayed, later).empty());
  later.t_s = 12.5;
  CHECK(pav::recordings::frameDifference(replayed, later) == "t: recorded 12.345, replayed 12.5");
}

TEST_CASE("bad extra fields in a file name the file, the frame and the name", "[functional]") {
  Frame f;
  f.extra = {{"haptics.force_n", 1.0}};
  const std::string good = pav::recordings::sessionJson(withFrames({f}));
  struct Case {
    const char* name;
    std::string from, to, expect;
  };
  const Case cases[] = {
      {"name", R"("haptics.force_n":1)", R"("Haptics":1)", "frames[0].extra.Haptics"},
      {"value", R"("haptics.force_n":1)", R"("haptics.force_n":"x")", "frames[0].extra.haptics.force_n"},
      {"object", R"("extra":{"haptics.force_n":1})", R"("extra":[1])", "frames[0].extra = [1]"},
      {"count", R"("n_nonfinite":0,)", R"("n_nonfinite":0,"n_beyond_braking":-1,)",
       "frames[0].n_beyond_braking = -1"},
  };
  for (const auto& c : cases) {
    INFO(c.name);
    std::string text = good;
    const auto at = text.find(c.from);
    REQUIRE(at != std::string::npos);
    text.replace(at, c.from.size(), c.to);
    const auto path = tempPath(std::string(c.name) + ".json").string();
    std::ofstream(path) << text;
    REQUIRE_THROWS_AS(pav::recordings::readSession(path), pav::recordings::ConfigError);
    REQUIRE_THROWS_WITH(pav::recordings::readSession(path),
                        Catch::Contains(path) && Catch::Contains(c.expect));
  }
}

TEST_CASE("extra names: what the schema allows", "[unit]") {
  using pav::recordings::validExtraName;
  CHECK(validExtraName("haptics.force_n"));
  CHECK(validExtraName("a"));
  CHECK(validExtraName("lesson2.step_3"));
  CHECK_FALSE(validExtraName(""));
  CHECK_FALSE(validExtraName("2fast"));
  CHECK_FALSE(validExtraName("_x"));
  CHECK_FALSE(validExtraName("Haptics"));
  CHECK_FALSE(validExtraName("a b"));
  CHECK_FALSE(validExtraName("a\"b"));
  CHECK_FALSE(validExtraName("a,b"));
  // Even an invalid name leaves valid JSON behind (the reader then refuses it by name).
  Frame f;
  f.extra = {{"a\"b", 1.0}};
  CHECK_NOTHROW(nlohmann::json::parse(pav::recordings::frameText(f)));
}
