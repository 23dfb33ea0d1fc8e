// Lists and numbers in one text: splitting a list ("10,20,30", "NAME:HASH:CELL", a PATH), the one splitter
// of the option and file readers, and a double as the shortest text that reads back as it.
#pragma once

#include <charconv>
#include <string>
#include <string_view>
#include <vector>

namespace pav::core {

/// The pieces of text between the separators, in order, empty ones kept: "a,,b" -> {"a", "", "b"}, "" ->
/// {""}, "a," -> {"a", ""}. Callers decide what an empty piece means.
inline std::vector<std::string> splitAt(std::string_view text, char separator) {
  std::vector<std::string> pieces;
  for (std::size_t start = 0;;) {
    const std::size_t at = text.find(separator, start);
    pieces.emplace_back(
        text.substr(start, at == std::string_view::npos ? std::string_view::npos : at - start));
    if (at == std::string_view::npos) return pieces;
    start = at + 1;
  }
}

/// The shortest text that reads back as the same double ("0.1", "12.345678901234567", "1e+300"; "inf",
/// "nan" as to_chars spells them): what a value passed on as text must keep to the last bit.
inline std::string exactText(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

}  // namespace pav::core
