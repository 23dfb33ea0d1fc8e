// The report's page skeleton and tables: the head with its style, the foot with the binary's version, HTML
// tables of escaped cells. Text is escaped with esc (svg.hpp).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "trainer/report/svg.hpp"

namespace pav::report {

/// The width of the page's charts and maps, px.
inline constexpr int kWidth = 1000;

/// <!DOCTYPE html> up to <body>: the title and the inline style (nothing is fetched).
std::string pageHead(const std::string& title);
/// The closing note (with the version and commit of the binary that wrote the page) and </html>.
std::string pageFoot(const std::string& note);

struct Table {
  std::vector<std::string> head;
  std::vector<std::vector<std::string>> rows;  // cells already escaped HTML
  std::string cls;
};

/// The table; a cell that is one number (with its unit at most) is right-aligned.
std::string tableHtml(const Table& t);

/// A value with its unit, "n/a" when undefined or not finite.
std::string opt(const std::optional<double>& v, const char* unit = "");
std::string yesNo(bool b);

}  // namespace pav::report
