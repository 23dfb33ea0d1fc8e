// One CSV field (RFC 4180): as it is, or in double quotes with its quotes doubled when it holds a comma, a
// quote or a line break. Shared by every CSV the trainer writes (analyze, progress, studies).
#pragma once

#include <string>

namespace pav::recordings {

inline std::string csvField(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"') out.push_back('"');
    out.push_back(c);
  }
  return out + "\"";
}

}  // namespace pav::recordings
