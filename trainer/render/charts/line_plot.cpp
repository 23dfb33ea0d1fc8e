#include "trainer/render/charts/line_plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

namespace pav::trainer {
namespace {

constexpr int kTop = 52, kLeft = 84, kRight = 190, kBottom = 36, kGap = 30;
const auto kFont = cv::FONT_HERSHEY_SIMPLEX;
const cv::Scalar kInk(40, 40, 40), kGrid(225, 225, 225), kGuide(120, 120, 120);

cv::Scalar bgr(const std::array<std::uint8_t, 3>& c) {
  return {double(c[2]), double(c[1]), double(c[0])};
}

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

// A "nice" tick step (1, 2 or 5 times a power of ten) giving about n ticks over span.
double niceStep(double span, int n) {
  const double raw = span / std::max(n, 1);
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    if (m * p >= raw) return m * p;
  }
  return 10.0 * p;
}

// Text whose right end is at x (tick labels hug their axis).
void putRight(cv::Mat& img, const std::string& text, int x, int y, double scale) {
  int base = 0;
  const cv::Size sz = cv::getTextSize(text, kFont, scale, 1, &base);
  cv::putText(img, text, {x - sz.width, y}, kFont, scale, kInk, 1, cv::LINE_AA);
}

// Text written bottom to top, centred on y, its top edge at x (a y-axis label). OpenCV has no rotated text:
// draw it on a patch and turn the patch.
void putVertical(cv::Mat& img, const std::string& text, int x, int y_centre, double scale) {
  if (text.empty()) return;
  int base = 0;
  const cv::Size sz = cv::getTextSize(text, kFont, scale, 1, &base);
  cv::Mat patch(sz.height + base + 4, sz.width + 4, CV_8UC3, cv::Scalar(255, 255, 255));
  cv::putText(patch, text, {2, sz.height + 2}, kFont, scale, kInk, 1, cv::LINE_AA);
  cv::Mat turned;
  cv::rotate(patch, turned, cv::ROTATE_90_COUNTERCLOCKWISE);
  const int y0 = std::clamp(y_centre - turned.rows / 2, 0, std::max(0, img.rows - turned.rows));
  const cv::Rect dst(x, y0, std::min(turned.cols, img.cols - x), std::min(turned.rows, img.rows - y0));
  turned(cv::Rect(0, 0, dst.width, dst.height)).copyTo(img(dst));
}

// A polyline drawn as dashes of about 6 px with 4 px gaps, measured along the line.
void dashedPolyline(cv::Mat& img, const std::vector<cv::Point>& pts, const cv::Scalar& colour) {
  double s = 0.0;
  for (std::size_t i = 1; i < pts.size(); ++i) {
    const cv::Point2d a(pts[i - 1]), b(pts[i]);
    const double len = std::hypot(b.x - a.x, b.y - a.y);
    const int pieces = std::max(1, static_cast<int>(std::ceil(len / 2.0)));
    for (int k = 0; k < pieces; ++k) {
      const cv::Point2d p = a + (b - a) * (double(k) / pieces), q = a + (b - a) * (double(k + 1) / pieces);
      if (std::fmod(s, 10.0) < 6.0) {
        cv::line(img, cv::Point(cvRound(p.x), cvRound(p.y)), cv::Point(cvRound(q.x), cvRound(q.y)), colour, 1,
                 cv::LINE_AA);
      }
      s += len / pieces;
    }
  }
}

std::vector<std::uint8_t> toRgb(const cv::Mat& img) {
  std::vector<std::uint8_t> rgb(static_cast<std::size_t>(img.cols) * static_cast<std::size_t>(img.rows) * 3);
  cv::Mat out(img.rows, img.cols, CV_8UC3, rgb.data());
  cv::cvtColor(img, out, cv::COLOR_BGR2RGB);
  return rgb;
}

// Where time falls across the plot: shared by every panel.
struct TimeAxis {
  double t0 = 0.0, t1 = 1.0, step = 1.0;
  int plot_w = 1;
  int x(double t) const { return kLeft + static_cast<int>(std::lround((t - t0) / (t1 - t0) * plot_w)); }
};

// One panel's rows and value range: y maps [lo, hi] onto the rows from y_bot up to y_top.
struct PanelFrame {
  int y_top = 0, y_bot = 0;
  double lo = 0.0, hi = 1.0;
  int y(double v) const {
    return y_bot - static_cast<int>(std::lround((std::clamp(v, lo, hi) - lo) / (hi - lo) * (y_bot - y_top)));
  }
};

PanelFrame panelFrame(const PlotPanel& panel, int y_top, int panel_height) {
  PanelFrame f;
  f.y_top = y_top;
  f.y_bot = f.y_top + panel_height;
  f.lo = panel.y_min;
  f.hi = panel.y_max;
  if (!(f.hi > f.lo)) {  // fit, symmetric about zero so signs read at a glance
    const double m = maxAbs(panel);
    f.hi = m > 0.0 ? 1.1 * m : 1.0;
    f.lo = -f.hi;
  }
  return f;
}

// Value grid lines with their ticks and labels, time grid lines; the time ticks and labels under the last
// panel only.
void drawGrid(cv::Mat& img, const TimeAxis& ta, const PanelFrame& f, bool last) {
  const int right = kLeft + ta.plot_w;
  const double v_step = niceStep(f.hi - f.lo, 6);
  for (double v = std::ceil(f.lo / v_step) * v_step; v <= f.hi + 1e-12; v += v_step) {
    const double vv = std::abs(v) < 1e-9 * v_step ? 0.0 : v;
    cv::line(img, {kLeft, f.y(vv)}, {right, f.y(vv)}, vv == 0.0 ? cv::Scalar(150, 150, 150) : kGrid, 1);
    cv::line(img, {kLeft - 4, f.y(vv)}, {kLeft, f.y(vv)}, kInk, 1);
    putRight(img, number(vv), kLeft - 6, f.y(vv) + 4, 0.38);
  }
  for (double tt = std::ceil(ta.t0 / ta.step) * ta.step; tt <= ta.t1 + 1e-12; tt += ta.step) {
    cv::line(img, {ta.x(tt), f.y_top}, {ta.x(tt), f.y_bot}, kGrid, 1);
    if (last) {
      cv::line(img, {ta.x(tt), f.y_bot}, {ta.x(tt), f.y_bot + 4}, kInk, 1);
      cv::putText(img, number(tt), {ta.x(tt) - 8, f.y_bot + 18}, kFont, 0.38, kInk, 1, cv::LINE_AA);
    }
  }
}

void drawGuides(cv::Mat& img, const TimeAxis& ta, const PanelFrame& f, const std::vector<PlotGuide>& guides) {
  const int right = kLeft + ta.plot_w;
  for (const auto& g : guides) {
    for (int x = kLeft; x < right; x += 8)
      cv::line(img, {x, f.y(g.y)}, {std::min(x + 4, right), f.y(g.y)}, kGuide, 1);
  }
}

constexpr double kMarkScale = 0.35;
constexpr int kMarkRow = 12;  // px between rows of event labels

int textWidth(const std::string& text, double scale) {
  int base = 0;
  return cv::getTextSize(text, kFont, scale, 1, &base).width;
}

// Marks: dotted vertical lines under the series.
void drawMarkLines(cv::Mat& img, const TimeAxis& ta, const PanelFrame& f,
                   const std::vector<PlotMark>& marks) {
  for (const auto& m : marks) {
    if (m.t_s < ta.t0 || m.t_s > ta.t1) continue;
    const int x = ta.x(m.t_s);
    for (int y = f.y_top; y < f.y_bot; y += 5)
      cv::line(img, {x, y}, {x, std::min(y + 2, f.y_bot)}, bgr(m.rgb), 1);
  }
}

// Their labels at the top in rows (layoutEventLabels; a third of the panel at most, so the data stays in
// view), over the series on a light backing so they read where a line passes.
void drawMarkLabels(cv::Mat& img, const TimeAxis& ta, const PanelFrame& f,
                    const std::vector<PlotMark>& marks) {
  std::vector<int> xs;
  for (const auto& m : marks) xs.push_back(m.t_s >= ta.t0 && m.t_s <= ta.t1 ? ta.x(m.t_s) : -1);
  const int max_rows = std::max(1, (f.y_bot - f.y_top) / 3 / kMarkRow);
  const auto measure = [](const std::string& text) { return textWidth(text, kMarkScale); };
  for (const auto& l : layoutEventLabels(marks, xs, measure, kLeft + 2, kLeft + ta.plot_w - 2, max_rows)) {
    const int base = f.y_top + 12 + kMarkRow * l.row;
    const cv::Rect box(l.x - 1, base - 10, l.width + 2, kMarkRow);
    cv::Mat area = img(box & cv::Rect(0, 0, img.cols, img.rows));
    cv::addWeighted(area, 0.15, cv::Mat(area.size(), area.type(), cv::Scalar(255, 255, 255)), 0.85, 0.0,
                    area);
    cv::putText(img, l.text, {l.x, base}, kFont, kMarkScale, bgr(l.rgb), 1, cv::LINE_AA);
  }
}

// A series as polylines, broken where a value is not finite.
void drawSeries(cv::Mat& img, const TimeAxis& ta, const PanelFrame& f, const PlotSeries& series,
                const std::vector<double>& t) {
  std::vector<cv::Point> run;
  const auto flush = [&] {
    if (run.size() > 1) {
      if (series.dashed) {
        dashedPolyline(img, run, bgr(series.rgb));
      } else {
        cv::polylines(img, run, false, bgr(series.rgb), 1, cv::LINE_AA);
      }
    }
    run.clear();
  };
  for (std::size_t i = 0; i < std::min(series.y.size(), t.size()); ++i) {
    if (!std::isfinite(series.y[i])) {
      flush();
      continue;
    }
    run.emplace_back(ta.x(t[i]), f.y(series.y[i]));
  }
  flush();
}

// A panel's legend right of its plot, an entry a label: a swatch of the line (dashed or solid) and the label,
// wrapped onto more lines where it is wider than the column (legendColumn).
constexpr double kLegendScale = 0.42;
constexpr int kLegendGap = 10, kLegendText = 26,
              kLegendMargin = 8;  // plot to swatch, swatch to text, to edge
constexpr int kLegendTop = 14, kLegendEntry = 18, kLegendWrap = 14;  // baselines: first, entry, wrapped line

struct LegendEntry {
  std::string label;
  cv::Scalar colour;
  bool dashed;
  int thickness;
};

std::vector<LegendEntry> legendEntries(const PlotPanel& panel) {
  std::vector<LegendEntry> out;
  for (const auto& s : panel.series) out.push_back({s.label, bgr(s.rgb), s.dashed, 2});
  for (const auto& g : panel.guides) {
    if (!g.label.empty()) out.push_back({g.label, kGuide, true, 1});
  }
  return out;
}

// The label as lines no wider than room: broken after ", " (the parts of a what-if label), a part wider than
// room broken where it must.
std::vector<std::string> wrapLabel(const std::string& label, int room) {
  std::vector<std::string> pieces;
  for (std::size_t at = 0; at < label.size();) {
    const std::size_t comma = label.find(", ", at);
    const std::size_t end = comma == std::string::npos ? label.size() : comma + 2;
    pieces.push_back(label.substr(at, end - at));
    at = end;
  }
  const auto fits = [&](const std::string& s) { return textWidth(s, kLegendScale) <= room; };
  std::vector<std::string> lines;
  std::string line;
  for (const auto& piece : pieces) {
    if (line.empty() || fits(line + piece)) {
      line += piece;
    } else {
      lines.push_back(line);
      line = piece;
    }
    while (!fits(line) && line.size() > 1) {  // a piece alone too wide: as many characters as fit
      std::size_t n = line.size() - 1;
      while (n > 1 && !fits(line.substr(0, n))) --n;
      lines.push_back(line.substr(0, n));
      line = line.substr(n);
    }
  }
  if (!line.empty() || lines.empty()) lines.push_back(line);
  for (auto& l : lines) {
    while (!l.empty() && l.back() == ' ') l.pop_back();
  }
  return lines;
}

// The legend column's width: the widest label on one line plus the swatch, at least kRight, at most a third
// of the image (the plot keeps two thirds; longer labels wrap).
int legendColumn(const std::vector<PlotPanel>& panels, int width) {
  int widest = 0;
  for (const auto& p : panels)
    for (const auto& e : legendEntries(p)) widest = std::max(widest, textWidth(e.label, kLegendScale));
  return std::clamp(widest + kLegendGap + kLegendText + kLegendMargin, kRight, std::max(kRight, width / 3));
}

int legendTextRoom(int column) {
  return column - kLegendGap - kLegendText - kLegendMargin;
}

// The rows a panel's legend takes from its frame's top to the last line's descenders.
int legendHeight(const PlotPanel& panel, int column) {
  int y = kLegendTop - kLegendEntry;
  for (const auto& e : legendEntries(panel)) {
    const int lines = static_cast<int>(wrapLabel(e.label, legendTextRoom(column)).size());
    y += kLegendEntry + kLegendWrap * (lines - 1);
  }
  return y + 6;
}

void drawLegend(cv::Mat& img, const PlotPanel& panel, int x0, int y_top, int column) {
  int ly = y_top + kLegendTop;
  for (const auto& e : legendEntries(panel)) {
    if (e.dashed) {
      for (int x = x0; x < x0 + 20; x += 8)
        cv::line(img, {x, ly - 4}, {std::min(x + 4, x0 + 20), ly - 4}, e.colour, e.thickness);
    } else {
      cv::line(img, {x0, ly - 4}, {x0 + 20, ly - 4}, e.colour, e.thickness);
    }
    for (const auto& line : wrapLabel(e.label, legendTextRoom(column))) {
      cv::putText(img, line, {x0 + kLegendText, ly}, kFont, kLegendScale, kInk, 1, cv::LINE_AA);
      ly += kLegendWrap;
    }
    ly += kLegendEntry - kLegendWrap;
  }
}

void drawPanel(cv::Mat& img, const TimeAxis& ta, const PlotPanel& panel, const PanelFrame& f,
               const std::vector<double>& t, bool last, int column) {
  drawGrid(img, ta, f, last);
  drawGuides(img, ta, f, panel.guides);
  drawMarkLines(img, ta, f, panel.marks);
  cv::rectangle(img, {kLeft, f.y_top}, {kLeft + ta.plot_w, f.y_bot}, kInk, 1);
  cv::putText(img, panel.title, {kLeft + 4, f.y_top - 6}, kFont, 0.45, kInk, 1, cv::LINE_AA);
  putVertical(img, panel.y_label, 2, (f.y_top + f.y_bot) / 2, 0.4);
  for (const auto& series : panel.series) drawSeries(img, ta, f, series, t);
  drawMarkLabels(img, ta, f, panel.marks);
  drawLegend(img, panel, kLeft + ta.plot_w + kLegendGap, f.y_top, column);
}

}  // namespace

