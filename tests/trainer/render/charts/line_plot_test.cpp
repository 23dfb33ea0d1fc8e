// renderLinePlot's legend and renderImagePlot's colour-bar labels against the pixels (a label's ink is all
// inside the image, every entry drawn), and layoutEventLabels against brute-force overlap checks over random
// bursts of events.
#include "trainer/render/charts/line_plot.hpp"

#include <algorithm>
#include <array>
#include <catch2/catch.hpp>
#include <cmath>
#include <random>
#include <string>
#include <vector>

namespace {

using pav::trainer::EventLabel;
using pav::trainer::PlotMark;

// The legend's text ink: anti-aliased dark grey on white (channels equal within a little, darker than 200),
// not a swatch's colour.
struct Pixels {
  std::vector<std::uint8_t> rgb;
  int width = 0, height = 0;
  bool ink(int x, int y) const {
    const auto i =
        3 * (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x));
    const int r = rgb[i], g = rgb[i + 1], b = rgb[i + 2];
    return std::max({r, g, b}) - std::min({r, g, b}) < 20 && r + g + b < 3 * 200;
  }
  bool frame(int x, int y) const {
    const auto i =
        3 * (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x));
    return rgb[i] == 40 && rgb[i + 1] == 40 && rgb[i + 2] == 40;
  }
};

Pixels plotOf(const std::vector<std::string>& labels, int width, int panel_h) {
  const std::vector<double> t{0.0, 1.0, 2.0};
  pav::trainer::PlotPanel panel{"a panel", {}, -1.0, 1.0, {}, "y [m]"};
  for (const auto& l : labels) panel.series.push_back({l, {0.1, 0.2, 0.3}, {31, 119, 180}});
  Pixels p;
  p.rgb = pav::trainer::renderLinePlot("legend test", t, {panel}, width, panel_h);
  p.width = width;
  p.height = static_cast<int>(p.rgb.size() / (3 * static_cast<std::size_t>(width)));
  return p;
}

// The panel's frame: its top border is the first row with a run of frame ink over half the width.
struct Box {
  int left = 0, right = 0, top = 0, bottom = 0;
};
Box frameOf(const Pixels& p) {
  Box b{};
  std::vector<int> rows;
  for (int y = 0; y < p.height; ++y) {
    int run = 0, best = 0, end = 0;
    for (int x = 0; x < p.width; ++x) {
      run = p.frame(x, y) ? run + 1 : 0;
      if (run > best) best = run, end = x;
    }
    if (2 * best > p.width) {
      rows.push_back(y);
      b.left = end - best + 1;
      b.right = end;
    }
  }
  REQUIRE(rows.size() >= 2);
  b.top = rows.front();
  b.bottom = rows.back();
  return b;
}

// Rightmost column with ink right of the frame between rows y0 and y1 (-1: none).
int rightmostInk(const Pixels& p, int x0, int y0, int y1) {
  int last = -1;
  for (int y = std::max(0, y0); y < std::min(p.height, y1); ++y)
    for (int x = x0; x < p.width; ++x)
      if (p.ink(x, y)) last = std::max(last, x);
  return last;
}

// Lines of text right of x0 between rows y0 and y1: runs of rows holding ink, parted by blank rows.
int textLines(const Pixels& p, int x0, int y0, int y1) {
  int lines = 0;
  bool in = false;
  for (int y = y0; y < y1; ++y) {
    bool any = false;
    for (int x = x0; x < p.width && !any; ++x) any = p.ink(x, y);
    if (any && !in) ++lines;
    in = any;
  }
  return lines;
}

}  // namespace

TEST_CASE("the overlay's legend fits a two-axis label: its ink ends inside the image", "[unit]") {
  const Pixels p = plotOf({"field.mu=1, assist.mode=paper", "field.mu=10, assist.mode=improved"}, 1300, 150);
  const Box f = frameOf(p);
  const int last = rightmostInk(p, f.right + 2, f.top, f.bottom);
  CAPTURE(f.right, last, p.width);
  REQUIRE(last > f.right + 100);                 // the labels are drawn
  REQUIRE(last < p.width - 4);                   // and end before the edge: not cut
  REQUIRE(p.width - f.right < p.width / 3 + 2);  // the plot keeps two thirds of the width
  // One line each: as many text lines as entries.
  CHECK(textLines(p, f.right + 2, f.top, f.bottom) == 2);
}

