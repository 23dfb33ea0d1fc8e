#include "trainer/report/svg.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <utility>

namespace pav::report {
namespace {

constexpr int kLegendRow = 17;

std::string px(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.1f", v);
  return b;
}

// An estimate of a label's width at the 12 px sans-serif the page uses (no font metrics offline).
double textWidth(std::string_view s) {
  return 6.6 * static_cast<double>(s.size());
}

// Legend entries flowed in rows under the title; returns the rows' height and appends the SVG.
}  // namespace

int layoutLegend(const std::vector<LegendEntry>& entries, int width, std::string* out, int y_top) {
  double x = kLeft;
  int row = 0;
  std::string svg = "<g class=\"legend\" font-size=\"12\">";
  for (const auto& e : entries) {
    const double w = 30 + textWidth(e.label) + 14;
    if (x + w > width - kRight && x > kLeft) {
      x = kLeft;
      ++row;
    }
    const double y = y_top + row * kLegendRow + 9;
    const std::string c = hex(e.rgb);
    switch (e.kind) {
      case LegendEntry::kMarker:
        svg += "<circle cx=\"" + px(x + 12) + "\" cy=\"" + px(y) + "\" r=\"4\" fill=\"" + c + "\"/>";
        break;
      case LegendEntry::kBox:
        svg += "<rect x=\"" + px(x + 4) + "\" y=\"" + px(y - 5) + "\" width=\"16\" height=\"10\" fill=\"" +
               c + "\" fill-opacity=\"0.5\" stroke=\"" + c + "\"/>";
        break;
      default: {
        const char* dash = e.kind == LegendEntry::kDashed   ? " stroke-dasharray=\"6 3\""
                           : e.kind == LegendEntry::kDotted ? " stroke-dasharray=\"2 3\""
                                                            : "";
        svg += "<line x1=\"" + px(x) + "\" y1=\"" + px(y) + "\" x2=\"" + px(x + 24) + "\" y2=\"" + px(y) +
               "\" stroke=\"" + c + "\" stroke-width=\"2\"" + dash + "/>";
      }
    }
    svg += "<text x=\"" + px(x + 30) + "\" y=\"" + px(y + 4) + "\">" + esc(e.label) + "</text>";
    x += w;
  }
  svg += "</g>";
  if (out) *out += svg;
  return entries.empty() ? 0 : (row + 1) * kLegendRow + 4;
}

std::string axes(const Frame& f, const std::string& x_label, const std::string& y_label, bool x_ticks,
                 bool y_ticks) {
  std::string s = "<g class=\"axes\" font-size=\"11\" fill=\"#333\">";
  s += "<rect x=\"" + px(f.x0) + "\" y=\"" + px(f.y0) + "\" width=\"" + px(f.x1 - f.x0) + "\" height=\"" +
       px(f.y1 - f.y0) + "\" fill=\"none\" stroke=\"#888\"/>";
  for (double v : y_ticks ? niceTicks(f.lo_y, f.hi_y, 5) : std::vector<double>{}) {
    const double y = f.sy(v);
    s += "<line x1=\"" + px(f.x0) + "\" x2=\"" + px(f.x1) + "\" y1=\"" + px(y) + "\" y2=\"" + px(y) +
         "\" stroke=\"#e4e4e4\"/><text x=\"" + px(f.x0 - 5) + "\" y=\"" + px(y + 4) +
         "\" text-anchor=\"end\">" + num(v) + "</text>";
  }
  if (x_ticks) {
    for (double v : niceTicks(f.lo_x, f.hi_x, 8)) {
      const double x = f.sx(v);
      s += "<line x1=\"" + px(x) + "\" x2=\"" + px(x) + "\" y1=\"" + px(f.y0) + "\" y2=\"" + px(f.y1) +
           "\" stroke=\"#eeeeee\"/><text x=\"" + px(x) + "\" y=\"" + px(f.y1 + 15) +
           "\" text-anchor=\"middle\">" + num(v) + "</text>";
    }
  }
  s += "<text class=\"x-label\" x=\"" + px(0.5 * (f.x0 + f.x1)) + "\" y=\"" + px(f.y1 + 34) +
       "\" text-anchor=\"middle\" font-size=\"12\">" + esc(x_label) + "</text>";
  const double ym = 0.5 * (f.y0 + f.y1);
  s += "<text class=\"y-label\" transform=\"translate(16 " + px(ym) +
       ") rotate(-90)\" text-anchor=\"middle\" font-size=\"12\">" + esc(y_label) + "</text>";
  return s + "</g>";
}

std::string open(const std::string& id, const std::string& title, int width, int height) {
  return "<svg class=\"chart\" data-chart=\"" + esc(id) + "\" xmlns=\"http://www.w3.org/2000/svg\" width=\"" +
         std::to_string(width) + "\" height=\"" + std::to_string(height) + "\" viewBox=\"0 0 " +
         std::to_string(width) + " " + std::to_string(height) +
         "\" font-family=\"sans-serif\"><text class=\"title\" x=\"" + px(kLeft) +
         "\" y=\"18\" font-size=\"14\" font-weight=\"bold\">" + esc(title) + "</text>";
}

namespace {

void extent(double& lo, double& hi, double v) {
  if (!std::isfinite(v)) return;
  lo = std::min(lo, v);
  hi = std::max(hi, v);
}

void settle(double& lo, double& hi, double pad_fraction) {
  if (!(hi >= lo)) lo = 0.0, hi = 1.0;
  if (hi - lo < 1e-12) {
    const double d = std::max(std::abs(lo) * 0.1, 0.5);
    lo -= d, hi += d;
    return;
  }
  const double p = pad_fraction * (hi - lo);
  lo -= p, hi += p;
}

}  // namespace

namespace {

void appendUtf8(std::string& out, char32_t c) {
  if (c < 0x80) {
    out += static_cast<char>(c);
  } else if (c < 0x800) {
    out += static_cast<char>(0xc0 | (c >> 6));
    out += static_cast<char>(0x80 | (c & 0x3f));
  } else if (c < 0x10000) {
    out += static_cast<char>(0xe0 | (c >> 12));
    out += static_cast<char>(0x80 | ((c >> 6) & 0x3f));
    out += static_cast<char>(0x80 | (c & 0x3f));
  } else {
    out += static_cast<char>(0xf0 | (c >> 18));
    out += static_cast<char>(0x80 | ((c >> 12) & 0x3f));
    out += static_cast<char>(0x80 | ((c >> 6) & 0x3f));
    out += static_cast<char>(0x80 | (c & 0x3f));
  }
}

// The code point at text[i] and its length; 0xFFFD and 1 for a byte that does not start valid UTF-8 (an
// overlong form, a surrogate, a truncated sequence).
std::pair<char32_t, std::size_t> decodeUtf8(std::string_view t, std::size_t i) {
  const auto b = [&](std::size_t k) { return static_cast<unsigned char>(t[k]); };
  const unsigned char c = b(i);
  if (c < 0x80) return {c, 1};
  const std::size_t n = c >= 0xf0 ? 4 : c >= 0xe0 ? 3 : c >= 0xc2 ? 2 : 0;
  if (n == 0 || c > 0xf4 || i + n > t.size()) return {0xfffd, 1};
  char32_t v = c & (0x3f >> (n - 1));
  for (std::size_t k = 1; k < n; ++k) {
    if ((b(i + k) & 0xc0) != 0x80) return {0xfffd, 1};
    v = (v << 6) | (b(i + k) & 0x3f);
  }
  const char32_t min = n == 2 ? 0x80 : n == 3 ? 0x800 : 0x10000;
  if (v < min || v > 0x10ffff || (v >= 0xd800 && v <= 0xdfff)) return {0xfffd, 1};
  return {v, n};
}

}  // namespace

std::string esc(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  std::string open;  // the bidi embeddings ('E') and isolates ('I') the text opened and has not closed
  bool bidi = false;
  for (std::size_t i = 0; i < text.size();) {
    const auto [c, n] = decodeUtf8(text, i);
    i += n;
    switch (c) {
      case '&':
        out += "&amp;";
        continue;
      case '<':
        out += "&lt;";
        continue;
      case '>':
        out += "&gt;";
        continue;
      case '"':
        out += "&quot;";
        continue;
      case '\'':
        out += "&#39;";
        continue;
      case '\t':
      case '\n':
        out += static_cast<char>(c);
        continue;
      default:
        break;
    }
    if (c < 0x20) {
      appendUtf8(out, 0x2400 + c);  // NUL as U+2400, BEL as U+2407, ...: visible, never a control
    } else if (c == 0x7f) {
      appendUtf8(out, 0x2421);
    } else if (c >= 0x80 && c <= 0x9f) {
      appendUtf8(out, 0xfffd);
    } else {
      if ((c >= 0x202a && c <= 0x202e) || (c >= 0x2066 && c <= 0x2069)) {
        bidi = true;
        if (c == 0x202c) {  // PDF closes the innermost embedding, never past an isolate
          if (!open.empty() && open.back() == 'E') open.pop_back();
        } else if (c == 0x2069) {  // PDI closes the innermost isolate and what it holds
          const auto k = open.rfind('I');
          if (k != std::string::npos) open.erase(k);
        } else {
          open += c >= 0x2066 ? 'I' : 'E';
        }
      }
      appendUtf8(out, c);
    }
  }
  if (!bidi) return out;
  for (auto k = open.rbegin(); k != open.rend(); ++k) appendUtf8(out, *k == 'E' ? 0x202c : 0x2069);
  std::string isolated;
  appendUtf8(isolated, 0x2068);  // FSI
  isolated += out;
  appendUtf8(isolated, 0x2069);  // PDI
  return isolated;
}

std::string hex(const Rgb& c) {
  char b[8];
  std::snprintf(b, sizeof b, "#%02x%02x%02x", c[0], c[1], c[2]);
  return b;
}

std::string num(double v) {
  if (!std::isfinite(v)) return "";
  if (std::abs(v) < 1e-12) v = 0.0;  // no "-0" or "1e-17" on an axis
  char b[32];
  std::snprintf(b, sizeof b, "%.4g", v);
  return b;
}

std::vector<double> niceTicks(double lo, double hi, int target) {
  std::vector<double> out;
  if (!(hi > lo) || !std::isfinite(lo) || !std::isfinite(hi) || target < 1) return out;
  const double raw = (hi - lo) / target;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = mag;
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    step = m * mag;
    if (step >= raw) break;
  }
  for (double v = std::ceil(lo / step) * step; v <= hi + 1e-9 * step; v += step) out.push_back(v);
  return out;
}