void ValueRange::add(double v) {
  if (!std::isfinite(v)) return;
  lo = std::min(lo, v);
  hi = std::max(hi, v);
}

ValueRange valuesOf(const PlotPanel& p) {
  ValueRange r;
  for (const auto& s : p.series) {
    for (double v : s.y) r.add(v);
  }
  for (const auto& g : p.guides) r.add(g.y);
  return r;
}

double maxAbs(const PlotPanel& p) {
  double m = 0.0;
  for (const auto& s : p.series) {
    for (double v : s.y) {
      if (std::isfinite(v)) m = std::max(m, std::abs(v));
    }
  }
  return m;
}

void setPaddedRange(PlotPanel& p, ValueRange r, double min_span) {
  if (!(r.hi >= r.lo)) r = {0.0, 1.0};
  const double mid = 0.5 * (r.lo + r.hi), half = 0.5 * std::max(r.hi - r.lo, min_span);
  p.y_min = mid - 1.1 * half;
  p.y_max = mid + 1.1 * half;
}

int linePlotHeight(int n, int panel_height) {
  return kTop + n * panel_height + (n - 1) * kGap + kBottom;
}

namespace {

// A figure's title from x to the right edge: smaller type (down to 0.38) when the what-if makes it long, so
// the end of it (the overrides) is not cut off.
void putTitle(cv::Mat& img, const std::string& title, int x, int y, double scale) {
  int base = 0;
  const int room = img.cols - x - 8;
  const int w = cv::getTextSize(title, kFont, scale, 1, &base).width;
  if (w > room) scale = std::max(0.38, scale * room / w);
  cv::putText(img, title, {x, y}, kFont, scale, kInk, 1, cv::LINE_AA);
}

constexpr int kLabelPad = 3, kLabelSep = 4;  // line to its label; between two labels of a row
using Rgb8 = std::array<std::uint8_t, 3>;

// Marks sharing one label, in time order.
struct LabelGroup {
  std::vector<std::size_t> marks;
  std::string burst;
  Rgb8 rgb{};
};

EventLabel labelOf(const LabelGroup& g, const std::vector<PlotMark>& marks, const std::vector<int>& x_px,
                   const std::function<int(const std::string&)>& text_width, int left, int right) {
  EventLabel l;
  l.marks = g.marks;
  l.rgb = g.rgb;
  if (g.marks.size() == 1) {
    l.text = marks[g.marks.front()].label;
  } else {
    char span[32];
    std::snprintf(span, sizeof span, " (%.2g s)", marks[g.marks.back()].t_s - marks[g.marks.front()].t_s);
    l.text = std::to_string(g.marks.size()) + " " + (g.burst.empty() ? "events" : g.burst) + span;
    // The largest peak, when every mark has one in the same unit (a crowd of impacts and other events: none).
    double peak = -std::numeric_limits<double>::infinity();
    bool every = true;
    const std::string& unit = marks[g.marks.front()].peak_unit;
    for (std::size_t k : g.marks) {
      every = every && std::isfinite(marks[k].peak) && marks[k].peak_unit == unit;
      peak = std::max(peak, marks[k].peak);
    }
    if (every) {
      char up[48];
      std::snprintf(up, sizeof up, ", up to %.2f %s", peak, unit.c_str());
      l.text += up;
    }
  }
  l.width = text_width(l.text);
  l.x = x_px[g.marks.front()] + kLabelPad;
  if (l.x + l.width > right) l.x = std::max(left, x_px[g.marks.back()] - kLabelPad - l.width);
  return l;
}

// Labels of one burst and colour merged where each would run into the next's line (a burst of impacts).
std::vector<LabelGroup> burstGroups(const std::vector<PlotMark>& marks, const std::vector<std::size_t>& order,
                                    const std::vector<int>& x_px,
                                    const std::function<int(const std::string&)>& text_width) {
  std::vector<LabelGroup> groups;
  std::map<std::pair<std::string, Rgb8>, std::size_t> open;  // the last group of each burst and colour
  for (std::size_t k : order) {
    const PlotMark& m = marks[k];
    const auto key = std::make_pair(m.burst, m.rgb);
    const auto it = open.find(key);
    if (!m.burst.empty() && it != open.end()) {
      const std::size_t prev = groups[it->second].marks.back();
      if (x_px[k] < x_px[prev] + kLabelPad + text_width(marks[prev].label) + kLabelSep) {
        groups[it->second].marks.push_back(k);
        continue;
      }
    }
    groups.push_back({{k}, m.burst, m.rgb});
    if (!m.burst.empty()) open[key] = groups.size() - 1;
  }
  return groups;
}

// Rows by first fit in order of the left edges (as few as the overlaps need). Returns the position in by_x of
// the first label left without a row, or labels.size().
std::size_t assignRows(std::vector<EventLabel>& labels, const std::vector<std::size_t>& by_x, int max_rows) {
  std::vector<int> row_end;
  for (std::size_t i = 0; i < by_x.size(); ++i) {
    auto& l = labels[by_x[i]];
    const auto free =
        std::find_if(row_end.begin(), row_end.end(), [&](int end) { return end + kLabelSep <= l.x; });
    if (free != row_end.end()) {
      l.row = static_cast<int>(free - row_end.begin());
      *free = l.x + l.width;
    } else if (static_cast<int>(row_end.size()) < max_rows) {
      l.row = static_cast<int>(row_end.size());
      row_end.push_back(l.x + l.width);
    } else {
      return i;
    }
  }
  return labels.size();
}

// The groups at positions [first, last] of by_x as one: their common burst and colour, else "events" in ink.
LabelGroup mergeGroups(const std::vector<LabelGroup>& groups, const std::vector<std::size_t>& by_x,
                       std::size_t first, std::size_t last, const std::vector<PlotMark>& marks) {
  LabelGroup crowd = groups[by_x[first]];
  crowd.marks.clear();
  for (std::size_t i = first; i <= last; ++i) {
    const LabelGroup& g = groups[by_x[i]];
    crowd.marks.insert(crowd.marks.end(), g.marks.begin(), g.marks.end());
    if (g.burst != crowd.burst) crowd.burst.clear();
    if (g.rgb != crowd.rgb) crowd.rgb = {40, 40, 40};
  }
  std::stable_sort(crowd.marks.begin(), crowd.marks.end(),
                   [&](std::size_t a, std::size_t b) { return marks[a].t_s < marks[b].t_s; });
  return crowd;
}

}  // namespace

