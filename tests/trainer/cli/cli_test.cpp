// The executable as a user meets it: exit codes, messages, files.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "avoidance/converter.hpp"
#include "avoidance/field.hpp"
#include "trainer/cli/run_cli.hpp"

namespace {

namespace fs = std::filesystem;

using Result = pav::test::CliRun;

Result run(const std::string& args) {
  const fs::path dir = fs::temp_directory_path() / "pav_cli_test";
  fs::create_directories(dir);
  return pav::test::runCli(dir, args);
}

std::string temp(const std::string& name, const std::string& text = "") {
  const auto path = fs::temp_directory_path() / "pav_cli_test" / name;
  fs::create_directories(path.parent_path());
  if (!text.empty()) std::ofstream(path) << text;
  return path.string();
}

/// A session path a test records to: a run of an earlier test leaves it behind, and sessions are kept (file
/// policy).
std::string fresh(const std::string& name) {
  const auto path = temp(name);
  fs::remove(path);
  fs::remove(path + ".journal");
  return path;
}

}  // namespace

TEST_CASE("bad input: a message naming file, field and value, exit 2, no output left", "[functional]") {
  const std::string out = temp("never.json");
  fs::remove(out);
  struct Case {
    std::string scenario_text, expect;
  };
  const Case cases[] = {
      {R"({"field": {"r_soi": -1}})", "field.r_soi = -1"},
      {R"({"feild": {}})", "feild"},
      {R"({"field": {"mu": NaN}})", "malformed JSON"},
      {R"({"field": )", "malformed JSON"},
  };
  for (const auto& c : cases) {
    const auto scenario = temp("bad_scenario.json", c.scenario_text);
    const auto r = run("fly --scenario " + scenario + " --record " + out);
    INFO(c.scenario_text << " -> " << r.err);
    CHECK(r.status == 2);
    CHECK(r.err.find(scenario) != std::string::npos);
    CHECK(r.err.find(c.expect) != std::string::npos);
    CHECK_FALSE(fs::exists(out));
  }
  const auto missing = run("fly --scenario /nonexistent.json --record " + out);
  CHECK(missing.status == 2);
  CHECK(missing.err.find("/nonexistent.json") != std::string::npos);
  CHECK(run("fly --scenario " PAV_SOURCE_DIR
            "/assets/scenarios/paper-headon.json --record /nonexistent/dir/x.json")
            .status == 2);
  CHECK(run("fly").status == 2);
  CHECK(run("fly --scenario " PAV_SOURCE_DIR "/assets/scenarios/paper-headon.json --duration -3").status ==
        2);
}

TEST_CASE("fly records a session that parses and matches its summary", "[functional]") {
  const auto out = fresh("headon.json");
  const auto r = run(
      "fly --scenario " PAV_SOURCE_DIR "/assets/scenarios/paper-headon.json --duration 12 --record " + out);
  REQUIRE(r.status == 0);
  std::ifstream in(out);
  const auto j = nlohmann::json::parse(in);
  CHECK(j["header"]["format"] == "pavtrainer-session");
  CHECK(j["header"]["scenario"]["field"]["mu"] == 20.0);
  CHECK(j["frames"].size() == 12 * 200 + 1);
  CHECK(j["summary"]["collisions"] == 0);
  CHECK(j["frames"].back()["t"] == Approx(12.0));
}

TEST_CASE("experiment records optical-frame forces and a plot, --sensor picks the sensor", "[functional]") {
  const auto out = fresh("experiment.json"), png = temp("experiment.png");
  const auto r =
      run("experiment --scenario " PAV_SOURCE_DIR
          "/assets/scenarios/experiment-forward-backward.json --duration 8 --sensor depth --record " +
          out + " --plot " + png);
  REQUIRE(r.status == 0);
  std::ifstream in(out);
  const auto j = nlohmann::json::parse(in);
  CHECK(j["header"]["sensor"] == "depth");
  CHECK(j["header"]["scenario"]["sensor"]["type"] == "depth");
  bool pushed_back = false;
  for (const auto& f : j["frames"]) pushed_back = pushed_back || f["f_rep_optical"][2].get<double>() < -1.0;
  CHECK(pushed_back);
  std::ifstream png_in(png, std::ios::binary);
  char magic[4] = {};
  png_in.read(magic, 4);
  CHECK(std::string(magic + 1, 3) == "PNG");
  CHECK(
      run("experiment --scenario " PAV_SOURCE_DIR "/assets/scenarios/experiment-up-down.json --sensor sonar")
          .status == 2);
  CHECK(run("fly --scenario " PAV_SOURCE_DIR "/assets/scenarios/paper-headon.json --sensor sonar").status ==
        2);
}

