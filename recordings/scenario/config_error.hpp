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
  // A message quotes a short excerpt of a bad value, never a 100 MB array, on one line: control characters
  // (a newline, a carriage return, an escape sequence for the terminal) are written as \n, \r, \t or \xHH, so
  // a bad value cannot forge a second line of the message or drive the terminal.
  static std::string shortValue(const std::string& value) {
    constexpr std::size_t kMax = 120;
    std::string out;
    for (std::size_t i = 0; i < value.size() && i < kMax; ++i) {
      const auto c = static_cast<unsigned char>(value[i]);
      if (c == '\n') {
        out += "\\n";
      } else if (c == '\r') {
        out += "\\r";
      } else if (c == '\t') {
        out += "\\t";
      } else if (c < 0x20 || c == 0x7f) {
        static constexpr char kHex[] = "0123456789abcdef";
        out += "\\x";
        out.push_back(kHex[c >> 4]);
        out.push_back(kHex[c & 15]);
      } else {
        out.push_back(value[i]);
      }
    }
    if (value.size() > kMax) out += "... (" + std::to_string(value.size()) + " characters)";
    return out;
  }
};

}  // namespace pav::recordings
