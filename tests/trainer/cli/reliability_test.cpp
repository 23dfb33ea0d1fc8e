// The second fault campaign (design/reviews/reliability-2026-12-22.md) through the real executable:
// generated scripts and printed command lines run by a real bash execute only the command (a property test
// over random bytes), study.json parses back to the paths it names, damaged results are flown again, a
// signalled `batch --jobs` leaves no orphan and no temporary file, and bad input is exit 2 with
// `FILE: FIELD = VALUE: RULE` and nothing written.
#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <thread>

#include "trainer/cli/run_cli.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

using Result = pav::test::CliRun;
using pav::test::shellWord;
using pav::test::slurp;

const fs::path& dir() {
  static const fs::path d = pav::test::processFolder("pav_reliability");
  return d;
}

std::string at(const std::string& name) {
  return (dir() / name).string();
}

void put(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

// Runs the executable with args (already quoted for sh) in dir().
Result run(const std::string& args, const std::string& env = "") {
  return pav::test::runCli(dir(), args, env, 120);
}

// Starts `pavtrainer ARGS...` in dir() in the background (own_group: as a shell runs a job, in a process
// group of its own), its output thrown away; returns its pid.
pid_t startInBackground(const std::vector<std::string>& args, bool own_group = false) {
  std::vector<char*> argv{const_cast<char*>(PAV_TRAINER_EXE)};
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const pid_t pid = ::fork();
  if (pid == 0) {
    if (own_group) ::setpgid(0, 0);
    ::chdir(dir().c_str());
    const int null = ::open("/dev/null", O_WRONLY);
    ::dup2(null, 1);
    ::dup2(null, 2);
    ::execv(PAV_TRAINER_EXE, argv.data());
    ::_exit(127);
  }
  if (own_group && pid > 0) ::setpgid(pid, pid);
  return pid;
}

json tinyExperiment() {
  return json::parse(std::ifstream(PAV_SOURCE_DIR "/assets/studies/tiny.json"));
}

// The tiny study as NAME.json (named NAME-t, DURATION ticks a cell) and its results folder NAME made afresh
// by a first batch run of cell 0, which writes the folder and its index.
void freshStudyFolder(const std::string& name, int duration) {
  json x = tinyExperiment();
  x["name"] = name + "-t";
  x["duration"] = duration;
  put(at(name + ".json"), x.dump());
  fs::remove_all(at(name));
  REQUIRE(run("batch " + name + ".json --out " + name + " --index 0").status == 0);
}

// NUL-separated words.
std::vector<std::string> splitNul(const std::string& text) {
  std::vector<std::string> v;
  std::size_t start = 0;
  for (std::size_t i = 0; i < text.size(); ++i)
    if (text[i] == '\0') {
      v.push_back(text.substr(start, i - start));
      start = i + 1;
    }
  return v;
}

// Every file under d whose name contains what.
std::vector<std::string> filesWith(const std::string& d, const std::string& what) {
  std::vector<std::string> v;
  std::error_code ec;
  for (const auto& e : fs::recursive_directory_iterator(d, ec))
    if (e.path().filename().string().find(what) != std::string::npos) v.push_back(e.path().string());
  return v;
}

// Whether a file or folder named exactly one of names exists under d (what an injected `touch` makes).
bool anyNamed(const std::string& d, const std::vector<std::string>& names) {
  std::error_code ec;
  for (const auto& e : fs::recursive_directory_iterator(d, ec))
    if (std::find(names.begin(), names.end(), e.path().filename().string()) != names.end()) return true;
  return false;
}

// Processes (other than this one) whose command line holds what.
int processesWith(const std::string& what) {
  int n = 0;
  for (const auto& e : fs::directory_iterator("/proc")) {
    const std::string name = e.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos || name == std::to_string(::getpid()))
      continue;
    std::string cmd = slurp((e.path() / "cmdline").string());
    if (cmd.find(what) != std::string::npos && cmd.find("timeout") == std::string::npos) ++n;
  }
  return n;
}

}  // namespace

