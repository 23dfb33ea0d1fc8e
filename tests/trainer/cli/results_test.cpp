// What the results commands tell a user: closed- and open-loop what-ifs, crashed sessions,
// provenance in the header, analyze's tidy output. Runs the executable only, so it builds in seconds.
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "support/csv_rows.hpp"
#include "trainer/cli/run_cli.hpp"

namespace {

namespace fs = std::filesystem;

using Result = pav::test::CliRun;
using pav::test::csvRows;
using pav::test::slurp;

fs::path dir() {
  return pav::test::processFolder("pav_results_test");
}

Result run(const std::string& args) {
  return pav::test::runCli(dir(), args);
}

std::string path(const std::string& name) {
  const fs::path p = dir() / name;
  fs::remove(p);
  return p.string();
}

const std::string kHeadon = PAV_SOURCE_DIR "/assets/scenarios/paper-headon.json";

// Everything after the header: frames, events and summary, byte for byte as written.
std::string body(const std::string& session_file) {
  const std::string text = slurp(session_file);
  const auto at = text.find("\n\"frames\": [");
  REQUIRE(at != std::string::npos);
  return text.substr(at);
}

nlohmann::json header(const std::string& session_file) {
  return nlohmann::json::parse(slurp(session_file))["header"];
}

}  // namespace

TEST_CASE("fly --set is a closed-loop what-if: the same bytes as flying the edited scenario file",
          "[functional]") {
  const std::string pilot = GENERATE(std::string("cruise"), std::string("script:careless"));
  INFO("--pilot " << pilot);
  nlohmann::json edited = nlohmann::json::parse(slurp(kHeadon));
  edited["field"]["mu"] = 40.0;
  edited["field"]["r_soi"] = 6.0;
  const std::string edited_file = path("headon-mu40.json");
  std::ofstream(edited_file) << edited.dump(1);

  const std::string by_file = path("by-file.json"), by_set = path("by-set.json");
  const std::string common = " --duration 9 --pilot " + pilot + " --record ";
  REQUIRE(run("fly --scenario " + edited_file + common + by_file).status == 0);
  const Result set =
      run("fly --scenario " + kHeadon + " --set field.mu=40 --set field.r_soi=6" + common + by_set);
  REQUIRE(set.status == 0);
  CHECK(set.out.find("what-if      closed loop") == 0);
  CHECK(body(by_set) == body(by_file));
  const auto h_set = header(by_set), h_file = header(by_file);
  CHECK(h_set["scenario"] == h_file["scenario"]);
  CHECK(h_set["what_if"] == "closed_loop");
  CHECK(h_set["overrides"] == nlohmann::json::array({"field.mu=40", "field.r_soi=6"}));
  CHECK(h_file["what_if"] == "");
  // A closed loop differs from the open loop: the pilot reacted to the change.
  const std::string base = path("base.json"), open = path("open.json");
  REQUIRE(run("fly --scenario " + kHeadon + common + base).status == 0);
  const Result replay = run("replay " + base + " --set field.mu=40 --set field.r_soi=6 --record " + open);
  REQUIRE(replay.status == 0);
  CHECK(header(open)["what_if"] == "open_loop");
  CHECK(body(open) != body(by_set));

  CHECK(run("fly --scenario " + kHeadon + " --set field.muu=40 --duration 1").status == 2);
}

TEST_CASE("replay --set says it is open loop, and warns when the flight drifts more than 1 m",
          "[functional]") {
  const std::string base = path("base12.json"), far = path("mu40.json"), same = path("same.json");
  REQUIRE(run("fly --scenario " + kHeadon + " --duration 12 --record " + base).status == 0);
  const Result drifted = run("replay " + base + " --set field.mu=40 --record " + far);
  REQUIRE(drifted.status == 0);
  CHECK(drifted.out.find("what-if      OPEN LOOP") == 0);
  CHECK(drifted.out.find("the recorded stick") != std::string::npos);
  CHECK(drifted.err.find("warning: the open-loop what-if drifted") != std::string::npos);
  CHECK(header(far)["what_if"] == "open_loop");
  CHECK(header(far)["replay_of"] == base);
  // A change that changes nothing drifts 0 m: no warning.
  const Result still = run("replay " + base + " --set field.deadband=0 --record " + same);
  REQUIRE(still.status == 0);
  CHECK(still.out.find("drift        at most 0.000 m") != std::string::npos);
  CHECK(still.err.empty());
  CHECK(body(same) == body(base));
}