std::vector<EventLabel> layoutEventLabels(const std::vector<PlotMark>& marks, const std::vector<int>& x_px,
                                          const std::function<int(const std::string&)>& text_width, int left,
                                          int right, int max_rows) {
  std::vector<std::size_t> order;
  for (std::size_t k = 0; k < marks.size() && k < x_px.size(); ++k) {
    if (!marks[k].label.empty() && x_px[k] >= left && x_px[k] <= right) order.push_back(k);
  }
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return marks[a].t_s < marks[b].t_s; });
  std::vector<LabelGroup> groups = burstGroups(marks, order, x_px, text_width);
  for (;;) {
    std::vector<EventLabel> labels;
    for (const auto& g : groups) labels.push_back(labelOf(g, marks, x_px, text_width, left, right));
    std::vector<std::size_t> by_x(labels.size());
    for (std::size_t i = 0; i < by_x.size(); ++i) by_x[i] = i;
    std::stable_sort(by_x.begin(), by_x.end(),
                     [&](std::size_t a, std::size_t b) { return labels[a].x < labels[b].x; });
    const std::size_t stuck = assignRows(labels, by_x, std::max(1, max_rows));
    if (stuck == labels.size()) return labels;
    // Out of rows: the crowd the stuck label is in (a run of overlapping boxes, two or more) becomes one
    // label.
    std::size_t first = 0, last = stuck;
    int reach = std::numeric_limits<int>::min();
    for (std::size_t i = 0; i <= stuck; ++i) {
      const EventLabel& l = labels[by_x[i]];
      if (l.x >= reach + kLabelSep) first = i;
      reach = std::max(reach, l.x + l.width);
    }
    while (last + 1 < by_x.size() && labels[by_x[last + 1]].x < reach + kLabelSep)
      reach = std::max(reach, labels[by_x[last + 1]].x + labels[by_x[last + 1]].width), ++last;
    std::vector<LabelGroup> next{mergeGroups(groups, by_x, first, last, marks)};
    for (std::size_t i = 0; i < by_x.size(); ++i) {
      if (i < first || i > last) next.push_back(groups[by_x[i]]);
    }
    std::stable_sort(next.begin(), next.end(), [&](const LabelGroup& a, const LabelGroup& b) {
      return marks[a.marks.front()].t_s < marks[b.marks.front()].t_s;
    });
    groups = std::move(next);
  }
}