Rgb paletteColour(std::size_t i) {
  static constexpr Rgb kTab10[] = {{31, 119, 180},  {214, 39, 40}, {44, 160, 44},   {255, 127, 14},
                                   {148, 103, 189}, {140, 86, 75}, {227, 119, 194}, {127, 127, 127},
                                   {188, 189, 34},  {23, 190, 207}};
  return kTab10[i % 10];
}

std::string lineChartSvg(const LineChart& c, int width, int height) {
  std::vector<LegendEntry> legend;
  for (const auto& s : c.series)
    legend.push_back({s.label, s.rgb, s.dashed ? LegendEntry::kDashed : LegendEntry::kLine});
  for (const auto& g : c.guides)
    if (!g.label.empty()) legend.push_back({g.label, Rgb{110, 110, 110}, LegendEntry::kDashed});
  if (!c.markers.empty() && !c.marker_legend.empty())
    legend.push_back({c.marker_legend, Rgb{150, 150, 150}, LegendEntry::kDotted});
  const int legend_h = layoutLegend(legend, width, nullptr, kTitle);

  double lo_x = c.x_min, hi_x = c.x_max, lo_y = c.y_min, hi_y = c.y_max;
  if (!(hi_x > lo_x)) {
    lo_x = std::numeric_limits<double>::infinity(), hi_x = -lo_x;
    for (const auto& s : c.series)
      for (double v : s.x) extent(lo_x, hi_x, v);
    settle(lo_x, hi_x, 0.0);
  }
  if (!(hi_y > lo_y)) {
    lo_y = std::numeric_limits<double>::infinity(), hi_y = -lo_y;
    for (const auto& s : c.series)
      for (double v : s.y) extent(lo_y, hi_y, v);
    for (const auto& g : c.guides) extent(lo_y, hi_y, g.y);
    settle(lo_y, hi_y, 0.06);
  }
  const Frame f{kLeft,
                static_cast<double>(width - kRight),
                static_cast<double>(kTitle + legend_h),
                static_cast<double>(height - kBottom),
                lo_x,
                hi_x,
                lo_y,
                hi_y};
  const std::string clip = "clip-" + c.id;
  std::string s = open(c.id, c.title, width, height);
  layoutLegend(legend, width, &s, kTitle);
  s += "<defs><clipPath id=\"" + esc(clip) + "\"><rect x=\"" + px(f.x0) + "\" y=\"" + px(f.y0) +
       "\" width=\"" + px(f.x1 - f.x0) + "\" height=\"" + px(f.y1 - f.y0) + "\"/></clipPath></defs>";
  s += axes(f, c.x_label, c.y_label, true);
  s += "<g clip-path=\"url(#" + esc(clip) + ")\">";
  for (const auto& m : c.markers) {
    const double x = f.sx(m.x);
    s += "<line class=\"marker\" x1=\"" + px(x) + "\" x2=\"" + px(x) + "\" y1=\"" + px(f.y0) + "\" y2=\"" +
         px(f.y1) + "\" stroke=\"#999\" stroke-dasharray=\"2 3\"><title>" + esc(m.label) + "</title></line>";
  }
  for (const auto& g : c.guides) {
    const double y = f.sy(g.y);
    s += "<line x1=\"" + px(f.x0) + "\" x2=\"" + px(f.x1) + "\" y1=\"" + px(y) + "\" y2=\"" + px(y) +
         "\" stroke=\"#6e6e6e\" stroke-dasharray=\"6 3\"/>";
  }
  for (const auto& ser : c.series) {
    std::string d;
    bool pen = false;
    // Far outside values (eq 3's "infinite" force) are pinned just beyond the frame: the clip hides them
    // without coordinates of 1e9 px.
    const double y_far_lo = f.y0 - 50, y_far_hi = f.y1 + 50;
    for (std::size_t i = 0; i < ser.x.size() && i < ser.y.size(); ++i) {
      if (!std::isfinite(ser.y[i]) || !std::isfinite(ser.x[i])) {
        pen = false;
        continue;
      }
      const double y = std::clamp(f.sy(ser.y[i]), y_far_lo, y_far_hi);
      d += (pen ? "L" : "M") + px(f.sx(ser.x[i])) + " " + px(y);
      pen = true;
    }
    s += "<path data-series=\"" + esc(ser.label) + "\" d=\"" + d + "\" fill=\"none\" stroke=\"" +
         hex(ser.rgb) + "\" stroke-width=\"1.5\"" + (ser.dashed ? " stroke-dasharray=\"6 3\"" : "") +
         " stroke-linejoin=\"round\"/>";
  }
  s += "</g></svg>";
  return s;
}