TEST_CASE("fly --end-on-collision: status crashed, outcome CRASH first, and it replays bit for bit",
          "[functional]") {
  const std::string crashed = path("crashed.json");
  const Result r = run("fly --scenario " + kHeadon + " --no-assist --end-on-collision --record " + crashed);
  REQUIRE(r.status == 0);
  CHECK(r.out.find("outcome      CRASH: hit obstacle 1 at 1.8") == 0);
  CHECK(r.out.find("(crashed,") != std::string::npos);
  const auto j = nlohmann::json::parse(slurp(crashed));
  CHECK(j["summary"]["status"] == "crashed");
  CHECK(j["summary"]["outcome"] == "CRASH");
  CHECK(j["summary"]["metrics"]["standoff"].is_null());
  CHECK(j["summary"]["metrics"]["disagreement"].is_null());
  CHECK(j["frames"].back()["in_contact"] == true);
  const Result again = run("replay " + crashed);
  CHECK(again.status == 0);
  CHECK(again.out.find("replay identical") == 0);
}

TEST_CASE("the header's provenance: the pilot script, the participant's id and parameters, separate seeds",
          "[functional]") {
  const std::string script_file = PAV_SOURCE_DIR "/assets/pilots/operators-airway.json";
  const nlohmann::json script = nlohmann::json::parse(slurp(script_file));
  const std::string a = path("novice.json");
  const std::string fly = "fly --scenario " + kHeadon + " --duration 2 --pilot script:operators-airway ";
  REQUIRE(run(fly + "--participant 2 --condition assist --record " + a).status == 0);
  const auto h = header(a);
  CHECK(h["participant"] == "novice");  // index 2 of the script is stored as the participant's id
  CHECK(h["pilot_script"]["content"] == script);
  CHECK(h["pilot_script"]["path"].get<std::string>().ends_with("operators-airway.json"));
  const auto& model = h["participant_model"];
  CHECK(model["id"] == "novice");
  CHECK(model["reaction_delay"] == script["participants"][2]["reaction_delay"]);
  CHECK(model["gain"] == script["participants"][2]["gain"]);
  CHECK(model["remnant"] == script["participants"][2]["remnant"]);
  CHECK(h["seeds"]["world"] == h["seed"]);
  CHECK(h["seeds"]["world"] == h["scenario"]["seed"]);
  CHECK(h["seeds"]["participant"] == model["seed"]);
  CHECK(h["seeds"]["participant"] != h["seed"]);
  // The pilot that flew used that seed (its description in the header says so).
  CHECK(h["input_device"]["mapping"].get<std::string>().find(
            "seed " + std::to_string(model["seed"].get<std::uint64_t>())) != std::string::npos);
  CHECK(h["assist"] == true);
  CHECK(h["assist_mode"] == "paper");
  CHECK(h["haptics"] == "none");
  CHECK(model["haptic_yield"] == 0.5);  // the operator model's default (input/human_operator.hpp)

  SECTION("--participant-seed changes the participant's noise, not the world") {
    const std::string b = path("novice-seed7.json");
    REQUIRE(run(fly + "--participant novice --participant-seed 7 --record " + b).status == 0);
    const auto hb = header(b);
    CHECK(hb["seeds"]["world"] == h["seeds"]["world"]);
    CHECK(hb["seeds"]["participant"] != h["seeds"]["participant"]);
    CHECK(hb["scenario"] == h["scenario"]);  // the same world: scenario, seed and all
  }
  SECTION("the participant's seed follows the id, not the place in the list") {
    nlohmann::json reordered = script;
    std::swap(reordered["participants"][0], reordered["participants"][2]);
    const std::string file = path("reordered.json");
    std::ofstream(file) << reordered.dump(1);
    const std::string b = path("novice-reordered.json");
    REQUIRE(run("fly --scenario " + kHeadon + " --duration 2 --pilot script:" + file +
                " --participant novice --record " + b)
                .status == 0);
    CHECK(header(b)["seeds"]["participant"] == h["seeds"]["participant"]);
  }
  SECTION("a cruise pilot has no script and no participant model") {
    const std::string b = path("cruise.json");
    REQUIRE(run("fly --scenario " + kHeadon + " --duration 1 --no-assist --record " + b).status == 0);
    const auto hb = header(b);
    CHECK(hb["pilot_script"].is_null());
    CHECK(hb["participant_model"].is_null());
    CHECK(hb["seeds"]["participant"].is_null());
    CHECK(hb["assist"] == false);
  }
}