TEST_CASE("fly --sensor stereo flies the head-on case through the camera", "[functional]") {
  const auto out = fresh("headon_stereo.json");
  const auto r = run("fly --scenario " PAV_SOURCE_DIR
                     "/assets/scenarios/paper-headon-stereo.json --duration 5 --record " +
                     out);
  REQUIRE(r.status == 0);
  std::ifstream in(out);
  const auto j = nlohmann::json::parse(in);
  CHECK(j["header"]["sensor"] == "stereo");
  // The first cloud arrives after the 50 ms latency: stale until then, recorded.
  CHECK(j["events"][0]["type"] == "sensor_stale");
  CHECK(j["events"][1]["type"] == "sensor_fresh");
  CHECK(j["events"][1]["t"].get<double>() == Approx(0.05));
}

TEST_CASE("field: the case tool agrees with the field library", "[functional]") {
  const auto input = temp("case.json", R"({"params": {"mu": 20, "r_soi": 5},
      "vehicle_velocity": [2, 0, 0], "points": [[3, 0.5, 0], [1, 0, 0], [-2, 0, 0], [30, 0, 0]]})");
  const auto out = temp("case_out.json");
  REQUIRE(run("field --input " + input + " --output " + out).status == 0);
  std::ifstream in(out);
  const auto j = nlohmann::json::parse(in);
  pav::avoidance::FieldParams params;
  const auto p0 = pav::avoidance::pointField(params, Eigen::Vector3d(3, 0.5, 0), Eigen::Vector3d(2, 0, 0));
  CHECK(j["points"][0]["potential"].get<double>() == Approx(p0.potential).epsilon(1e-14));
  CHECK(j["points"][0]["force"][0].get<double>() == Approx(p0.force_B.x()).epsilon(1e-14));
  CHECK(j["points"][1]["potential"].is_number());  // r = 1 > r_m = 0.4
  CHECK(j["points"][2]["potential"] == 0.0);       // behind: outside the FOV
  CHECK(j["points"][3]["in_soi"] == false);
  CHECK(j["n_in_soi"] == 2);
  const auto corr =
      pav::avoidance::convert(pav::avoidance::ConverterParams{},
                              Eigen::Vector3d(j["force_total"][0], j["force_total"][1], j["force_total"][2]));
  CHECK(j["control"][1].get<double>() == Approx(corr.pitch));
  CHECK(j["control"][1].get<double>() < 0.0);  // an obstacle ahead pitches the nose up

  // --out is the main output's name (README, "pavtrainer"); --output its older name: the same bytes.
  const auto out2 = temp("case_out2.json");
  REQUIRE(run("field --input " + input + " --out " + out2).status == 0);
  std::ifstream in2(out2), in1(out);
  CHECK(std::string(std::istreambuf_iterator<char>(in2), {}) ==
        std::string(std::istreambuf_iterator<char>(in1), {}));

  const auto bad = temp("case_bad.json", R"({"params": {"mu": 20, "colour": 1}})");
  const auto r = run("field --input " + bad);
  CHECK(r.status == 2);
  CHECK(r.err.find("params.colour") != std::string::npos);
}

TEST_CASE("field --grid writes the Figure 2 potential as CSV and PNG", "[functional]") {
  const auto input = temp("fig2.json", R"({"params": {"mu": 200, "r_soi": 30, "a_max": 5, "fov_h_deg": 360,
      "fov_v_deg": 360}})");
  const auto csv = temp("fig2.csv"), png = temp("fig2.png");
  // r_m = v^2 / (2 a) = 5 m with v = sqrt(50)
  REQUIRE(run("field --input " + input +
              " --grid xy --cells 41 --extent 40 --approach-speed 7.0710678118654755 --csv " + csv +
              " --png " + png)
              .status == 0);
  std::ifstream in(csv);
  std::string line;
  std::getline(in, line);
  CHECK(line == "x,y,potential");
  int rows = 0, infinite = 0;
  while (std::getline(in, line)) {
    ++rows;
    double x, y;
    char comma;
    std::istringstream s(line);
    s >> x >> comma >> y >> comma;
    std::string u;
    s >> u;
    const double r = std::hypot(x, y);
    if (u == "inf") {
      ++infinite;
      REQUIRE(r <= 5.0 + 1e-9);
    } else if (r - 5.0 >= 30.0) {
      REQUIRE(std::stod(u) == 0.0);
    } else if (r > 5.0) {
      REQUIRE(std::stod(u) == Approx(200.0 * (1.0 / (r - 5.0) - 1.0 / 30.0)).epsilon(1e-5));
    }
  }
  CHECK(rows == 41 * 41);
  CHECK(infinite > 0);
  std::ifstream png_in(png, std::ios::binary);
  char magic[8] = {};
  png_in.read(magic, 8);
  CHECK(std::string(magic + 1, 3) == "PNG");
}