std::vector<std::string> wrapLabel(const std::string& text, std::size_t max_chars) {
  std::vector<std::string> pieces;  // each ends at a break: after '-', '_' or ' '
  std::string cur;
  for (const char ch : text) {
    cur.push_back(ch);
    if (ch == '-' || ch == '_' || ch == ' ') pieces.push_back(std::move(cur)), cur.clear();
  }
  if (!cur.empty()) pieces.push_back(cur);
  std::vector<std::string> lines;
  std::string line;
  for (auto piece : pieces) {
    while (piece.size() > max_chars) {  // a word longer than the slot: in pieces of the slot's width
      if (!line.empty()) lines.push_back(std::move(line)), line.clear();
      lines.push_back(piece.substr(0, max_chars));
      piece.erase(0, max_chars);
    }
    if (!line.empty() && line.size() + piece.size() > max_chars)
      lines.push_back(std::move(line)), line.clear();
    line += piece;
  }
  if (!line.empty()) lines.push_back(line);
  if (lines.empty()) lines.push_back("");
  return lines;
}

std::string errorBarChartSvg(const ErrorBarChart& c, int width, int height) {
  std::vector<LegendEntry> legend;
  for (const auto& s : c.series) legend.push_back({s.label, s.rgb, LegendEntry::kMarker});
  const int legend_h = layoutLegend(legend, width, nullptr, kTitle);
  double lo = c.from_zero ? 0.0 : std::numeric_limits<double>::infinity(), hi = c.from_zero ? 0.0 : -lo;
  for (const auto& s : c.series) {
    for (const auto& p : s.points) extent(lo, hi, p.lo), extent(lo, hi, p.hi), extent(lo, hi, p.value);
  }
  settle(lo, hi, 0.08);
  if (c.from_zero && lo < 0 && hi > 0 && lo > -0.08 * hi * 1.01) lo = 0.0;  // no band below 0 for counts
  const std::size_t n_cat = std::max<std::size_t>(c.categories.size(), 1);
  // Category labels under the axis, whole: wrapped after '-', '_' or ' ' (a word longer than the slot is
  // cut into pieces, never shortened), the frame raised by the extra lines.
  const double slot = (width - kLeft - kRight) / static_cast<double>(n_cat);
  const std::size_t max_chars = std::max<std::size_t>(4, static_cast<std::size_t>(slot / 6.6));
  std::vector<std::vector<std::string>> labels;
  std::size_t lines = 1;
  for (const auto& name : c.categories) {
    labels.push_back(wrapLabel(name.empty() ? "(none)" : name, max_chars));
    lines = std::max(lines, labels.back().size());
  }
  const double extra = 11.0 * static_cast<double>(lines - 1);
  const Frame f{kLeft,
                static_cast<double>(width - kRight),
                static_cast<double>(kTitle + legend_h),
                static_cast<double>(height - kBottom - 10) - extra,
                -0.5,
                static_cast<double>(n_cat) - 0.5,
                lo,
                hi};
  std::string s = open(c.id, c.title, width, height);
  layoutLegend(legend, width, &s, kTitle);
  s += axes(f, "", c.y_label, false);
  s += "<text class=\"x-label\" x=\"" + px(0.5 * (f.x0 + f.x1)) + "\" y=\"" + px(f.y1 + 34 + extra) +
       "\" text-anchor=\"middle\" font-size=\"12\" fill=\"#333\">" + esc(c.x_label) + "</text>";
  for (std::size_t k = 0; k < c.categories.size(); ++k) {
    s += "<text x=\"" + px(f.sx(static_cast<double>(k))) + "\" y=\"" + px(f.y1 + 15) +
         "\" text-anchor=\"middle\" font-size=\"11\"><title>" + esc(c.categories[k]) + "</title>";
    for (std::size_t i = 0; i < labels[k].size(); ++i)
      s += "<tspan x=\"" + px(f.sx(static_cast<double>(k))) + "\" dy=\"" + (i ? "11" : "0") + "\">" +
           esc(labels[k][i]) + "</tspan>";
    s += "</text>";
  }
  const double n_ser = static_cast<double>(std::max<std::size_t>(c.series.size(), 1));
  for (std::size_t j = 0; j < c.series.size(); ++j) {
    const auto& ser = c.series[j];
    const std::string col = hex(ser.rgb);
    s += "<g data-series=\"" + esc(ser.label) + "\" fill=\"" + col + "\" stroke=\"" + col + "\">";
    for (const auto& p : ser.points) {
      const auto it = std::find(c.categories.begin(), c.categories.end(), p.category);
      if (it == c.categories.end() || !std::isfinite(p.value)) continue;
      const double k = static_cast<double>(it - c.categories.begin());
      const double x = f.sx(k + (static_cast<double>(j) + 0.5 - 0.5 * n_ser) * 0.5 / n_ser);
      const double ylo = f.sy(p.lo), yhi = f.sy(p.hi), y = f.sy(p.value);
      s += "<g class=\"point\" data-category=\"" + esc(p.category) + "\"><title>" + esc(p.category) + ": " +
           num(p.value) + " [" + num(p.lo) + ", " + num(p.hi) + "] " + esc(p.note) + "</title>";
      if (p.hi > p.lo) {
        s += "<line x1=\"" + px(x) + "\" x2=\"" + px(x) + "\" y1=\"" + px(ylo) + "\" y2=\"" + px(yhi) +
             "\" stroke-width=\"1.5\"/>";
        for (double yy : {ylo, yhi})
          s += "<line x1=\"" + px(x - 5) + "\" x2=\"" + px(x + 5) + "\" y1=\"" + px(yy) + "\" y2=\"" +
               px(yy) + "\" stroke-width=\"1.5\"/>";
      }
      s += "<circle cx=\"" + px(x) + "\" cy=\"" + px(y) + "\" r=\"4\"/>";
      if (!p.note.empty())
        s += "<text x=\"" + px(x + 7) + "\" y=\"" + px(y - 6) + "\" font-size=\"10\" stroke=\"none\">" +
             esc(p.note) + "</text>";
      s += "</g>";
    }
    s += "</g>";
  }
  return s + "</svg>";
}