TEST_CASE("fly --condition is checked against the assist: a mismatch is exit 2 and nothing is written",
          "[functional]") {
  const std::string out = path("mismatch.json");
  const std::string fly = "fly --scenario " + kHeadon + " --duration 1 --record " + out;
  for (const std::string label : {"assist", "Assisted", "assist-on"}) {
    const Result r = run(fly + " --no-assist --condition " + label);
    CHECK(r.status == 2);
    CHECK(r.err.find("--condition = " + label) != std::string::npos);
    CHECK_FALSE(fs::exists(out));
  }
  for (const std::string label : {"noassist", "no-assist", "assist_off", "unassisted", "haptics"}) {
    const Result r = run(fly + " --condition " + label);
    CHECK(r.status == 2);
    CHECK_FALSE(fs::exists(out));
  }
  CHECK(run(fly + " --no-assist --condition no_assist").status == 0);
  fs::remove(out);
  CHECK(run(fly + " --condition B").status == 0);  // a label naming neither is not checked
}

TEST_CASE("analyze: --skip-invalid, a tidy --long CSV read back, summaries in their own file",
          "[functional]") {
  const std::string a = path("an-assist.json"), b = path("an-noassist.json");
  const std::string fly = "fly --scenario " + kHeadon + " --duration 8 --participant P1 --record ";
  REQUIRE(run(fly + a + " --condition assist").status == 0);
  REQUIRE(run(fly + b + " --condition noassist --no-assist").status == 0);
  const std::string stray = PAV_SOURCE_DIR "/assets/pilots/operators-airway.json";  // not a session
  const std::string wide = path("an.csv"), tidy = path("an-long.csv"), summary = path("an-summary.csv");
  const std::string outputs = " --csv " + wide + " --long " + tidy + " --summary-csv " + summary;

  // Without --skip-invalid the stray file is an error naming it, and nothing is written.
  const Result strict = run("analyze " + a + " " + stray + " " + b + outputs);
  CHECK(strict.status == 2);
  CHECK(strict.err.find("operators-airway.json") != std::string::npos);
  CHECK_FALSE(fs::exists(tidy));
  CHECK_FALSE(fs::exists(wide));

  const Result r = run("analyze " + a + " " + stray + " " + b + outputs + " --skip-invalid");
  REQUIRE(r.status == 0);
  CHECK(r.err.find("warning: skipped " + stray) != std::string::npos);
  CHECK(r.out.find("skipped 1 of 3 files") != std::string::npos);
  CHECK(r.out.find("(1/1)") != std::string::npos);

  // The long CSV: one row per session and metric, in order, units with them.
  const auto rows = csvRows(slurp(tidy));
  REQUIRE(!rows.empty());
  CHECK(rows[0] == std::vector<std::string>{"session", "participant", "condition", "assist", "assist_mode",
                                            "haptics", "task", "seed", "position", "metric", "value",
                                            "unit"});
  // the metrics, then the airspace columns, the haptic cue statistics, the NASA-TLX and the SAGAT (empty
  // here)
  const std::size_t n_metrics = 13 + 27 + 11 + 8 + 5;
  REQUIRE(rows.size() == 1 + 2 * n_metrics);
  const auto find = [&](const std::string& session, const std::string& metric) {
    for (const auto& row : rows) {
      if (row.size() == 12 && row[0] == session && row[9] == metric) return row;
    }
    FAIL("no row for " << session << " " << metric);
    return std::vector<std::string>{};
  };
  for (std::size_t i = 1; i < rows.size(); ++i) {
    REQUIRE(rows[i].size() == 12);
    CHECK(rows[i][0] == (i <= n_metrics ? a : b));
    CHECK(rows[i][1] == "P1");
  }
  CHECK(find(a, "collisions")[10] == "0");
  CHECK(std::stoi(find(b, "collisions")[10]) >= 1);  // it hits the cube (and again after bouncing off)
  CHECK(find(b, "collisions")[3] == "0");            // assist off
  CHECK(find(a, "collisions")[2] == "assist");
  CHECK(find(a, "collisions")[4] == "paper");  // the assist's mode, as the scenario names it
  CHECK(find(a, "collisions")[5] == "none");   // no haptic law
  CHECK(find(b, "standoff")[10].empty());      // a crash has no stand-off: empty, not 0
  CHECK(find(a, "min_separation")[11] == "m");
  CHECK(std::stod(find(a, "min_separation")[10]) > 0.5);

  // The wide CSV is session rows only; the summaries are in theirs, with n of N.
  const auto wide_rows = csvRows(slurp(wide));
  CHECK(wide_rows.size() == 3);
  for (std::size_t i = 1; i < wide_rows.size(); ++i) CHECK(wide_rows[i][0] == "session");
  const auto sums = csvRows(slurp(summary));
  CHECK(sums[0] ==
        std::vector<std::string>{"condition", "metric", "unit", "n_defined", "n_sessions", "mean", "sd"});
  CHECK(sums.size() == 1 + 2 * n_metrics);
  bool standoff_noassist = false;
  for (const auto& row : sums) {
    if (row[0] == "noassist" && row[1] == "standoff") {
      standoff_noassist = true;
      CHECK(row[3] == "0");
      CHECK(row[4] == "1");
      CHECK(row[5].empty());
    }
  }
  CHECK(standoff_noassist);
}

