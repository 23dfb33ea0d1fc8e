// pavtrainer safety: the safety suite (trainer/safety/, docs/safety.md). --jobs N runs N copies of this
// program (posix_spawn of /proc/self/exe with --worker FIRST:COUNT), each printing one result line per
// flight; the parent merges them in (encounter, condition) order, so the output does not depend on N.
#include <poll.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <stdexcept>

#include "recordings/json/pilot_script.hpp"
#include "recordings/scenario/config_error.hpp"
#include "recordings/session/atomic_file.hpp"
#include "trainer/cli/common.hpp"
#include "trainer/safety/suite.hpp"
#include "trainer/session/assets.hpp"

extern char** environ;

namespace pav::cli {
namespace {

using recordings::ConfigError;

struct SafetyOptions {
  std::size_t count = 1000;
  std::string seed = "1";
  std::size_t jobs = 1;
  std::string mode = "all";
  std::string pilot = "careless";                 // careless | participants | both
  std::string participants = "operators-airway";  // an operator script: its participants fly "op:" conditions
  bool ablation = false;
  std::string csv, json;
  std::string record;      // a folder: every flight's session
  bool overwrite = false;  // --record: replace the sessions an earlier run left there
  std::vector<std::string> overrides;
  std::string worker;  // FIRST:COUNT: a --jobs worker, result lines on stdout
};

std::uint64_t parseU64(const std::string& option, const std::string& text) {
  std::uint64_t v = 0;
  const auto* end = text.data() + text.size();
  const auto [p, ec] = std::from_chars(text.data(), end, v);
  if (text.empty() || text[0] == '-' || text[0] == '+' || ec != std::errc() || p != end) {
    throw ConfigError("(command line)", option, text.substr(0, 40),
                      "must be an integer in [0, 18446744073709551615]");
  }
  return v;
}

std::vector<std::string> workerArgs(const SafetyOptions& o, std::size_t first, std::size_t count) {
  std::vector<std::string> a = {"pavtrainer",     "safety",
                                "--count",        std::to_string(o.count),
                                "--seed",         o.seed,
                                "--mode",         o.mode,
                                "--pilot",        o.pilot,
                                "--participants", o.participants,
                                "--worker",       std::to_string(first) + ":" + std::to_string(count)};
  if (o.ablation) a.push_back("--ablation");
  if (!o.record.empty()) a.insert(a.end(), {"--record", o.record});
  for (const auto& s : o.overrides) a.insert(a.end(), {"--set", s});
  return a;
}

// Runs the workers, reading every pipe as it fills (poll), and returns all their lines.
std::vector<std::string> runWorkers(const SafetyOptions& o) {
  struct Child {
    pid_t pid = -1;
    int fd = -1;
    std::string buffer;
  };
  std::vector<Child> children;
  const std::size_t jobs = std::min(o.jobs, o.count);
  for (std::size_t k = 0; k < jobs; ++k) {
    const std::size_t first = k * o.count / jobs, last = (k + 1) * o.count / jobs;
    int fds[2];
    if (pipe(fds) != 0) throw std::runtime_error(std::string("pipe: ") + std::strerror(errno));
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_adddup2(&fa, fds[1], STDOUT_FILENO);
    posix_spawn_file_actions_addclose(&fa, fds[0]);
    posix_spawn_file_actions_addclose(&fa, fds[1]);
    const auto args = workerArgs(o, first, last - first);
    std::vector<char*> argv;
    for (const auto& s : args) argv.push_back(const_cast<char*>(s.c_str()));
    argv.push_back(nullptr);
    pid_t pid = -1;
    const int rc = posix_spawn(&pid, "/proc/self/exe", &fa, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&fa);
    close(fds[1]);
    if (rc != 0) {
      close(fds[0]);
      throw std::runtime_error(std::string("posix_spawn: ") + std::strerror(rc));
    }
    children.push_back({pid, fds[0], {}});
  }
  std::size_t open = children.size();
  while (open > 0) {
    std::vector<pollfd> polls;
    for (const auto& c : children)
      if (c.fd >= 0) polls.push_back({c.fd, POLLIN, 0});
    if (poll(polls.data(), polls.size(), -1) < 0 && errno != EINTR)
      throw std::runtime_error(std::string("poll: ") + std::strerror(errno));
    for (auto& c : children) {
      if (c.fd < 0) continue;
      const auto it = std::find_if(polls.begin(), polls.end(), [&](const pollfd& p) { return p.fd == c.fd; });
      if (it == polls.end() || !(it->revents & (POLLIN | POLLHUP | POLLERR))) continue;
      char buf[65536];
      const ssize_t n = read(c.fd, buf, sizeof buf);
      if (n > 0) {
        c.buffer.append(buf, static_cast<std::size_t>(n));
      } else if (n == 0 || errno != EINTR) {
        close(c.fd);
        c.fd = -1;
        --open;
      }
    }
  }
  std::vector<std::string> lines;
  bool failed = false;
  for (auto& c : children) {
    int status = 0;
    waitpid(c.pid, &status, 0);
    failed = failed || !WIFEXITED(status) || WEXITSTATUS(status) != 0;
    std::size_t start = 0;
    for (std::size_t nl; (nl = c.buffer.find('\n', start)) != std::string::npos; start = nl + 1)
      lines.push_back(c.buffer.substr(start, nl - start));
  }
  if (failed) throw std::runtime_error("a safety worker failed (its message is above)");
  return lines;
}

int safety(SafetyOptions o) {
  if (o.count < 1 || o.count > 1000000)
    throw ConfigError("(command line)", "--count", std::to_string(o.count), "must be in [1, 1000000]");
  if (o.jobs < 1 || o.jobs > 256)
    throw ConfigError("(command line)", "--jobs", std::to_string(o.jobs), "must be in [1, 256]");
  const std::uint64_t seed = parseU64("--seed", o.seed);
  std::vector<safety::Condition> conds;
  try {
    conds = safety::conditions(o.mode, o.ablation, o.pilot);
  } catch (const std::invalid_argument&) {
    if (o.pilot != "careless" && o.pilot != "participants" && o.pilot != "both")
      throw ConfigError("(command line)", "--pilot", o.pilot, "must be careless, participants or both");
    throw ConfigError("(command line)", "--mode", o.mode, "must be paper, improved, filter, both or all");
  }
  const std::string pilot_file = trainer::resolveDataFile("--pilot script", "careless", "pilots");
  const auto spec = recordings::loadPilotScript(pilot_file);
  std::vector<input::OperatorParams> participants;
  if (o.pilot != "careless") {
    const std::string file = trainer::resolveDataFile("--participants", o.participants, "pilots");
    participants = recordings::loadPilotScript(file).participants;
    if (participants.empty())
      throw ConfigError(file, "participants", "(none)", "--pilot participants needs an operator script");
  }
  // Bad --set values fail here, before any flight (and before any file is written).
  (void)safety::scenarioFor(safety::makeEncounter(seed, 0, spec.careless), conds.front(), o.overrides);

  if (!o.worker.empty()) {
    const auto colon = o.worker.find(':');
    if (colon == std::string::npos)
      throw ConfigError("(command line)", "--worker", o.worker, "must be FIRST:COUNT");
    const auto first = parseU64("--worker", o.worker.substr(0, colon));
    const auto count = parseU64("--worker", o.worker.substr(colon + 1));
    for (const auto& r :
         safety::runRange(seed, first, count, spec.careless, conds, o.overrides, o.record, participants))
      std::printf("%s\n", safety::resultLine(r).c_str());
    return 0;
  }
  if (!o.record.empty() && !std::filesystem::is_directory(o.record))
    throw ConfigError("(command line)", "--record", o.record, "must be an existing folder");
  if (!o.record.empty() && !o.overwrite) {
    // The sessions runRange will write (DIR/ENCOUNTER-CONDITION.json): an earlier run's are people's data
    // like any session, kept unless --overwrite, as fly --record keeps one.
    std::size_t existing = 0;
    std::string first;
    std::error_code ec;
    for (std::size_t i = 0; i < o.count; ++i) {
      const auto e = safety::makeEncounter(seed, i, spec.careless);
      for (const auto& c : conds) {
        std::string name = c.name;
        std::replace(name.begin(), name.end(), ':', '-');
        const std::string path = o.record + "/" + e.scenario.name + "-" + name + ".json";
        if (std::filesystem::exists(path, ec) || std::filesystem::is_symlink(path, ec)) {
          if (existing++ == 0) first = path;
        }
      }
    }
    if (existing > 0)
      throw ConfigError(first, "--record", o.record,
                        "holds " + std::to_string(existing) +
                            " session(s) this suite would write (an earlier run's): nothing was flown; "
                            "--overwrite replaces them, or record into another folder");
  }
  checkFiles({}, {{"--csv", o.csv, recordings::OutputKind::kDerived},
                  {"--json", o.json, recordings::OutputKind::kDerived}});
  std::vector<safety::RunResult> results;
  if (o.jobs == 1) {
    results = safety::runRange(seed, 0, o.count, spec.careless, conds, o.overrides, o.record, participants);
  } else {
    for (const auto& line : runWorkers(o)) results.push_back(safety::parseResultLine(line));
    std::sort(results.begin(), results.end(), [](const auto& a, const auto& b) {
      return a.index != b.index ? a.index < b.index : a.condition < b.condition;
    });
    if (results.size() != o.count * conds.size())
      throw std::runtime_error("safety workers returned " + std::to_string(results.size()) +
                               " results, expected " + std::to_string(o.count * conds.size()));
  }
  const auto stats = safety::summarise(results, conds);
  std::fputs(safety::tableText(stats, o.count, seed).c_str(), stdout);
  std::fputs(safety::pairedTableText(safety::pairedCollisions(results, conds)).c_str(), stdout);
  if (!o.csv.empty()) recordings::writeFileAtomically(o.csv, safety::csvText(stats));
  if (!o.json.empty())
    recordings::writeFileAtomically(o.json, safety::jsonText(stats, results, conds, o.count, seed));
  return 0;
}

}  // namespace

Command addSafetyCommand(CLI::App& app) {
  auto o = std::make_shared<SafetyOptions>();
  auto* c =
      app.add_subcommand("safety", "the safety suite: seeded encounters, careless pilot, assist off vs on");
  c->add_option("--count", o->count, "encounters (default 1000)");
  c->add_option("--seed", o->seed, "suite seed (default 1)");
  c->add_option("--jobs", o->jobs, "worker processes (the result does not depend on it)");
  c->add_option("--mode", o->mode,
                "paper | improved | filter | both (paper, improved) | all (default: the three): the "
                "assist(s) flown beside 'off'");
  c->add_option("--pilot", o->pilot,
                "careless (default) | participants | both: who flies (participants: the operator model)");
  c->add_option("--participants", o->participants,
                "operator script whose participants fly (default operators-airway)");
  c->add_flag("--ablation", o->ablation, "also the improved mode with each change alone");
  c->add_option("--csv", o->csv, "per family and condition, as CSV");
  c->add_option("--json", o->json, "the statistics and every flight's numbers, as JSON");
  c->add_option("--record", o->record, "an existing folder: every flight's session, NAME-CONDITION.json");
  c->add_flag("--overwrite", o->overwrite,
              "--record: replace the sessions an earlier run left in the folder");
  c->add_option("--set", o->overrides, "scenario override for every encounter (assist.standoff_m=0.8, ...)");
  c->add_option("--worker", o->worker, "internal: run encounters FIRST:COUNT, print result lines")->group("");
  return {c, [o] { return safety(*o); }};
}

}  // namespace pav::cli
