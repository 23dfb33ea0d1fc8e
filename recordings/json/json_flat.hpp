// Any JSON value as a flat list of leaves: what a reader shows without knowing the value's schema (the
// summary's lesson result, a safety suite's --json output, in `pavtrainer report`).
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace pav::recordings {

/// One leaf: its path ("lesson.criteria[0].name"; "" for a scalar at the top) and its value as text (a
/// string's characters, a number as the file wrote it, true, false, null).
struct FlatLeaf {
  std::string path;
  std::string value;
  bool string = false;  // value was a JSON string
};

/// The leaves of text in document order (objects keep their key order). An empty object or array is one
/// leaf with value "{}" or "[]". Throws ConfigError naming source for malformed JSON, nesting deeper than
/// json_read's limit or duplicate keys.
std::vector<FlatLeaf> flattenJson(std::string_view text, const std::string& source);

/// The same for a file (at most 256 MB); ConfigError naming the file when it cannot be read.
std::vector<FlatLeaf> flattenJsonFile(const std::string& path);

}  // namespace pav::recordings