TEST_CASE("export: every frame field (optical columns of an experiment), a units sidecar, t from the tick",
          "[functional]") {
  const std::string fixture = PAV_SOURCE_DIR "/tests/fixtures/sessions/experiment-forward-backward-4s.json";
  const std::string csv = path("exp.csv"), units = path("exp-units.csv");
  REQUIRE(run("export " + fixture + " --csv " + csv + " --units " + units).status == 0);
  const auto rows = csvRows(slurp(csv));
  const auto& header = rows.front();
  for (const char* column :
       {"t", "tick", "f_rep_optical_x", "f_rep_optical_z", "control_optical_y", "clearance"})
    CHECK(std::find(header.begin(), header.end(), column) != header.end());
  const auto u = csvRows(slurp(units));
  REQUIRE(u.size() == header.size() + 1);
  for (std::size_t k = 0; k < header.size(); ++k) CHECK(u[k + 1][0] == header[k]);
  CHECK(u[1][1] == "s");  // t
  const auto tick_col =
      static_cast<std::size_t>(std::find(header.begin(), header.end(), "tick") - header.begin());
  const auto session = nlohmann::json::parse(slurp(fixture));
  const double hz = session["header"]["rates"]["physics_hz"].get<double>();
  for (std::size_t i = 1; i < rows.size(); ++i) {
    const double t = static_cast<double>(std::stoll(rows[i][tick_col])) / hz;
    REQUIRE(std::stod(rows[i][0]) == t);  // exactly tick / physics_hz, shortest text
  }
}

TEST_CASE(
    "a session recorded as .json.zst: the zstd tool's plain bytes, and analyze, export, replay read it alike",
    "[functional]") {
  const std::string plain = path("zs.json"), packed = path("zs.json.zst");
  REQUIRE(run("fly --scenario " + kHeadon + " --duration 4 --record zs.json").status == 0);
  const auto fly = run("fly --scenario " + kHeadon + " --duration 4 --record zs.json.zst");
  INFO(fly.err);
  REQUIRE(fly.status == 0);
  CHECK(!fs::exists(packed + ".journal"));
  CHECK(fs::file_size(packed) * 3 < fs::file_size(plain));
  CHECK(pav::test::sessionText(packed) == slurp(plain));  // the zstd tool: exactly the plain bytes
  // analyze: the same lines and CSV, the file's name aside.
  const auto named = [](std::string text) {
    for (std::size_t at; (at = text.find("zs.json.zst")) != std::string::npos;)
      text.replace(at, 11, "zs.json");
    return text;
  };
  const auto a = run("analyze zs.json --csv a.csv"), b = run("analyze zs.json.zst --csv b.csv");
  REQUIRE(a.status == 0);
  REQUIRE(b.status == 0);
  CHECK(named(b.out) == a.out);
  CHECK(named(slurp(dir() / "b.csv")) == slurp(dir() / "a.csv"));
  REQUIRE(run("export zs.json --csv a-frames.csv").status == 0);
  REQUIRE(run("export zs.json.zst --csv b-frames.csv").status == 0);
  CHECK(slurp(dir() / "b-frames.csv") == slurp(dir() / "a-frames.csv"));
  // replay re-flies it bit for bit, and records compressed when asked.
  const auto replay = run("replay zs.json.zst --record zs-replay.json.zst --overwrite");
  INFO(replay.out << replay.err);
  CHECK(replay.status == 0);
  const std::string magic = slurp(dir() / "zs-replay.json.zst").substr(0, 4);
  CHECK(magic == std::string("\x28\xb5\x2f\xfd", 4));
  // Truncated: exit 2, the file named, nothing else said to be read.
  const std::string bytes = slurp(packed);
  std::ofstream(dir() / "zs-cut.json.zst", std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  for (const char* command : {"analyze", "replay", "export"}) {
    INFO(command);
    const auto cut = run(std::string(command) + " zs-cut.json.zst" +
                         (std::string(command) == "export" ? " --csv cut.csv" : ""));
    CHECK(cut.status == 2);
    CHECK_THAT(cut.err, Catch::Contains("zs-cut.json.zst") && Catch::Contains("truncated zstd stream"));
  }
  CHECK(!fs::exists(dir() / "cut.csv"));
}