TEST_CASE("batch --print-command: the printed line run by bash executes only the cell with its exact argv",
          "[functional]") {
  // A fake pavtrainer first on the PATH: it writes its folder and argv, NUL-separated.
  const std::string bin = at("fakebin"), argv_file = at("argv.bin");
  fs::create_directories(bin);
  put(bin + "/pavtrainer", "#!/bin/sh\nprintf '%s\\0' \"$PWD\" \"$@\" > \"$ARGV_OUT\"\n");
  fs::permissions(bin + "/pavtrainer", fs::perms::owner_all);
  const std::string out = at("my res'ults $(touch pwned-out) `touch pwned-bq`");
  fs::create_directories(out);
  std::mt19937_64 rng(28);
  // Random values over printable ASCII, tabs, shell metacharacters and UTF-8; and the campaign's own cases.
  const std::string alphabet =
      "abcXYZ019 \t'\"\\$`!#&|;<>(){}[]*?~%^=+,.:@\x7f\xc3\xa9\xe2\x80\xae\xf0\x9f\x9a\x81";
  std::vector<std::string> values = {"x'$(touch pwned)'y",
                                     "it's",
                                     "\"; touch pwned; \"",
                                     "`touch pwned`",
                                     "a\\'b",
                                     "'",
                                     "''",
                                     "x\\",
                                     "$HOME",
                                     "!!"};
  for (int k = 0; k < 40; ++k) {
    std::string v = "x";
    const auto n = 1 + rng() % 24;
    for (std::size_t i = 0; i < n; ++i) {
      // Whole UTF-8 sequences: the experiment file is JSON (UTF-8).
      const std::size_t c = rng() % (alphabet.size() - 9 + 3);
      if (c < alphabet.size() - 9)
        v += alphabet[c];
      else if (c == alphabet.size() - 9)
        v += "\xc3\xa9";
      else if (c == alphabet.size() - 8)
        v += "\xe2\x80\xae";
      else
        v += "\xf0\x9f\x9a\x81";
    }
    values.push_back(v);
  }
  std::size_t expected_words = 0;
  for (const auto& value : values) {
    INFO("value: " << value);
    json x = tinyExperiment();
    x["conditions"][1]["set"] = json::array({"description=" + value});
    put(at("inj.json"), x.dump());
    const auto r = run("batch inj.json --out " + shellWord(out) + " --index 1 --print-command");
    REQUIRE(r.status == 0);
    REQUIRE(r.out.size() > 1);
    fs::remove(argv_file);
    put(at("line.sh"), r.out);
    const int rc = std::system(("cd " + shellWord(dir().string()) + " && PATH=" + shellWord(bin) +
                                ":$PATH ARGV_OUT=" + shellWord(argv_file) + " bash line.sh")
                                   .c_str());
    REQUIRE(rc == 0);
    const auto argv = splitNul(slurp(argv_file));
    REQUIRE(argv.size() > 4);
    CHECK(fs::equivalent(argv[0], out));
    CHECK(argv[1] == "fly");
    const auto set = std::find(argv.begin(), argv.end(), "--set");
    REQUIRE(set != argv.end());
    CHECK(*(set + 1) == "description=" + value);
    if (expected_words == 0) expected_words = argv.size();
    CHECK(argv.size() == expected_words);
    CHECK(!anyNamed(dir().string(), {"pwned", "pwned-out", "pwned-bq"}));
  }
}

