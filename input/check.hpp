// Internal to input/: the one way its validators reject a parameter.
#pragma once

#include <sstream>
#include <stdexcept>
#include <string>

namespace pav::input::detail {

/// Throws std::invalid_argument("FIELD = VALUE: RULE") unless ok; recordings/ adds the file name.
inline void check(bool ok, const std::string& field, double value, const char* rule) {
  if (ok) return;
  std::ostringstream m;
  m << field << " = " << value << ": " << rule;
  throw std::invalid_argument(m.str());
}

}  // namespace pav::input::detail
