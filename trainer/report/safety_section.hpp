// The folder page's safety suite section: a suite's --json output, or a batch's safety cells summarised by
// the suite's own code (docs/safety.md, docs/studies.md).
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "recordings/json/json_flat.hpp"

namespace pav::report {

/// One suite output (its leaves, from file; rel names it on the page; index: its place, for the chart's id):
/// the collision rate per encounter family with Wilson intervals, and the table. ConfigError when it has no
/// stats.
std::string safetySection(const std::filesystem::path& file, const std::string& rel,
                          const std::vector<recordings::FlatLeaf>& leaves, std::size_t index);

/// A batch's safety suite (DIR/study.json of kind "safety" and DIR/safety/cell-NNNNNN.txt, each line 2 a
/// suite result line) summarised as `pavtrainer safety` does, as the leaves of its --json output. Empty when
/// dir is no such folder.
std::vector<recordings::FlatLeaf> studySafety(const std::filesystem::path& dir);

}  // namespace pav::report
