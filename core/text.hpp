// Splitting a list written in one text ("10,20,30", "NAME:HASH:CELL", a PATH): the one splitter of the
// option and file readers.
#pragma once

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

}  // namespace pav::core
