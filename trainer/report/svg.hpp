// Charts as inline SVG text for the HTML report (`pavtrainer report`, docs/report.md): line charts over time,
// category charts with error bars, an event timeline. Pure: strings in, a string out, no I/O. Every chart has
// a title, axes with units and a legend; every series is one element carrying data-series="LABEL" (a browser
// test counts them), inside an <svg class="chart" data-chart="ID">.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "trainer/render/charts/colour_map.hpp"

namespace pav::report {

using Rgb = std::array<std::uint8_t, 3>;

/// Text safe inside HTML/SVG text and attribute values: & < > " ' as references; NUL and the other C0
/// controls but tab and newline, DEL and C1 controls as their visible Control Pictures (U+2400...) or U+FFFD;
/// bytes that are not UTF-8 as U+FFFD; a text holding bidi embeddings, overrides or isolates (U+202A-E,
/// U+2066-9) closed and wrapped in an isolate (FSI ... PDI), so it cannot turn the page's text around it.
std::string esc(std::string_view text);
/// "#rrggbb".
std::string hex(const Rgb& c);
/// A number for labels and tables: %.4g, "" for non-finite.
std::string num(double v);

/// About target evenly spaced round values (1, 2, 5 x 10^k) covering [lo, hi].
std::vector<double> niceTicks(double lo, double hi, int target);

struct LineSeries {
  std::string label;
  std::vector<double> x, y;  // the same length; a non-finite y breaks the line
  Rgb rgb{0, 0, 0};
  bool dashed = false;
};

/// A dashed horizontal line; a labelled one gets a legend entry.
struct HGuide {
  double y = 0.0;
  std::string label;
};

/// A vertical line at x (an event on the time axis), drawn thin and dotted, without a legend entry of its own
/// (the chart's marker_legend names them all).
struct VMarker {
  double x = 0.0;
  std::string label;  // the tooltip
};

struct LineChart {
  std::string id, title, x_label, y_label;
  std::vector<LineSeries> series;
  std::vector<HGuide> guides;
  std::vector<VMarker> markers;
  std::string marker_legend;        // the legend entry of the markers ("" with none)
  double x_min = 0.0, x_max = 0.0;  // equal: the data's extent
  double y_min = 0.0, y_max = 0.0;  // equal: the data's extent, padded; values outside are clipped
};

/// The chart as an <svg> element, width x height px.
std::string lineChartSvg(const LineChart& chart, int width, int height);

/// A value with its interval (mean and 95 % CI): an error bar.
struct ErrorPoint {
  std::string category;
  double value = 0.0, lo = 0.0, hi = 0.0;  // lo = hi = value: no interval (n < 2)
  std::string note;                        // shown beside it ("n = 4")
};

struct ErrorSeries {
  std::string label;
  Rgb rgb{0, 0, 0};
  std::vector<ErrorPoint> points;  // categories not in chart.categories are not drawn
};

/// Categories along x, one marker with its error bar per series and category (series side by side).
/// A category label in lines of at most max_chars, broken after '-', '_' or ' ' (a longer word in pieces):
/// every character kept, in order.
std::vector<std::string> wrapLabel(const std::string& text, std::size_t max_chars);

struct ErrorBarChart {
  std::string id, title, x_label, y_label;
  std::vector<std::string> categories;
  std::vector<ErrorSeries> series;
  bool from_zero = true;  // the y axis includes 0
};

std::string errorBarChartSvg(const ErrorBarChart& chart, int width, int height);

/// Events on a time axis: one row per type, a mark at each event (its detail as the tooltip).
struct TimelineEvent {
  double t_s = 0.0;
  std::string detail;
};
struct TimelineRow {
  std::string type;
  Rgb rgb{0, 0, 0};
  std::vector<TimelineEvent> events;
};
std::string timelineSvg(const std::string& id, const std::string& title, const std::vector<TimelineRow>& rows,
                        double t_min, double t_max, int width);

// Building blocks of the charts (the report's maps use them too).

/// A legend entry: a line (solid, dashed, dotted), a round marker or a filled box, and its label.
struct LegendEntry {
  std::string label;
  Rgb rgb{0, 0, 0};
  enum Kind { kLine, kDashed, kDotted, kMarker, kBox } kind = kLine;
};
/// The entries flowed in rows from y_top across width; appends the SVG to out (when not null) and returns the
/// rows' height in px.
int layoutLegend(const std::vector<LegendEntry>& entries, int width, std::string* out, int y_top);

/// A plot area in px and the data range it shows.
struct Frame {
  double x0, x1, y0, y1;
  double lo_x, hi_x, lo_y, hi_y;
  double sx(double v) const { return x0 + (v - lo_x) / (hi_x - lo_x) * (x1 - x0); }
  double sy(double v) const { return y1 - (v - lo_y) / (hi_y - lo_y) * (y1 - y0); }
};
/// The frame, grid lines, tick labels and axis labels.
std::string axes(const Frame& f, const std::string& x_label, const std::string& y_label, bool x_ticks,
                 bool y_ticks = true);
/// "<svg class="chart" data-chart=ID ...>" with the title; the caller closes it.
std::string open(const std::string& id, const std::string& title, int width, int height);
/// Margins of every chart: left (y labels), right, title band, bottom (x labels).
inline constexpr int kLeft = 70, kRight = 16, kTitle = 26, kBottom = 44;

/// A qualitative palette for series and rows (tab10).
Rgb paletteColour(std::size_t i);
/// Time along viridis, f in [0, 1]: the figures' one colour map (trainer/render/charts/colour_map.hpp).
using trainer::viridis;

}  // namespace pav::report
