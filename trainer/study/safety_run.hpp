// The safety suite as this program runs it (pavtrainer safety, batch --suite safety; docs/safety.md): its
// options as both commands take them, the suite they describe, and `pavtrainer safety`'s run: in this
// process, or in --jobs workers of the process pool (pool.hpp), each flying a contiguous share of the
// encounters and printing one exact line per flight; the results merged in (encounter, condition) order, so
// the output does not depend on the number of workers.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "input/autopilot.hpp"
#include "input/human_operator.hpp"
#include "trainer/safety/suite.hpp"

namespace pav::study {

/// The suite's options (trainer/cli/options.cpp declares them once for both commands).
struct SuiteOptions {
  std::size_t count = 1000;  // encounters
  std::string seed = "1";    // text: read strictly (parseUnsigned)
  std::string mode;          // paper | improved | filter | both | all: the command's default
  bool ablation = false;
  std::string pilot = "careless";                 // careless | participants | both
  std::string participants = "operators-airway";  // an operator script: its participants fly "op:" conditions
  std::vector<std::string> sets;                  // scenario overrides for every encounter
};

/// The suite the options describe, checked: bad values are recordings::ConfigError naming the option, and a
/// bad --set fails here, before any flight and before any file is written.
struct Suite {
  std::uint64_t seed = 0;
  std::vector<safety::Condition> conds;
  input::CarelessParams careless;                   // the careless pilot script's
  std::vector<input::OperatorParams> participants;  // the operator script's, unless pilot is careless
};
Suite setUpSuite(const SuiteOptions& options);

/// pavtrainer safety: the suite's options and the run's own.
struct SafetyRunOptions {
  SuiteOptions suite;
  std::size_t jobs = 1;    // worker processes (the result does not depend on it)
  std::string csv, json;   // the statistics as CSV; statistics and every flight's numbers as JSON
  std::string record;      // an existing folder: every flight's session, NAME-CONDITION.json
  bool overwrite = false;  // record: replace the sessions an earlier run left there
  bool compress = false;   // record: NAME-CONDITION.json.zst (zstd), not .json
  std::string recordExtension() const { return compress ? ".json.zst" : ".json"; }
  std::string worker;  // FIRST:COUNT: only those encounters, their result lines on standard output
};

/// Runs the suite and prints its table (and writes --csv, --json, --record); returns the exit status
/// (128 + the signal when stopped by one: nothing is written then).
int runSafety(const SafetyRunOptions& options);

}  // namespace pav::study