std::vector<int> linePlotPanelHeights(const std::vector<PlotPanel>& panels, int width, int panel_height) {
  const int column = legendColumn(panels, width);
  std::vector<int> heights;
  for (const auto& p : panels) heights.push_back(std::max(panel_height, legendHeight(p, column) + 4));
  return heights;
}

std::vector<std::uint8_t> renderLinePlot(const std::string& title, const std::vector<double>& t,
                                         const std::vector<PlotPanel>& panels, int width, int panel_height) {
  const int n = static_cast<int>(panels.size());
  const int column = legendColumn(panels, width);
  const std::vector<int> heights = linePlotPanelHeights(panels, width, panel_height);
  int height = kTop + kBottom + (n - 1) * kGap;
  for (int h : heights) height += h;
  cv::Mat img(height, width, CV_8UC3, cv::Scalar(255, 255, 255));
  putTitle(img, title, kLeft, 22, 0.6);
  TimeAxis ta;
  ta.t0 = t.empty() ? 0.0 : t.front();
  ta.t1 = t.empty() ? 1.0 : std::max(t.back(), ta.t0 + 1e-9);
  ta.plot_w = width - kLeft - column;
  ta.step = niceStep(ta.t1 - ta.t0, 10);
  for (int p = 0, y_top = kTop; p < n; ++p) {
    const PlotPanel& panel = panels[static_cast<std::size_t>(p)];
    const int h = heights[static_cast<std::size_t>(p)];
    drawPanel(img, ta, panel, panelFrame(panel, y_top, h), t, p == n - 1, column);
    y_top += h + kGap;
  }
  cv::putText(img, "t [s]", {kLeft + ta.plot_w + 26, height - kBottom + 18}, kFont, 0.45, kInk, 1,
              cv::LINE_AA);
  return toRgb(img);
}