namespace {

std::string slurp(const std::string& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

// Starts pavtrainer in the background; returns its pid.
pid_t spawn(const std::vector<std::string>& args) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    std::vector<char*> argv{const_cast<char*>(PAV_TRAINER_EXE)};
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    std::freopen("/dev/null", "w", stdout);
    ::execv(PAV_TRAINER_EXE, argv.data());
    ::_exit(127);
  }
  return pid;
}

std::size_t lines(const std::string& path) {
  const auto text = slurp(path);
  return static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n'));
}

void waitForLines(const std::string& path, std::size_t n) {
  for (int i = 0; i < 500 && (!fs::exists(path) || lines(path) < n); ++i) ::usleep(10000);
}

}  // namespace

TEST_CASE("kill -9 mid-flight: recover writes a valid aborted session of every flushed frame",
          "[functional]") {
  const auto out = temp("killed.json");
  fs::remove(out);
  fs::remove(out + ".journal");
  const pid_t pid = spawn({"fly", "--scenario", PAV_SOURCE_DIR "/assets/scenarios/paper-headon.json",
                           "--record", out, "--duration", "60", "--pace", "4"});
  waitForLines(out + ".journal", 202);  // the header and 2 s of frames
  ::kill(pid, SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
  REQUIRE(WIFSIGNALED(status));
  CHECK_FALSE(fs::exists(out));  // never a half-written session
  const std::size_t journal_lines = lines(out + ".journal");
  // The operator simply flies again: refused while the journal waits for recover, the journal untouched.
  const auto rerun = run(
      "fly --scenario " PAV_SOURCE_DIR "/assets/scenarios/paper-headon.json --duration 1 --record " + out);
  CHECK(rerun.status == 2);
  CHECK(rerun.err.find("pavtrainer recover " + out + ".journal") != std::string::npos);
  CHECK(lines(out + ".journal") == journal_lines);
  const auto r = run("recover " + out + ".journal");
  REQUIRE(r.status == 0);
  std::ifstream in(out);
  const auto j = nlohmann::json::parse(in);
  CHECK(j["summary"]["status"] == "aborted");
  CHECK(j["frames"].size() + 1 >= journal_lines - 1);  // every complete line (a torn one may be dropped)
  CHECK(j["frames"].size() >= 200);
  // Recover never overwrites.
  const auto again = run("recover " + out + ".journal");
  CHECK(again.status == 2);
  CHECK(again.err.find("exists already") != std::string::npos);
}

TEST_CASE("SIGTERM ends the session cleanly with status aborted", "[functional]") {
  const auto out = temp("terminated.json");
  fs::remove(out);
  const pid_t pid = spawn({"fly", "--scenario", PAV_SOURCE_DIR "/assets/scenarios/paper-headon.json",
                           "--record", out, "--duration", "60", "--pace", "4"});
  waitForLines(out + ".journal", 50);
  ::kill(pid, SIGTERM);
  int status = 0;
  ::waitpid(pid, &status, 0);
  REQUIRE(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 128 + SIGTERM);
  std::ifstream in(out);
  const auto j = nlohmann::json::parse(in);
  CHECK(j["summary"]["status"] == "aborted");
  CHECK(j["frames"].size() > 40);
  CHECK(j["frames"].back()["t"].get<double>() < 59.0);
  CHECK_FALSE(fs::exists(out + ".journal"));  // superseded by the session
}

TEST_CASE("replay, analyze and export from the command line", "[functional]") {
  const auto a = fresh("cli_a.json"), b = fresh("cli_b.json");
  REQUIRE(run("fly --scenario " PAV_SOURCE_DIR
              "/assets/scenarios/paper-headon.json --duration 10 --condition assist "
              "--participant P1 --record " +
              a)
              .status == 0);
  REQUIRE(run("fly --scenario " PAV_SOURCE_DIR
              "/assets/scenarios/paper-headon.json --duration 10 --condition none "
              "--participant P1 --no-assist --record " +
              b)
              .status == 0);
  CHECK(run("replay " + a).status == 0);
  const auto flown = fresh("cli_flown.json");
  REQUIRE(run("fly --scenario " PAV_SOURCE_DIR
              "/assets/scenarios/paper-headon.json --duration 10 --pilot replay:" +
              a + " --record " + flown)
              .status == 0);
  const auto ja = nlohmann::json::parse(slurp(a)), jf = nlohmann::json::parse(slurp(flown));
  CHECK(jf["header"]["pilot"] == "replay");
  CHECK(jf["frames"].back()["position"] ==
        ja["frames"].back()["position"]);  // the recorded inputs, the same flight
  const auto whatif = fresh("cli_whatif.json");
  CHECK(run("replay " + a + " --set field.mu=40 --record " + whatif).status == 0);
  CHECK(run("replay " + a + " --set field.mu=40").status == 2);  // a what-if must be recorded
  const auto csv = temp("cli_an.csv"), json = temp("cli_an.json");
  REQUIRE(run("analyze " + a + " " + b + " " + whatif + " --csv " + csv + " --json " + json).status == 0);
  const auto an = nlohmann::json::parse(slurp(json));
  CHECK(an["sessions"].size() == 3);
  CHECK(an["conditions"].size() == 2);
  CHECK(an["conditions"][0]["condition"] == "assist");
  CHECK(an["conditions"][0]["n_sessions"] == 2);
  CHECK(an["sessions"][1]["metrics"]["collisions"].get<int>() >= 1);
  CHECK(slurp(csv).rfind("kind,session,participant,condition", 0) == 0);
  const auto frames = temp("cli_frames.csv");
  REQUIRE(run("export " + a + " --csv " + frames).status == 0);
  std::istringstream rows(slurp(frames));
  std::string row;
  std::getline(rows, row);
  CHECK(row.rfind("t,tick,x,y,z", 0) == 0);
  double last = -1;
  int n = 0;
  while (std::getline(rows, row)) {
    const double t = std::stod(row.substr(0, row.find(',')));
    REQUIRE(t > last);  // strictly increasing time
    last = t;
    ++n;
  }
  CHECK(n == 2001);
}

TEST_CASE("bad session files: exit 2, message names file and place, nothing overwritten", "[functional]") {
  const auto truncated = temp("trunc.json", "{\"header\": {\"format\": \"pavtrainer-session\", \"format_ver");
  const auto wrong = temp("wrong.json", R"({"header": {"format": "pavtrainer-session", "format_version": 9},
      "frames": [], "events": [], "summary": {}})");
  const auto csv = temp("keep.csv", "precious\n");
  for (const auto& cmd : {"replay " + truncated, "analyze " + truncated,
                          "export " + truncated + " --csv " + csv, "replay " + wrong}) {
    const auto r = run(cmd);
    INFO(cmd << " -> " << r.err);
    CHECK(r.status == 2);
    CHECK((r.err.find(truncated) != std::string::npos || r.err.find(wrong) != std::string::npos));
  }
  CHECK(run("replay " + wrong).err.find("format_version = 9") != std::string::npos);
  CHECK(slurp(csv) == "precious\n");
  const auto not_journal = temp("nj.journal", "{\"frame\": {}}\n");
  const auto r = run("recover " + not_journal + " --output " + temp("nj_out.json"));
  CHECK(r.status == 2);
  CHECK(r.err.find("not a pavtrainer journal") != std::string::npos);
  CHECK_FALSE(fs::exists(temp("nj_out.json")));
}

