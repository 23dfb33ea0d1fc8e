// A "sagat" block of an experiment or a lesson file (docs/studies.md, "Awareness probes"): {"times_s": [..]}
// or {"random": {"count", "min_s", "max_s"}}, and "queries" [..], read into fly's --sagat and
// --sagat-queries texts (recordings/session/sagat.hpp parses those: one grammar for every way in).
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <utility>

namespace pav::recordings::detail {

/// (--sagat, --sagat-queries) of the block at `where` in file. Throws ConfigError naming file, field and
/// value: not an object, neither or both of times_s and random, a time < 0 or out of order, a count outside
/// [1, 100], max_s < min_s, an unknown or repeated query, an unknown key.
std::pair<std::string, std::string> sagatBlockOptions(const nlohmann::json& block, const std::string& file,
                                                      const std::string& where);

}  // namespace pav::recordings::detail