TEST_CASE("batch --slurm: paths quoted for sbatch and bash, a newline refused, the experiment never replaced",
          "[functional]") {
  const std::string exp = at("sl.json");
  put(exp, tinyExperiment().dump());
  const std::string before = slurp(exp);
  // A newline cannot be written into an #SBATCH line: exit 2 naming the option, nothing made.
  const std::string nl = "o\ntouch INJECTED\n#";
  auto r = run("batch sl.json --out " + shellWord(nl) + " --slurm");
  CHECK(r.status == 2);
  CHECK_THAT(r.err, Catch::Contains("--out") && Catch::Contains("#SBATCH"));
  CHECK(!fs::exists(at(nl)));
  r = run("batch sl.json --out slout --slurm " + shellWord("a\nb.sbatch"));
  CHECK(r.status == 2);
  CHECK_THAT(r.err, Catch::Contains("--slurm"));
  // The script onto the experiment it runs: refused, the file as it was.
  r = run("batch sl.json --out slout2 --slurm sl.json");
  CHECK(r.status == 2);
  CHECK_THAT(r.err, Catch::Contains("sl.json") && Catch::Contains("input"));
  CHECK(slurp(exp) == before);
  // Spaces, a quote, $(...), backquotes and % in the folder: the #SBATCH lines quoted, % doubled; bash runs
  // the script as one command (cell 0 flies) and nothing else.
  const std::string odd = "it's out $(touch INJ1) `touch INJ2` 100%";
  r = run("batch sl.json --out " + shellWord(odd) + " --slurm");
  INFO(r.err);
  REQUIRE(r.status == 0);
  const std::string script = slurp(at(odd) + "/batch.sbatch");
  const std::string logs = fs::absolute(at(odd)).string() + "/logs";
  std::string doubled;
  for (const char c : logs) doubled += c == '%' ? std::string("%%") : std::string(1, c);
  CHECK_THAT(script, Catch::Contains("#SBATCH --output=\"" + doubled + "/task-%A_%a.out\"\n") &&
                         Catch::Contains("#SBATCH --error=\"" + doubled + "/task-%A_%a.err\"\n"));
  const int rc = std::system(("cd " + shellWord(dir().string()) + " && SLURM_ARRAY_TASK_ID=0 bash " +
                              shellWord(at(odd) + "/batch.sbatch") + " >/dev/null 2>&1")
                                 .c_str());
  CHECK(WIFEXITED(rc));
  CHECK(WEXITSTATUS(rc) == 0);
  CHECK(fs::exists(at(odd) + "/sessions/cell-000000.json.zst"));
  CHECK(!anyNamed(dir().string(), {"INJ1", "INJ2", "INJECTED"}));
}

TEST_CASE("batch: study.json is JSON whatever the experiment's path holds, a path JSON cannot hold is exit 2",
          "[functional]") {
  for (const std::string folder : {"we\"ird", "back\\slash", "tab\there", "new\nline", "caf\xc3\xa9"}) {
    INFO(folder);
    fs::create_directories(at(folder));
    const std::string exp = at(folder) + "/exp.json";
    put(exp, tinyExperiment().dump());
    const std::string out = "sj-" + std::to_string(std::hash<std::string>()(folder));
    fs::remove_all(at(out));
    for (const char* i : {"0", "1"}) {
      const auto r = run("batch " + shellWord(exp) + " --out " + out + " --index " + i);
      INFO(r.err);
      REQUIRE(r.status == 0);
    }
    const json j = json::parse(slurp(at(out) + "/study.json"));
    CHECK(j.at("experiment_path").get<std::string>() == fs::absolute(exp).lexically_normal().string());
    CHECK(run("analyze " + out).status == 0);
  }
  // Latin-1 (not UTF-8): refused before anything is made.
  const std::string latin = at("caf\xe9");
  fs::create_directories(latin);
  put(latin + "/exp.json", tinyExperiment().dump());
  const auto r = run("batch " + shellWord(latin + "/exp.json") + " --out sj-latin --index 0");
  CHECK(r.status == 2);
  CHECK_THAT(r.err, Catch::Contains("EXPERIMENT") && Catch::Contains("UTF-8"));
  CHECK(!fs::exists(at("sj-latin")));
}

TEST_CASE("batch: a truncated cell session is flown again on resume, the torn copy kept aside",
          "[functional]") {
  fs::remove_all(at("torn"));
  REQUIRE(run("batch " PAV_SOURCE_DIR "/assets/studies/tiny.json --out torn --index 0").status == 0);
  REQUIRE(run("batch " PAV_SOURCE_DIR "/assets/studies/tiny.json --out torn --index 1").status == 0);
  const std::string cell = at("torn/sessions/cell-000001.json.zst");
  const std::string whole = slurp(cell);
  put(cell, whole.substr(0, whole.size() / 2));
  const auto r = run("batch " PAV_SOURCE_DIR "/assets/studies/tiny.json --out torn --jobs 2");
  INFO(r.out << r.err);
  REQUIRE(r.status == 0);
  CHECK_THAT(r.out, Catch::Contains("1 done before, 3 to run"));
  CHECK_THAT(r.err, Catch::Contains("cell-000001.json.zst") && Catch::Contains("flown again"));
  CHECK(slurp(cell) == whole);  // deterministic: the same bytes as the first flight
  CHECK(slurp(cell + ".damaged") == whole.substr(0, whole.size() / 2));
  CHECK(run("report torn --out torn-report").status == 0);
}

