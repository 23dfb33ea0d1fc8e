// Line plots of time series (the experiments' and the flights' forces and controls) and image plots (heat
// maps, trajectories, camera views) framed as figures. Drawn with OpenCV's imgproc, only inside
// line_plot.cpp; the caller writes the pixels (writeRgbPng, heatmap.hpp).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <vector>

namespace pav::trainer {

struct PlotSeries {
  std::string label;
  std::vector<double> y;  // one per time sample; non-finite values break the line
  std::array<std::uint8_t, 3> rgb{0, 0, 0};
  bool dashed = false;  // e.g. the pilot's command beside the assist's
};

/// A dashed horizontal line; a labelled one also gets a legend entry.
struct PlotGuide {
  double y = 0.0;
  std::string label;  // empty: no legend entry (the second line of a +- pair)
};

/// A vertical line at time t across a panel (an event, an impact); a labelled one has its label at the top.
struct PlotMark {
  double t_s = 0.0;
  std::string label;
  std::array<std::uint8_t, 3> rgb{120, 120, 120};
  // What a burst of these is counted as ("impacts"): labels of one burst and colour that would collide are
  // merged into one, "4 impacts (0.4 s)". Empty: merged only when the rows at the top run out.
  std::string burst{};
  // A value a merged label names the largest of, with its unit: "4 impacts (0.4 s), up to 2.69 m/s".
  double peak = std::numeric_limits<double>::quiet_NaN();
  std::string peak_unit{};
};

/// A label of layoutEventLabels: its text and colour, left edge and width [px], row (0: the top one) and the
/// marks it stands for (indices into the marks given).
struct EventLabel {
  std::string text;
  std::array<std::uint8_t, 3> rgb{};
  int x = 0, width = 0, row = 0;
  std::vector<std::size_t> marks;
};

/// Where the labels of a panel's marks go so that no two overlap (a gap of at least 4 px between two labels
/// of a row): each right of its line (left of it where it would pass `right`), in the first row where it
/// fits, rows 0 .. max_rows - 1. Labels of one burst and colour that would collide are first merged ("N
/// <burst> (T s)"); where the rows still run out, the crowd of colliding labels becomes one ("N events (T
/// s)"). Every labelled mark whose line x_px[k] is within [left, right] is in exactly one label; the others
/// in none. text_width gives a text's width in pixels.
std::vector<EventLabel> layoutEventLabels(const std::vector<PlotMark>& marks, const std::vector<int>& x_px,
                                          const std::function<int(const std::string&)>& text_width, int left,
                                          int right, int max_rows);

struct PlotPanel {
  std::string title;
  std::vector<PlotSeries> series;
  double y_min = 0.0, y_max = 0.0;  // equal: fitted to the data (symmetric about 0)
  std::vector<PlotGuide> guides;    // dashed horizontal lines (the dead-band, F_max, r_soi)
  std::string y_label;              // the y axis' quantity and unit, written up the left edge
  std::vector<PlotMark> marks{};    // vertical lines (events, impacts), drawn under the series
};

/// The smallest interval holding every finite value added; lo > hi while it holds none.
struct ValueRange {
  double lo = std::numeric_limits<double>::infinity(), hi = -std::numeric_limits<double>::infinity();
  void add(double v);
};

/// Every finite value of the panel's series and guides.
ValueRange valuesOf(const PlotPanel& panel);
/// The largest finite |value| of the panel's series (0 when it has none).
double maxAbs(const PlotPanel& panel);
/// The panel's y range: r padded by a tenth of its span on both sides (the span at least min_span; [0, 1]
/// when r is empty), so no line hides under the frame.
void setPaddedRange(PlotPanel& panel, ValueRange r, double min_span);

/// An RGB8 image (row-major, top row first) of the panels stacked over a shared time axis ("t [s]"), width
/// pixels wide, each panel's legend right of it. Layout: each panel is a frame of panel_height + 1 rows (more
/// where its legend needs more: linePlotPanelHeights) whose top and bottom borders span the plot width; y
/// maps linearly from [y_min, y_max] onto the rows from the bottom border to the top border. The legend
/// column is as wide as its longest label (at least 190 px; at most about a third of the width, longer labels
/// wrapped after a comma), the plot the rest; no label is cut.
std::vector<std::uint8_t> renderLinePlot(const std::string& title, const std::vector<double>& t_s,
                                         const std::vector<PlotPanel>& panels, int width, int panel_height);

/// The height in pixels of renderLinePlot's image for this many panels, when every legend fits its panel.
int linePlotHeight(int n_panels, int panel_height);
/// Each panel's frame height in renderLinePlot's image: panel_height, or what its legend needs.
std::vector<int> linePlotPanelHeights(const std::vector<PlotPanel>& panels, int width, int panel_height);

/// A colour scale beside an image plot: ramp bottom (low) to top (high), ticks at fractions of its height.
struct ColourBar {
  std::string label;
  std::vector<std::array<std::uint8_t, 3>> ramp;
  std::vector<std::pair<double, std::string>> ticks;                          // (fraction in [0, 1], text)
  std::vector<std::pair<std::array<std::uint8_t, 3>, std::string>> swatches;  // extra legend entries
};

/// An image (RGB8, w x h, row 0 at the top) drawn scale times larger inside axes spanning
/// [x_min, x_max] x [y_min, y_max] (y up), with a title, axis labels and a colour bar (without a ramp: the
/// swatches alone, from the top beside the image). The column right of the bar is as wide as its longest
/// tick or swatch label needs (at least 190 px).
std::vector<std::uint8_t> renderImagePlot(const std::string& title, const std::vector<std::uint8_t>& rgb,
                                          int w, int h, int scale, double x_min, double x_max, double y_min,
                                          double y_max, const std::string& x_label,
                                          const std::string& y_label, const ColourBar& bar, int& out_width,
                                          int& out_height);

}  // namespace pav::trainer