TEST_CASE("built-in names: a scenario, a pilot script, a stick configuration, an unknown name lists them",
          "[functional]") {
  CHECK(run("fly --scenario paper-headon --duration 0.5").status == 0);
  CHECK(run("fly --scenario paper-headon.json --duration 0.5 --pilot script:careless").status == 0);
  const auto fly = run("fly --scenario paper-tailon");
  CHECK(fly.status == 2);
  CHECK_THAT(fly.err, Catch::Contains("--scenario = paper-tailon") &&
                          Catch::Contains("paper-headon, paper-headon-stereo"));
  const auto exp = run("experiment --scenario experiment-sideways");
  CHECK(exp.status == 2);
  CHECK_THAT(exp.err, Catch::Contains("experiment-sideways") && Catch::Contains("experiment-up-down"));
  const auto script = run("fly --scenario paper-headon --pilot script:reckless");
  CHECK(script.status == 2);
  CHECK_THAT(script.err, Catch::Contains("reckless") && Catch::Contains("careless"));
  // The stick file resolves before any device is looked for.
  const auto stick = run("fly --scenario paper-headon --pilot joystick --stick mode3");
  CHECK(stick.status == 2);
  CHECK_THAT(stick.err, Catch::Contains("--stick = mode3") && Catch::Contains("stick-mode2"));
}
