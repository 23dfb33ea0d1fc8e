// The one way a module rejects a parameter: std::invalid_argument "FIELD = VALUE: RULE". The file readers
// (recordings/) add the file's name around it; the value is spelled by the caller where its form is fixed by
// the format (a JSON text, std::to_string's six decimals, a clipped option text).
#pragma once

#include <sstream>
#include <stdexcept>
#include <string>

namespace pav::core {

/// A double as an ostream prints it: six significant digits, the shortest of %g ("0.1", "1e+06", "inf").
inline std::string shown(double value) {
  std::ostringstream s;
  s << value;
  return s.str();
}

/// Throws std::invalid_argument("FIELD = VALUE: RULE"), the value as given.
[[noreturn]] inline void rejectField(const std::string& field, const std::string& value,
                                     const std::string& rule) {
  throw std::invalid_argument(field + " = " + value + ": " + rule);
}

/// Throws std::invalid_argument("FIELD = VALUE: RULE"), the value as shown() prints it.
[[noreturn]] inline void rejectField(const std::string& field, double value, const std::string& rule) {
  rejectField(field, shown(value), rule);
}

/// rejectField(field, value, rule) unless ok. The message is built only for a bad value.
inline void checkField(bool ok, const std::string& field, double value, const char* rule) {
  if (!ok) rejectField(field, value, rule);
}

}  // namespace pav::core