TEST_CASE("a label longer than a third of the image wraps, still inside the image", "[unit]") {
  const std::string longest =
      "field.mu=10, assist.mode=improved, assist.authority=0.8, participant=P-0123-long-name, +3 more";
  const Pixels p = plotOf({longest, "field.mu=1, assist.mode=paper"}, 1100, 140);
  const Box f = frameOf(p);
  const int last = rightmostInk(p, f.right + 2, f.top, f.bottom);
  CAPTURE(f.right, last, p.width);
  REQUIRE(last < p.width - 4);
  CHECK(textLines(p, f.right + 2, f.top, f.bottom) >= 3);  // the long one on two lines or more
}

TEST_CASE("thirty runs: the panel grows so every legend entry is inside it", "[unit]") {
  std::vector<std::string> labels;
  for (int k = 0; k < 30; ++k) labels.push_back("field.mu=" + std::to_string(k) + ", assist.mode=improved");
  const Pixels p = plotOf(labels, 1300, 150);
  const Box f = frameOf(p);
  CHECK(textLines(p, f.right + 2, f.top, f.bottom) == 30);
  CHECK(rightmostInk(p, f.right + 2, f.top, f.bottom) < p.width - 4);
  CHECK(p.height == f.bottom - f.top + pav::trainer::linePlotHeight(1, 0));
}

TEST_CASE("an image plot's colour bar labels (the overlays' session labels) end inside the image", "[unit]") {
  const std::vector<std::uint8_t> rgb(static_cast<std::size_t>(40 * 30 * 3), 200);
  pav::trainer::ColourBar bar;
  bar.ramp = {{31, 119, 180}, {214, 39, 40}};
  bar.ticks = {{0.25, "field.mu=10, assist.mode=improved, seed=23"}, {0.75, "field.mu=1, assist.mode=paper"}};
  bar.swatches = {{{0, 0, 0}, "obstacle (moving ones: at t = 0)"}};
  int w = 0, h = 0;
  const auto img =
      pav::trainer::renderImagePlot("bar test", rgb, 40, 30, 10, 0, 1, 0, 1, "x [m]", "y [m]", bar, w, h);
  Pixels p{img, w, h};
  // The bar's right edge: 78 + 400 + 24 + 22 (renderImagePlot's layout).
  const int last = rightmostInk(p, 78 + 400 + 24 + 22 + 2, 0, h);
  CAPTURE(w, last);
  REQUIRE(last > 78 + 400 + 24 + 22 + 150);
  REQUIRE(last < w - 4);
}

namespace {

// A fake font: 6 px a character.
int width6(const std::string& s) {
  return 6 * static_cast<int>(s.size());
}

// Checks every rule of layoutEventLabels by brute force.
void requireSound(const std::vector<PlotMark>& marks, const std::vector<int>& xs, int left, int right,
                  int max_rows, const std::vector<EventLabel>& labels) {
  std::vector<int> uses(marks.size(), 0);
  for (const auto& l : labels) {
    CAPTURE(l.text, l.x, l.width, l.row);
    REQUIRE_FALSE(l.marks.empty());
    REQUIRE(l.row >= 0);
    REQUIRE(l.row < max_rows);
    REQUIRE(l.width == width6(l.text));
    REQUIRE(l.x >= left);
    REQUIRE(l.x + l.width <= right);
    for (std::size_t k : l.marks) ++uses.at(k);
    if (l.marks.size() == 1) {
      REQUIRE(l.text == marks[l.marks.front()].label);
    } else {
      REQUIRE(l.text.rfind(std::to_string(l.marks.size()) + " ", 0) == 0);
    }
    // Beside its lines: right of the first or left of the last.
    int lo = right, hi = left;
    for (std::size_t k : l.marks) lo = std::min(lo, xs[k]), hi = std::max(hi, xs[k]);
    REQUIRE((l.x == lo + 3 || l.x + l.width == hi - 3 || l.x == left));
  }
  for (std::size_t k = 0; k < marks.size(); ++k) {
    const bool shown = !marks[k].label.empty() && xs[k] >= left && xs[k] <= right;
    CAPTURE(k, xs[k], marks[k].label);
    REQUIRE(uses[k] == (shown ? 1 : 0));
  }
  for (std::size_t a = 0; a < labels.size(); ++a)
    for (std::size_t b = a + 1; b < labels.size(); ++b) {
      if (labels[a].row != labels[b].row) continue;
      const bool apart = labels[a].x + labels[a].width + 4 <= labels[b].x ||
                         labels[b].x + labels[b].width + 4 <= labels[a].x;
      CAPTURE(labels[a].text, labels[a].x, labels[b].text, labels[b].x, labels[a].row);
      REQUIRE(apart);
    }
}

}  // namespace