std::string timelineSvg(const std::string& id, const std::string& title, const std::vector<TimelineRow>& rows,
                        double t_min, double t_max, int width) {
  std::vector<LegendEntry> legend;
  for (const auto& r : rows)
    legend.push_back({r.type + " (" + std::to_string(r.events.size()) + ")", r.rgb, LegendEntry::kMarker});
  const int legend_h = layoutLegend(legend, width, nullptr, kTitle);
  const int row_h = 18;
  const int plot_h = std::max<int>(1, static_cast<int>(rows.size())) * row_h + 8;
  const int height = kTitle + legend_h + plot_h + kBottom;
  if (!(t_max > t_min)) t_max = t_min + 1.0;
  const Frame f{kLeft,
                static_cast<double>(width - kRight),
                static_cast<double>(kTitle + legend_h),
                static_cast<double>(kTitle + legend_h + plot_h),
                t_min,
                t_max,
                0.0,
                1.0};
  std::string s = open(id, title, width, height);
  layoutLegend(legend, width, &s, kTitle);
  // The axes without y ticks: the rows are named by the legend and at their left.
  s += axes(f, "t [s]", "event", true, false);
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const auto& r = rows[k];
    const double y = f.y0 + 4 + (static_cast<double>(k) + 0.5) * row_h;
    const std::string col = hex(r.rgb);
    s += "<line x1=\"" + px(f.x0) + "\" x2=\"" + px(f.x1) + "\" y1=\"" + px(y) + "\" y2=\"" + px(y) +
         "\" stroke=\"#f0f0f0\"/>";
    s += "<g data-series=\"" + esc(r.type) + "\" fill=\"" + col + "\">";
    for (const auto& e : r.events) {
      s += "<rect x=\"" + px(f.sx(e.t_s) - 2) + "\" y=\"" + px(y - 6) +
           "\" width=\"4\" height=\"12\"><title>t = " + num(e.t_s) + " s: " + esc(r.type) +
           (e.detail.empty() ? "" : " " + esc(e.detail)) + "</title></rect>";
    }
    s += "</g>";
  }
  return s + "</svg>";
}

}  // namespace pav::report