namespace {

// Right of a colour bar: its tick labels (the overlays' session labels), then its label written upwards at
// label_x; the swatches under it. As wide as the widest of them needs (at least 190 px), so none is cut.
int barColumn(const ColourBar& bar, int& label_x) {
  int tick_w = 0, swatch_w = 0;
  for (const auto& tick : bar.ticks) tick_w = std::max(tick_w, textWidth(tick.second, 0.4));
  for (const auto& swatch : bar.swatches) swatch_w = std::max(swatch_w, textWidth(swatch.second, 0.4));
  label_x = std::max(80, tick_w + 16);  // from the bar's right edge
  return std::max({190, tick_w + 8 + 12, label_x + (bar.label.empty() ? 0 : 24), swatch_w + 8});
}

}  // namespace

std::vector<std::uint8_t> renderImagePlot(const std::string& title, const std::vector<std::uint8_t>& rgb,
                                          int w, int h, int scale, double x_min, double x_max, double y_min,
                                          double y_max, const std::string& x_label,
                                          const std::string& y_label, const ColourBar& bar, int& out_width,
                                          int& out_height) {
  constexpr int kImgTop = 44, kImgLeft = 78, kImgBottom = 52, kBarGap = 24, kBarW = 22;
  const int iw = w * scale, ih = h * scale;
  int label_x = 0;
  const int bar_right = barColumn(bar, label_x);
  out_width = kImgLeft + iw + kBarGap + kBarW + bar_right;
  // Room for every swatch of the legend, 16 px each: below the axis labels under a ramp, else from the top.
  const int n_swatches = static_cast<int>(bar.swatches.size());
  out_height = bar.ramp.empty() ? kImgTop + std::max(ih + kImgBottom, 12 + 16 * n_swatches)
                                : kImgTop + ih + std::max(kImgBottom, 30 + 16 * n_swatches);
  cv::Mat img(out_height, out_width, CV_8UC3, cv::Scalar(255, 255, 255));
  putTitle(img, title, kImgLeft, 24, 0.55);

  // The data, nearest-neighbour enlarged so each cell stays a crisp square.
  cv::Mat src(h, w, CV_8UC3, const_cast<std::uint8_t*>(rgb.data()));
  cv::Mat src_bgr, big;
  cv::cvtColor(src, src_bgr, cv::COLOR_RGB2BGR);
  cv::resize(src_bgr, big, {iw, ih}, 0, 0, cv::INTER_NEAREST);
  big.copyTo(img(cv::Rect(kImgLeft, kImgTop, iw, ih)));
  cv::rectangle(img, {kImgLeft - 1, kImgTop - 1}, {kImgLeft + iw, kImgTop + ih}, kInk, 1);

  // Axes: ticks outside the image, labels in data units.
  const auto xOf = [&](double x) {
    return kImgLeft + static_cast<int>(std::lround((x - x_min) / (x_max - x_min) * iw));
  };
  const auto yOf = [&](double y) {
    return kImgTop + ih - static_cast<int>(std::lround((y - y_min) / (y_max - y_min) * ih));
  };
  const double xs = niceStep(x_max - x_min, 8), ys = niceStep(y_max - y_min, 8);
  for (double x = std::ceil(x_min / xs) * xs; x <= x_max + 1e-9 * xs; x += xs) {
    const double xx = std::abs(x) < 1e-9 * xs ? 0.0 : x;
    cv::line(img, {xOf(xx), kImgTop + ih}, {xOf(xx), kImgTop + ih + 5}, kInk, 1);
    int base = 0;
    const int tw = cv::getTextSize(number(xx), kFont, 0.4, 1, &base).width;
    cv::putText(img, number(xx), {xOf(xx) - tw / 2, kImgTop + ih + 20}, kFont, 0.4, kInk, 1, cv::LINE_AA);
  }
  for (double y = std::ceil(y_min / ys) * ys; y <= y_max + 1e-9 * ys; y += ys) {
    const double yy = std::abs(y) < 1e-9 * ys ? 0.0 : y;
    cv::line(img, {kImgLeft - 6, yOf(yy)}, {kImgLeft - 1, yOf(yy)}, kInk, 1);
    putRight(img, number(yy), kImgLeft - 8, yOf(yy) + 4, 0.4);
  }
  int base = 0;
  const int xlw = cv::getTextSize(x_label, kFont, 0.45, 1, &base).width;
  cv::putText(img, x_label, {kImgLeft + iw / 2 - xlw / 2, kImgTop + ih + 42}, kFont, 0.45, kInk, 1,
              cv::LINE_AA);
  putVertical(img, y_label, 4, kImgTop + ih / 2, 0.45);

  // Colour bar: the ramp bottom to top, ticks on its right, then its label and the swatches.
  const int bx = kImgLeft + iw + kBarGap;
  const int nr = static_cast<int>(bar.ramp.size());
  for (int row = 0; row < ih && nr > 0; ++row) {
    const int k = std::min(nr - 1, (ih - 1 - row) * nr / ih);
    cv::line(img, {bx, kImgTop + row}, {bx + kBarW - 1, kImgTop + row},
             bgr(bar.ramp[static_cast<std::size_t>(k)]), 1);
  }
  if (nr > 0) cv::rectangle(img, {bx - 1, kImgTop - 1}, {bx + kBarW, kImgTop + ih}, kInk, 1);
  for (const auto& [fraction, text] : bar.ticks) {
    const int y = kImgTop + ih - static_cast<int>(std::lround(std::clamp(fraction, 0.0, 1.0) * ih));
    cv::line(img, {bx + kBarW, y}, {bx + kBarW + 5, y}, kInk, 1);
    cv::putText(img, text, {bx + kBarW + 8, y + 4}, kFont, 0.4, kInk, 1, cv::LINE_AA);
  }
  putVertical(img, bar.label, bx + kBarW + label_x, kImgTop + ih / 2, 0.45);
  int sy = nr > 0 ? kImgTop + ih + 22 : kImgTop + 10;
  for (const auto& [colour, text] : bar.swatches) {
    cv::rectangle(img, {bx, sy - 10}, {bx + 12, sy}, bgr(colour), cv::FILLED);
    cv::rectangle(img, {bx, sy - 10}, {bx + 12, sy}, kInk, 1);
    cv::putText(img, text, {bx + 18, sy}, kFont, 0.4, kInk, 1, cv::LINE_AA);
    sy += 16;
  }
  return toRgb(img);
}

}  // namespace pav::trainer
