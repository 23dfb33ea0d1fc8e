#include "trainer/study/safety_run.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "recordings/json/pilot_script.hpp"
#include "recordings/scenario/config_error.hpp"
#include "recordings/session/atomic_file.hpp"
#include "recordings/session/output_policy.hpp"
#include "trainer/session/assets.hpp"
#include "trainer/study/pool.hpp"
#include "trainer/study/study.hpp"

namespace pav::study {
namespace {

using recordings::ConfigError;

std::vector<safety::Condition> suiteConditions(const SuiteOptions& o) {
  try {
    return safety::conditions(o.mode, o.ablation, o.pilot);
  } catch (const std::invalid_argument&) {
    if (o.pilot != "careless" && o.pilot != "participants" && o.pilot != "both")
      throw ConfigError("(command line)", "--pilot", o.pilot, "must be careless, participants or both");
    throw ConfigError("(command line)", "--mode", o.mode, "must be paper, improved, filter, both or all");
  }
}

// The sessions runRange will write (DIR/ENCOUNTER-CONDITION.json): an earlier run's are people's data like
// any session, kept unless --overwrite, as fly --record keeps one.
void checkRecordFolder(const SafetyRunOptions& o, const Suite& s) {
  if (o.record.empty()) return;
  if (!std::filesystem::is_directory(o.record))
    throw ConfigError("(command line)", "--record", o.record, "must be an existing folder");
  if (o.overwrite) return;
  std::size_t existing = 0;
  std::string first;
  std::error_code ec;
  for (std::size_t i = 0; i < o.suite.count; ++i) {
    const auto e = safety::makeEncounter(s.seed, i, s.careless);
    for (const auto& c : s.conds) {
      std::string name = c.name;
      std::replace(name.begin(), name.end(), ':', '-');
      const std::string path = o.record + "/" + e.scenario.name + "-" + name + o.recordExtension();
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

std::vector<safety::RunResult> runEncounters(const SafetyRunOptions& o, const Suite& s, std::size_t first,
                                             std::size_t count) {
  return safety::runRange(s.seed, first, count, s.careless, s.conds, o.suite.sets, o.record, s.participants,
                          o.recordExtension());
}

// --worker FIRST:COUNT: those encounters, one exact result line each on standard output.
int runWorker(const SafetyRunOptions& o, const Suite& s) {
  const auto colon = o.worker.find(':');
  if (colon == std::string::npos)
    throw ConfigError("(command line)", "--worker", o.worker, "must be FIRST:COUNT");
  const auto first = parseUnsigned("--worker", o.worker.substr(0, colon));
  const auto count = parseUnsigned("--worker", o.worker.substr(colon + 1));
  for (const auto& r : runEncounters(o, s, first, count)) std::printf("%s\n", safety::resultLine(r).c_str());
  return 0;
}

// --jobs N: N contiguous shares of the encounters in the process pool, each printing its result lines; the
// results sorted by (encounter, condition). *signal: the stop signal that ended it early (no results then).
std::vector<safety::RunResult> runShares(const SafetyRunOptions& o, const Suite& s, int* signal) {
  const std::size_t jobs = std::min(o.jobs, o.suite.count);
  std::vector<std::string> outputs(jobs);
  bool failed = false;
  const auto share = [&](std::size_t k) {
    const std::size_t first = k * o.suite.count / jobs, last = (k + 1) * o.suite.count / jobs;
    for (const auto& r : runEncounters(o, s, first, last - first))
      std::printf("%s\n", safety::resultLine(r).c_str());
    return 0;
  };
  const auto pool = runPool(jobs, {jobs, true}, share, [&](const TaskEnd& end) {
    failed = failed || !end.ok();
    outputs[end.task] = end.output;
  });
  *signal = pool.signal;
  if (pool.signal) return {};
  if (failed) throw std::runtime_error("a safety worker failed (its message is above)");
  std::vector<safety::RunResult> results;
  for (const auto& text : outputs) {
    std::size_t start = 0;
    for (std::size_t nl; (nl = text.find('\n', start)) != std::string::npos; start = nl + 1)
      results.push_back(safety::parseResultLine(text.substr(start, nl - start)));
  }
  std::sort(results.begin(), results.end(), [](const auto& a, const auto& b) {
    return a.index != b.index ? a.index < b.index : a.condition < b.condition;
  });
  if (results.size() != o.suite.count * s.conds.size())
    throw std::runtime_error("safety workers returned " + std::to_string(results.size()) +
                             " results, expected " + std::to_string(o.suite.count * s.conds.size()));
  return results;
}

}  // namespace

Suite setUpSuite(const SuiteOptions& o) {
  if (o.count < 1 || o.count > 1000000)
    throw ConfigError("(command line)", "--count", std::to_string(o.count), "must be in [1, 1000000]");
  Suite s;
  s.seed = parseUnsigned("--seed", o.seed);
  s.conds = suiteConditions(o);
  s.careless =
      recordings::loadPilotScript(trainer::resolveDataFile("--pilot script", "careless", "pilots")).careless;
  if (o.pilot != "careless") {
    const std::string file = trainer::resolveDataFile("--participants", o.participants, "pilots");
    s.participants = recordings::loadPilotScript(file).participants;
    if (s.participants.empty())
      throw ConfigError(file, "participants", "(none)", "--pilot participants needs an operator script");
  }
  (void)safety::scenarioFor(safety::makeEncounter(s.seed, 0, s.careless), s.conds.front(), o.sets);
  return s;
}

int runSafety(const SafetyRunOptions& o) {
  if (o.jobs < 1 || o.jobs > 256)
    throw ConfigError("(command line)", "--jobs", std::to_string(o.jobs), "must be in [1, 256]");
  const Suite s = setUpSuite(o.suite);
  if (!o.worker.empty()) return runWorker(o, s);
  checkRecordFolder(o, s);
  recordings::checkOutputs({},
                           {{"--csv", o.csv, recordings::OutputKind::kDerived},
                            {"--json", o.json, recordings::OutputKind::kDerived}},
                           false);
  int signal = 0;
  const auto results = o.jobs == 1 ? runEncounters(o, s, 0, o.suite.count) : runShares(o, s, &signal);
  if (signal) {
    std::fprintf(stderr, "pavtrainer: safety: stopped by signal %d; nothing written\n", signal);
    return 128 + signal;
  }
  const auto stats = safety::summarise(results, s.conds);
  std::fputs(safety::tableText(stats, o.suite.count, s.seed).c_str(), stdout);
  std::fputs(safety::pairedTableText(safety::pairedCollisions(results, s.conds)).c_str(), stdout);
  if (!o.csv.empty()) recordings::writeFileAtomically(o.csv, safety::csvText(stats));
  if (!o.json.empty())
    recordings::writeFileAtomically(o.json, safety::jsonText(stats, results, s.conds, o.suite.count, s.seed));
  return 0;
}

}  // namespace pav::study
