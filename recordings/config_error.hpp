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
      : std::runtime_error(file + ": " + (field.empty() ? "" : field + " = " + value + ": ") + rule) {}
};

}  // namespace pav::recordings