TEST_CASE("four impacts of one run within 0.4 s share one label, the other events keep theirs", "[unit]") {
  const double px_per_s = 33.0;
  const std::array<std::uint8_t, 3> red{214, 39, 40};
  std::vector<PlotMark> marks{{3.0, "soi_enter", {44, 160, 44}, "soi_enter"},
                              {19.0, "impact 0.10 m/s", red, "impacts", 0.10, "m/s"},
                              {19.1, "impact 0.25 m/s", red, "impacts", 0.25, "m/s"},
                              {19.3, "impact 0.00 m/s", red, "impacts", 0.0, "m/s"},
                              {19.4, "impact 0.00 m/s", red, "impacts", 0.0, "m/s"},
                              {19.2, "soi_exit", {31, 119, 180}, "soi_exit"}};
  std::vector<int> xs;
  for (const auto& m : marks) xs.push_back(84 + static_cast<int>(std::lround(m.t_s * px_per_s)));
  const auto labels = pav::trainer::layoutEventLabels(marks, xs, width6, 86, 84 + 1000, 4);
  requireSound(marks, xs, 86, 1084, 4, labels);
  REQUIRE(labels.size() == 3);
  std::vector<std::string> texts;
  for (const auto& l : labels) texts.push_back(l.text);
  CHECK(std::find(texts.begin(), texts.end(), "4 impacts (0.4 s), up to 0.25 m/s") != texts.end());
  CHECK(std::find(texts.begin(), texts.end(), "soi_exit") != texts.end());
}

TEST_CASE("random bursts of events: no two labels overlap, every event is labelled once", "[unit]") {
  std::mt19937 gen(20261222);  // raw draws only: the same on every standard library
  const std::array<std::array<std::uint8_t, 3>, 3> colours{{{214, 39, 40}, {31, 119, 180}, {44, 160, 44}}};
  const std::array<const char*, 4> kinds{"impacts", "ground contacts", "soi_enter", ""};
  for (int trial = 0; trial < 400; ++trial) {
    const int n = 1 + static_cast<int>(gen() % 40);
    const int left = 86, right = 86 + 200 + static_cast<int>(gen() % 1000);
    const int max_rows = 1 + static_cast<int>(gen() % 5);
    std::vector<PlotMark> marks;
    std::vector<int> xs;
    double t = 0.0;
    for (int k = 0; k < n; ++k) {
      // Mostly bursts (a few ms to 0.2 s apart), sometimes a pause of seconds.
      t += gen() % 5 == 0 ? 0.5 + static_cast<int>(gen() % 1000) / 100.0
                          : static_cast<int>(gen() % 200) / 1000.0;
      const std::size_t kind = gen() % kinds.size();
      std::string label = gen() % 7 == 0 ? ""
                                         : std::string(kind == 3 ? "mode_switch" : kinds[kind]).substr(0, 6) +
                                               " " + std::to_string(gen() % 100) + " m/s";
      const auto colour = colours[gen() % colours.size()];
      const double peak = gen() % 2 == 0 ? static_cast<int>(gen() % 300) / 100.0 : std::nan("");
      marks.push_back({t, label, colour, kinds[kind], peak, "m/s"});
      xs.push_back(left - 10 + static_cast<int>(std::lround(t * 40.0)));  // some before left, some past right
    }
    CAPTURE(trial, n, left, right, max_rows);
    requireSound(marks, xs, left, right, max_rows,
                 pav::trainer::layoutEventLabels(marks, xs, width6, left, right, max_rows));
  }
}
