// One cell of a study, run in its results folder as `batch --index I` runs it: skipped when its result exists
// for its configuration, flown again when that result is damaged or an interrupted run left its journal,
// its row in the study index started and finished around the flight.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "trainer/study/batch.hpp"
#include "trainer/study/index.hpp"

namespace pav::study {

/// Where a cell's result goes and the hash it carries.
struct CellPlan {
  std::size_t index = 0;
  std::string rel, config_hash;  // the result's path in the results folder (cellPath), and the hash
};
CellPlan planCell(const BatchStudy& b, std::size_t i);

/// An experiment's cell i: flown by fly (FlyCell) with the results folder as the working directory. Returns
/// the cell's exit status (0 when skipped).
int runExperimentCell(const BatchStudy& b, const std::string& dir, std::size_t i, const FlyCell& fly);

/// The shell line that runs experiment cell i: `cd DIR && pavtrainer fly ...`, each word quoted for a POSIX
/// shell (pasted or eval'ed, it runs this command and nothing else).
std::string cellCommandLine(const BatchStudy& b, const std::string& dir, std::size_t i);

/// The safety suite's cell i: one encounter under one condition, its result line written with its hash.
int runSafetyCell(const BatchStudy& b, const std::string& dir, std::size_t i);

/// Rows for the given cells whose sessions exist but the index does not list (it was deleted, or moved away
/// as damaged): the sessions are the results, so the index is rebuilt from them. Experiments only (a safety
/// cell's row comes from its flight). Returns how many were added.
std::size_t reindexSessions(const BatchStudy& b, const std::string& dir,
                            const std::vector<std::size_t>& cells, StudyIndex& index);

}  // namespace pav::study
