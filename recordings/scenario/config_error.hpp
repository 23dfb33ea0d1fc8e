// The error every file the trainer reads raises: it names file, field and value.
#pragma once

#include <stdexcept>
#include <string>

namespace pav::recordings {

/// Bad input at a boundary. what() reads "FILE: FIELD = VALUE: RULE".
class ConfigError : public std::runtime_error {
 public:
  ConfigError(const std::string& file, const std::string& field, const std::string& value,
              const std::string& rule)
      : std::runtime_error(file + ": " + (field.empty() ? "" : field + " = " + shortValue(value) + ": ") +
                           rule) {}

 private:
  // A message quotes a short excerpt of a bad value, never a 100 MB array.
  static std::string shortValue(const std::string& value) {
    constexpr std::size_t kMax = 120;
    if (value.size() <= kMax) return value;
    return value.substr(0, kMax) + "... (" + std::to_string(value.size()) + " characters)";
  }
};

}  // namespace pav::recordings