TEST_CASE("batch --jobs: SIGTERM or SIGKILL to the parent leaves no orphan cell, no journal, no temporary",
          "[functional]") {
  json x = tinyExperiment();
  x["name"] = "sig-t";
  x["duration"] = 600;  // a few seconds a cell
  put(at("sig.json"), x.dump());
  for (const int sig : {SIGTERM, SIGKILL}) {
    INFO("signal " << sig);
    const std::string out = "sig-out-" + std::to_string(sig);
    fs::remove_all(at(out));
    const pid_t pid = startInBackground({"batch", "sig.json", "--out", out, "--jobs", "2"});
    REQUIRE(pid > 0);
    // Both cells flying (their journals exist), then the signal.
    for (int i = 0; i < 300 && filesWith(at(out), ".journal").size() < 2; ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    REQUIRE(filesWith(at(out), ".journal").size() == 2);
    ::kill(pid, sig);
    int status = 0;
    REQUIRE(::waitpid(pid, &status, 0) == pid);
    if (sig == SIGTERM) {
      CHECK(WIFEXITED(status));
      CHECK(WEXITSTATUS(status) == 128 + SIGTERM);
    }
    // The cells die with their parent (SIGKILL: through PR_SET_PDEATHSIG, a moment later).
    for (int i = 0; i < 100 && processesWith(out) > 0; ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    CHECK(processesWith(out) == 0);
    if (sig == SIGTERM) {
      CHECK(filesWith(at(out), ".journal").empty());
      CHECK(filesWith(at(out), ".tmp.").empty());
    }
    // The resume flies every cell once, and ends clean.
    const auto r = run("batch sig.json --out " + out + " --jobs 2");
    INFO(r.out << r.err);
    CHECK(r.status == 0);
    CHECK_THAT(r.out, Catch::Contains("0 failed"));
    CHECK(filesWith(at(out), ".journal").empty());
    CHECK(filesWith(at(out), ".tmp.").empty());
  }
}

TEST_CASE("outputs onto inputs: progress --json/--csv onto a session, safety --record twice: exit 2",
          "[functional]") {
  fs::create_directories(at("prog"));
  REQUIRE(run("fly --lesson first-gates --record prog/a.json").status == 0);
  const std::string session = slurp(at("prog/a.json"));
  for (const char* option : {"--json", "--csv"}) {
    const auto r = run(std::string("progress prog ") + option + " prog/a.json");
    CHECK(r.status == 2);
    CHECK_THAT(r.err, Catch::Contains("a.json") && Catch::Contains(option));
    CHECK(slurp(at("prog/a.json")) == session);
  }
  CHECK(run("progress prog --json prog-out.json").status == 0);

  fs::remove_all(at("rec"));
  fs::create_directories(at("rec"));
  REQUIRE(run("safety --count 1 --mode paper --record rec").status == 0);
  std::map<std::string, std::string> first;
  for (const auto& e : fs::directory_iterator(at("rec"))) first[e.path().string()] = slurp(e.path().string());
  REQUIRE(!first.empty());
  const auto again = run("safety --count 1 --mode paper --set field.mu=40 --record rec");
  CHECK(again.status == 2);
  CHECK_THAT(again.err, Catch::Contains("--record") && Catch::Contains("--overwrite"));
  for (const auto& [path, bytes] : first) CHECK(slurp(path) == bytes);
  CHECK(run("safety --count 1 --mode paper --set field.mu=40 --record rec --overwrite").status == 0);
}

TEST_CASE("bounds: lesson durations, experiment sizes, participant params, geofences, scores: exit 2",
          "[functional]") {
  json lesson = json::parse(std::ifstream(PAV_SOURCE_DIR "/assets/lessons/first-gates.json"));
  for (const double d : {1e9, 86401.0, 1e300}) {
    lesson["duration"] = d;
    put(at("l.json"), lesson.dump());
    const auto r = run("fly --lesson l.json --record l-out.json");
    INFO(r.err);
    CHECK(r.status == 2);
    CHECK_THAT(r.err, Catch::Contains("l.json: duration = ") && Catch::Contains("86400"));
    CHECK(!fs::exists(at("l-out.json")));
    CHECK(!fs::exists(at("l-out.json.journal")));
  }
  lesson.erase("duration");
  lesson["score"] = {{"gate", 1e308}};
  put(at("l.json"), lesson.dump());
  auto r = run("fly --lesson l.json --record l-out.json");
  CHECK(r.status == 2);
  CHECK_THAT(r.err, Catch::Contains("score.gate"));

  json x = tinyExperiment();
  for (auto& p : x["participants"]) p["seed"] = 1;
  json participants = json::array(), seeds = json::array();
  for (int i = 0; i < 10000; ++i)
    participants.push_back(
        {{"id", "P" + std::to_string(i)}, {"script", "operators-airway"}, {"model", "typical"}});
  for (int i = 1; i <= 10000; ++i) seeds.push_back(i);
  json big = x;
  big["participants"] = participants;
  big["seeds"] = seeds;
  big["conditions"] = json::array();
  for (int k = 0; k < 10; ++k) big["conditions"].push_back({{"name", "c" + std::to_string(k)}});
  put(at("big.json"), big.dump());
  const auto t0 = std::chrono::steady_clock::now();
  r = run("batch big.json --out big-out --jobs 2");
  CHECK(std::chrono::steady_clock::now() - t0 < std::chrono::seconds(30));
  CHECK(r.status == 2);
  CHECK_THAT(r.err, Catch::Contains("big.json") && Catch::Contains("1000000"));
  CHECK(!fs::exists(at("big-out")));

  json bad = x;
  bad["participants"][0]["params"] = {{"reaction_delay", 3}};
  put(at("params.json"), bad.dump());
  r = run("batch params.json --out params-out --index 0");
  CHECK(r.status == 2);
  CHECK_THAT(r.err,
             Catch::Contains("params.json: participants[0].params.reaction_delay = 3: must be in [0, 2]"));
  CHECK(!fs::exists(at("params-out")));
  CHECK(run("batch params.json --print-count").status == 2);

  json s = json::parse(std::ifstream(PAV_SOURCE_DIR "/assets/scenarios/paper-headon.json"));
  s["duration"] = 1;
  s["airspace"] = {{"geofences", {{{"name", "g"}, {"polygon", {{10, 0}, {30, 10}, {30, 0}, {10, 3}}}}}}};
  put(at("bowtie.json"), s.dump());
  r = run("fly --scenario bowtie.json --record bowtie-out.json");
  CHECK(r.status == 2);
  CHECK_THAT(r.err, Catch::Contains("airspace.geofences[0].polygon") && Catch::Contains("simple"));
  CHECK(!fs::exists(at("bowtie-out.json")));
}

TEST_CASE("view and video: bad DISPLAY, --view-size named, a screenshot past the end, 0 frames, a .partial",
          "[functional]") {
  auto r =
      run("fly --scenario paper-headon --duration 2 --pilot script:headon-timeline --view --record v1.json",
          "-u SDL_VIDEODRIVER -u WAYLAND_DISPLAY DISPLAY=:987 XDG_RUNTIME_DIR=/tmp");
  CHECK(r.status == 2);
  CHECK_THAT(r.err, Catch::Contains("--view") && Catch::Contains("display"));
  CHECK(!fs::exists(at("v1.json")));
  r = run("fly --scenario paper-headon --pilot keyboard --view --view-size 961x541", "DISPLAY=:987");
  CHECK(r.status == 2);
  CHECK_THAT(r.err, Catch::Contains("--view-size = 961x541"));
  r = run("fly --scenario paper-headon --duration 2 --pilot keyboard --view --screenshot-at 1e308:x.png",
          "DISPLAY=:987");
  CHECK(r.status == 2);
  CHECK_THAT(r.err, Catch::Contains("--screenshot-at") && Catch::Contains("past the end"));
  r = run("fly --scenario paper-headon --duration 2 --video v.mp4 --video-fps 0.001 --record v2.json");
  CHECK(r.status == 2);
  CHECK_THAT(r.err, Catch::Contains("--video-fps"));
  CHECK(!fs::exists(at("v2.json")));
  put(at("v.mp4.partial"), "someone's video");
  r = run("fly --scenario paper-headon --duration 2 --video v.mp4 --record v3.json");
  CHECK(r.status == 2);
  CHECK_THAT(r.err, Catch::Contains("v.mp4.partial"));
  CHECK(slurp(at("v.mp4.partial")) == "someone's video");
  CHECK(!fs::exists(at("v3.json")));
}

TEST_CASE("recover: a temporary file a killed process left is removed", "[functional]") {
  REQUIRE(run("fly --scenario paper-headon --duration 1 --record k.json").status == 0);
  // A journal of k.json's frames, as a crash leaves it, and a dead process's temporary file beside it.
  const json s = json::parse(slurp(at("k.json")));
  {
    std::ofstream j(at("k2.json.journal"));
    j << json{{"journal", "pavtrainer-journal"}, {"version", 1}, {"header", s["header"]}}.dump() << "\n";
    for (int i = 0; i < 5; ++i) j << json{{"frame", s["frames"][i]}}.dump() << "\n";
  }
  const pid_t dead = ::fork();
  if (dead == 0) ::_exit(0);
  ::waitpid(dead, nullptr, 0);
  const std::string stale = at("k2.json.tmp." + std::to_string(dead));
  put(stale, "half a session");
  const auto r = run("recover k2.json.journal");
  INFO(r.err);
  CHECK(r.status == 0);
  CHECK(!fs::exists(stale));
  CHECK(fs::exists(at("k2.json")));
}

TEST_CASE("SOURCE_DATE_EPOCH out of range stamps the clock's time, with a warning", "[functional]") {
  for (const char* v : {"99999999999999999", "999999999999999999999999999999", "253402300800", "-1", "1e9"}) {
    INFO(v);
    const auto r = run("fly --scenario paper-headon --duration 0.5 --record epoch.json --overwrite",
                       std::string("SOURCE_DATE_EPOCH=") + v);
    REQUIRE(r.status == 0);
    CHECK_THAT(r.err, Catch::Contains("SOURCE_DATE_EPOCH") && Catch::Contains("ignored"));
    const std::string created = json::parse(slurp(at("epoch.json")))["header"]["created_utc"];
    CHECK(created.size() == 20);
    CHECK(created[4] == '-');
    CHECK(created.rfind("20", 0) == 0);
  }
}

TEST_CASE("report DIR: looping symlinks beside sessions are skipped, not an error", "[functional]") {
  const std::string d = at("loops");
  fs::remove_all(d);
  fs::create_directories(d);
  fs::copy_file(PAV_SOURCE_DIR "/tests/fixtures/sessions/headon-points-3.5s.json", d + "/s.json");
  fs::create_symlink("b.json", d + "/a.json");
  fs::create_symlink("a.json", d + "/b.json");
  fs::create_symlink("self.json", d + "/self.json");
  const auto r = run("report loops --out loops-report");
  INFO(r.err);
  CHECK(r.status == 0);
  CHECK(fs::exists(at("loops-report/index.html")));
}

TEST_CASE("a lesson naming a scenario that is not found: the lesson file and its scenario key are named",
          "[functional]") {
  json lesson = json::parse(std::ifstream(PAV_SOURCE_DIR "/assets/lessons/first-gates.json"));
  for (const char* scenario : {"no-such-scenario", "sub/sc.json"}) {
    lesson["scenario"] = scenario;
    put(at("ls.json"), lesson.dump());
    const auto r = run("fly --lesson ls.json --record ls-out.json");
    INFO(r.err);
    CHECK(r.status == 2);
    CHECK_THAT(r.err, Catch::Contains("ls.json: scenario = ") && Catch::Contains(scenario) &&
                          !Catch::Contains("--scenario"));
    CHECK(!fs::exists(at("ls-out.json")));
  }
}

TEST_CASE("video: Ctrl-C to the process group keeps the frames rendered so far, exit 130", "[functional]") {
  fs::remove(at("ctrlc.mp4"));
  fs::remove(at("ctrlc.json"));
  const pid_t pid = startInBackground({"fly", "--scenario", "paper-headon", "--duration", "30", "--video",
                                       "ctrlc.mp4", "--video-size", "320x240", "--record", "ctrlc.json"},
                                      true);
  REQUIRE(pid > 0);
  // Some frames in: the partial video has grown.
  for (int i = 0; i < 500; ++i) {
    std::error_code ec;
    if (fs::exists(at("ctrlc.mp4.partial"), ec) && fs::file_size(at("ctrlc.mp4.partial"), ec) > 0) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  ::kill(-pid, SIGINT);
  int status = 0;
  REQUIRE(::waitpid(pid, &status, 0) == pid);
  CHECK(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 130);
  CHECK(fs::exists(at("ctrlc.mp4")));
  CHECK(!fs::exists(at("ctrlc.mp4.partial")));
  CHECK(fs::exists(at("ctrlc.json")));
  std::error_code ec;
  CHECK(fs::file_size(at("ctrlc.mp4"), ec) > 1000);
}

TEST_CASE("fly --set: a value with a duplicate key is refused as every JSON file refuses it",
          "[functional]") {
  const auto r =
      run("fly --scenario paper-headon --duration 0.5 --set 'field={\"mu\":1,\"mu\":2}' --record dup.json");
  CHECK(r.status == 2);
  CHECK_THAT(r.err, Catch::Contains("--set") && Catch::Contains("mu") && Catch::Contains("duplicate key"));
  CHECK(!fs::exists(at("dup.json")));
}

TEST_CASE(
    "batch: an unusable study index is exit 2 with what to do, a deleted one is rebuilt from the sessions",
    "[functional]") {
  const std::string tiny = PAV_SOURCE_DIR "/assets/studies/tiny.json";
  fs::remove_all(at("ix"));
  REQUIRE(run("batch " + tiny + " --out ix --jobs 2").status == 0);
  // Deleted: the resume skips every cell and writes their rows again, from their sessions.
  for (const char* f : {"study.sqlite", "study.sqlite-wal", "study.sqlite-shm"}) fs::remove(at("ix/") + f);
  auto r = run("batch " + tiny + " --out ix --jobs 2");
  INFO(r.out << r.err);
  REQUIRE(r.status == 0);
  CHECK_THAT(r.out, Catch::Contains("4 cells done before re-indexed"));
  const auto count = [&](const std::string& db, const std::string& sql) {
    const std::string out = at("count.txt");
    std::system(("python3 -c " +
                 shellWord("import sqlite3,sys; print(sqlite3.connect(sys.argv[1]).execute(sys.argv[2])"
                           ".fetchone()[0])") +
                 " " + shellWord(db) + " " + shellWord(sql) + " >" + out + " 2>&1")
                    .c_str());
    return slurp(out);
  };
  CHECK(count(at("ix/study.sqlite"), "SELECT count(*) FROM cells WHERE status = 'done'") == "4\n");
  CHECK(count(at("ix/study.sqlite"), "SELECT count(DISTINCT cell) FROM metrics") == "4\n");
  // Not a database, and a foreign layout: every cell refuses before it writes anything, saying what to do.
  put(at("ix/study.sqlite"), std::string(4096, 'x'));
  r = run("batch " + tiny + " --out ix --index 1");
  CHECK(r.status == 2);
  CHECK_THAT(r.err, Catch::Contains("study.sqlite") && Catch::Contains("move the index away"));
  // --jobs (the whole study here) sets it aside and makes a new one from the sessions.
  r = run("batch " + tiny + " --out ix --jobs 2");
  CHECK(r.status == 0);
  CHECK_THAT(r.err, Catch::Contains("kept as study.sqlite.damaged"));
  CHECK(slurp(at("ix/study.sqlite.damaged")) == std::string(4096, 'x'));
  CHECK(count(at("ix/study.sqlite"), "SELECT count(*) FROM cells WHERE status = 'done'") == "4\n");
  fs::remove(at("ix/study.sqlite"));
  std::system(("python3 -c " +
               shellWord("import sqlite3,sys; c=sqlite3.connect(sys.argv[1]); "
                         "c.execute('CREATE TABLE cells (x)'); c.commit()") +
               " " + shellWord(at("ix/study.sqlite")))
                  .c_str());
  fs::remove(at("ix/sessions/cell-000002.json.zst"));
  r = run("batch " + tiny + " --out ix --index 2");
  CHECK(r.status == 2);
  CHECK_THAT(r.err, Catch::Contains("another layout"));
  CHECK(!fs::exists(at("ix/sessions/cell-000002.json.zst")));
  CHECK(!fs::exists(at("ix/sessions/cell-000002.json.zst.journal")));
}

TEST_CASE("a live journal is never removed, recovered or overwritten by another process", "[functional]") {
  freshStudyFolder("live", 600);
  const pid_t pid = startInBackground({"batch", "live.json", "--out", "live", "--index", "3"});
  REQUIRE(pid > 0);
  const std::string journal = at("live/sessions/cell-000003.json.zst.journal");
  for (int i = 0; i < 500 && !fs::exists(journal); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  REQUIRE(fs::exists(journal));
  // The same cell again (a requeued array task): left to the process flying it.
  auto r = run("batch live.json --out live --index 3");
  CHECK(r.status == 0);
  CHECK_THAT(r.out, Catch::Contains("another process is flying it now"));
  r = run("recover live/sessions/cell-000003.json.zst.journal");
  CHECK(r.status == 2);
  CHECK_THAT(r.err, Catch::Contains("being written by a running process"));
  r = run("fly --scenario paper-headon --duration 1 --record live/sessions/cell-000003.json.zst --overwrite");
  CHECK(r.status == 2);
  CHECK_THAT(r.err, Catch::Contains("being written by a running process"));
  int status = 0;
  REQUIRE(::waitpid(pid, &status, 0) == pid);
  CHECK(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 0);
  CHECK(!fs::exists(journal));
  CHECK(run("analyze live/sessions/cell-000003.json.zst").status == 0);
}

TEST_CASE("a session whose embedded lesson is invalid: the message names the session's copy",
          "[functional]") {
  REQUIRE(run("fly --lesson first-gates --record emb.json --overwrite").status == 0);
  json s = json::parse(slurp(at("emb.json")));
  auto& content = s["header"]["lesson"]["content"];
  if (content.is_string()) {
    json l = json::parse(content.get<std::string>());
    l["name"] = "BAD NAME";
    content = l.dump();
  } else {
    content["name"] = "BAD NAME";
  }
  put(at("emb-bad.json"), s.dump());
  const auto r = run("analyze emb-bad.json");
  CHECK(r.status == 2);
  CHECK_THAT(r.err, Catch::Contains("header.lesson.content") && Catch::Contains("BAD NAME"));
}

TEST_CASE("batch: a results folder that cannot be made is exit 2 before anything runs", "[functional]") {
  // /proc takes no new folder, root or not: as a read-only file system does.
  const auto r =
      run("batch " PAV_SOURCE_DIR "/assets/studies/tiny.json --out /proc/pav-study-test --index 0");
  CHECK(r.status == 2);
  CHECK_THAT(r.err, Catch::Contains("--out = /proc/pav-study-test") && Catch::Contains("nothing was run"));
}

TEST_CASE("batch --index: one cell started by four processes at once is flown once, every process exit 0",
          "[functional]") {
  freshStudyFolder("same", 300);
  std::vector<pid_t> pids;
  for (int k = 0; k < 4; ++k) {
    const pid_t pid = startInBackground({"batch", "same.json", "--out", "same", "--index", "3"});
    REQUIRE(pid > 0);
    pids.push_back(pid);
  }
  for (const pid_t pid : pids) {
    int status = 0;
    REQUIRE(::waitpid(pid, &status, 0) == pid);
    CHECK(WIFEXITED(status));
    CHECK(WEXITSTATUS(status) == 0);
  }
  CHECK(fs::exists(at("same/sessions/cell-000003.json.zst")));
  CHECK(filesWith(at("same"), ".journal").empty());
  CHECK(filesWith(at("same"), ".tmp.").empty());
  CHECK(run("analyze same/sessions/cell-000003.json.zst").status == 0);
  const auto r = run("batch same.json --out same --index 3");
  CHECK_THAT(r.out, Catch::Contains("skipped"));
}

TEST_CASE("progress: attempts in one created_utc second are ordered by when their files were written",
          "[functional]") {
  fs::remove_all(at("ties"));
  fs::create_directories(at("ties"));
  // Both under one SOURCE_DATE_EPOCH (run() fixes it): a FAIL flown first (the gates cannot be passed within
  // a second), named to sort last; then a PASS.
  json lesson = json::parse(std::ifstream(PAV_SOURCE_DIR "/assets/lessons/first-gates.json"));
  lesson["time_limit"] = 1.0;
  put(at("first-gates-fail.json"), lesson.dump());
  REQUIRE(run("fly --lesson first-gates-fail.json --record ties/zz-first-try.json").status ==
          3);  // failed: 3
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  REQUIRE(run("fly --lesson first-gates --record ties/aa-second-try.json").status == 0);
  REQUIRE(run("progress ties --json ties.json").status == 0);
  const json p = json::parse(slurp(at("ties.json")));
  REQUIRE(p["lessons"].size() == 1);
  const auto& l = p["lessons"][0];
  REQUIRE(l["attempts"] == 2);
  CHECK(l["first_pass_attempt"] == 2);
  CHECK(l["latest"]["passed"] == true);
  CHECK(l["latest"]["file"].get<std::string>().find("aa-second-try.json") != std::string::npos);
}
