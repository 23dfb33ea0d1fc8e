// A CSV text split into rows of cells at every ',' (the exports quote nothing), for the tests that read the
// exports back; a line ending in ',' has an empty last cell.
#pragma once

#include <sstream>
#include <string>
#include <vector>

namespace pav::test {

inline std::vector<std::vector<std::string>> csvRows(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) {
    std::vector<std::string> cells;
    std::istringstream cell_stream(line);
    for (std::string cell; std::getline(cell_stream, cell, ',');) cells.push_back(cell);
    if (!line.empty() && line.back() == ',') cells.emplace_back();
    rows.push_back(std::move(cells));
  }
  return rows;
}

}  // namespace pav::test
