// The backslash escapes JSON and R string literals share, so each quoting function writes only what differs
// (JSON's \u00XX for other control bytes, R's \xXX for every byte outside printable ASCII).
#pragma once

#include <string>

namespace pav::core {

/// Appends the escape of `ch` when it is one of \ " newline, carriage return or tab; false (nothing
/// appended) for any other byte.
inline bool appendBackslashEscape(char ch, std::string& out) {
  switch (ch) {
    case '\\':
      out += "\\\\";
      return true;
    case '"':
      out += "\\\"";
      return true;
    case '\n':
      out += "\\n";
      return true;
    case '\r':
      out += "\\r";
      return true;
    case '\t':
      out += "\\t";
      return true;
    default:
      return false;
  }
}

}  // namespace pav::core
