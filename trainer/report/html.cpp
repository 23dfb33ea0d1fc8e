#include "trainer/report/html.hpp"

#include <cmath>
#include <cstdlib>
#include <string_view>

#include "trainer/version/version.hpp"

namespace pav::report {

std::string pageHead(const std::string& title) {
  return "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
         "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">"
         // Nothing is fetched: no script, no external style, font or image; the favicon request a browser
         // makes on its own is answered by an empty data: URL (no console error when opened from disk).
         "<link rel=\"icon\" href=\"data:,\">"
         "<title>" +
         esc(title) +
         "</title><style>"
         "body{font-family:sans-serif;margin:0 auto;max-width:1040px;padding:12px 20px;color:#222}"
         "h1{font-size:22px;margin:8px 0}h2{font-size:17px;margin:26px 0 6px;border-bottom:1px solid #ccc}"
         "table{border-collapse:collapse;font-size:13px;margin:6px 0}"
         "td,th{border:1px solid #ddd;padding:2px 7px;text-align:left;vertical-align:top}"
         "th{background:#f3f3f3}td.n{text-align:right;font-variant-numeric:tabular-nums}"
         "table.safety td{white-space:nowrap}"
         "svg.chart{display:block;margin:8px 0;background:#fff}"
         ".grid{display:flex;flex-wrap:wrap;gap:0 16px}.note{color:#555;font-size:13px}"
         ".SAFE{color:#1a7f1a;font-weight:bold}.CONTACT{color:#b26b00;font-weight:bold}"
         ".CRASH{color:#c01818;font-weight:bold}"
         ".incomplete{color:#c01818;font-weight:bold}.complete{color:#1a7f1a;font-weight:bold}"
         ".warning{border-left:4px solid #b26b00;padding:2px 10px;background:#fff8ec}"
         "</style></head><body>\n";
}

std::string pageFoot(const std::string& note) {
  return "<p class=\"note\">" + esc(note) + " Written by pavtrainer " + esc(trainer::kVersion) + " (" +
         esc(trainer::kCommit) + ").</p>\n</body></html>\n";
}

std::string tableHtml(const Table& t) {
  std::string s = "<table" + (t.cls.empty() ? std::string() : " class=\"" + t.cls + "\"") + ">";
  if (!t.head.empty()) {
    s += "<tr>";
    for (const auto& h : t.head) s += "<th>" + esc(h) + "</th>";
    s += "</tr>";
  }
  for (const auto& r : t.rows) {
    s += "<tr>";
    for (std::size_t i = 0; i < r.size(); ++i) {
      // Right-aligned: a cell that is one number (with its unit at most), not a sentence that starts with
      // one.
      char* end = nullptr;
      std::strtod(r[i].c_str(), &end);
      const bool numeric =
          !t.head.empty() && !r[i].empty() && end != r[i].c_str() &&
          (*end == '\0' || (*end == ' ' && std::string_view(end + 1).find(' ') == std::string_view::npos));
      s += numeric && i > 0 ? "<td class=\"n\">" + r[i] + "</td>" : "<td>" + r[i] + "</td>";
    }
    s += "</tr>";
  }
  return s + "</table>\n";
}

std::string opt(const std::optional<double>& v, const char* unit) {
  if (!v || !std::isfinite(*v)) return "n/a";
  return num(*v) + (*unit ? std::string(" ") + unit : "");
}

std::string yesNo(bool b) {
  return b ? "yes" : "no";
}

}  // namespace pav::report
