#include "avoidance/perception_plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <utility>

namespace pav::avoidance {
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

}  // namespace

int linePlotHeight(int n, int panel_height) {
  return kTop + n * panel_height + (n - 1) * kGap + kBottom;
}

namespace {

// Where one panel of a line plot sits and what it spans: time along x, [lo, hi] along y.
struct PanelArea {
  int y_top, y_bot, plot_w, panel_height;
  double t0, t1, lo, hi;
  int xOf(double tt) const { return kLeft + static_cast<int>(std::lround((tt - t0) / (t1 - t0) * plot_w)); }
  int yOf(double v) const {
    return y_bot - static_cast<int>(std::lround((std::clamp(v, lo, hi) - lo) / (hi - lo) * panel_height));
  }
};

// The panel's y range: as given, or fitted symmetric about zero so signs read at a glance.
std::pair<double, double> panelRange(const PlotPanel& panel) {
  if (panel.y_max > panel.y_min) return {panel.y_min, panel.y_max};
  double m = 0.0;
  for (const auto& s : panel.series) {
    for (double v : s.y) {
      if (std::isfinite(v)) m = std::max(m, std::abs(v));
    }
  }
  m = m > 0.0 ? 1.1 * m : 1.0;
  return {-m, m};
}

// Grid, ticks and labels (the time labels under the last panel only), and the dashed guides.
void drawGrid(cv::Mat& img, const PanelArea& a, const PlotPanel& panel, double t_step, bool last) {
  const double v_step = niceStep(a.hi - a.lo, 6);
  for (double v = std::ceil(a.lo / v_step) * v_step; v <= a.hi + 1e-12; v += v_step) {
    const double vv = std::abs(v) < 1e-9 * v_step ? 0.0 : v;
    cv::line(img, {kLeft, a.yOf(vv)}, {kLeft + a.plot_w, a.yOf(vv)},
             vv == 0.0 ? cv::Scalar(150, 150, 150) : kGrid, 1);
    cv::line(img, {kLeft - 4, a.yOf(vv)}, {kLeft, a.yOf(vv)}, kInk, 1);
    putRight(img, number(vv), kLeft - 6, a.yOf(vv) + 4, 0.38);
  }
  for (double tt = std::ceil(a.t0 / t_step) * t_step; tt <= a.t1 + 1e-12; tt += t_step) {
    cv::line(img, {a.xOf(tt), a.y_top}, {a.xOf(tt), a.y_bot}, kGrid, 1);
    if (last) {
      cv::line(img, {a.xOf(tt), a.y_bot}, {a.xOf(tt), a.y_bot + 4}, kInk, 1);
      cv::putText(img, number(tt), {a.xOf(tt) - 8, a.y_bot + 18}, kFont, 0.38, kInk, 1, cv::LINE_AA);
    }
  }
  for (const auto& g : panel.guides) {
    for (int x = kLeft; x < kLeft + a.plot_w; x += 8) {
      cv::line(img, {x, a.yOf(g.y)}, {std::min(x + 4, kLeft + a.plot_w), a.yOf(g.y)}, kGuide, 1);
    }
  }
}

// Marks: dotted vertical lines, labels stacked down from the top so neighbours do not overwrite.
void drawMarks(cv::Mat& img, const PanelArea& a, const PlotPanel& panel) {
  int mark_row = 0;
  for (const auto& m : panel.marks) {
    if (m.t_s < a.t0 || m.t_s > a.t1) continue;
    const int x = a.xOf(m.t_s);
    for (int y = a.y_top; y < a.y_bot; y += 5)
      cv::line(img, {x, y}, {x, std::min(y + 2, a.y_bot)}, bgr(m.rgb), 1);
    if (!m.label.empty()) {
      cv::putText(img, m.label, {x + 3, a.y_top + 12 + 12 * (mark_row++ % 4)}, kFont, 0.35, bgr(m.rgb), 1,
                  cv::LINE_AA);
    }
  }
}

// Each series as polylines broken at non-finite values, then the legend (series, then labelled guides).
void drawSeries(cv::Mat& img, const PanelArea& a, const PlotPanel& panel, const std::vector<double>& t) {
  int entry = 0;
  const auto legend = [&](const std::string& label, const cv::Scalar& colour, bool dashed, int thickness) {
    const int ly = a.y_top + 14 + entry++ * 18, x0 = kLeft + a.plot_w + 10;
    if (dashed) {
      for (int x = x0; x < x0 + 20; x += 8)
        cv::line(img, {x, ly - 4}, {std::min(x + 4, x0 + 20), ly - 4}, colour, thickness);
    } else {
      cv::line(img, {x0, ly - 4}, {x0 + 20, ly - 4}, colour, thickness);
    }
    cv::putText(img, label, {x0 + 26, ly}, kFont, 0.42, kInk, 1, cv::LINE_AA);
  };
  for (const auto& series : panel.series) {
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
      run.emplace_back(a.xOf(t[i]), a.yOf(series.y[i]));
    }
    flush();
    legend(series.label, bgr(series.rgb), series.dashed, 2);
  }
  for (const auto& g : panel.guides) {
    if (!g.label.empty()) legend(g.label, kGuide, true, 1);
  }
}

}  // namespace

std::vector<std::uint8_t> renderLinePlot(const std::string& title, const std::vector<double>& t,
                                         const std::vector<PlotPanel>& panels, int width, int panel_height) {
  const int n = static_cast<int>(panels.size());
  const int height = linePlotHeight(n, panel_height);
  cv::Mat img(height, width, CV_8UC3, cv::Scalar(255, 255, 255));
  cv::putText(img, title, {kLeft, 22}, kFont, 0.6, kInk, 1, cv::LINE_AA);
  const double t0 = t.empty() ? 0.0 : t.front(), t1 = t.empty() ? 1.0 : std::max(t.back(), t0 + 1e-9);
  const int plot_w = width - kLeft - kRight;
  const double t_step = niceStep(t1 - t0, 10);
  for (int p = 0; p < n; ++p) {
    const PlotPanel& panel = panels[static_cast<std::size_t>(p)];
    const int y_top = kTop + p * (panel_height + kGap);
    const auto [lo, hi] = panelRange(panel);
    const PanelArea a{y_top, y_top + panel_height, plot_w, panel_height, t0, t1, lo, hi};
    drawGrid(img, a, panel, t_step, p == n - 1);
    drawMarks(img, a, panel);
    cv::rectangle(img, {kLeft, a.y_top}, {kLeft + plot_w, a.y_bot}, kInk, 1);
    cv::putText(img, panel.title, {kLeft + 4, a.y_top - 6}, kFont, 0.45, kInk, 1, cv::LINE_AA);
    putVertical(img, panel.y_label, 2, (a.y_top + a.y_bot) / 2, 0.4);
    drawSeries(img, a, panel, t);
  }
  cv::putText(img, "t [s]", {kLeft + plot_w + 26, height - kBottom + 18}, kFont, 0.45, kInk, 1, cv::LINE_AA);
  return toRgb(img);
}

std::vector<std::uint8_t> renderImagePlot(const std::string& title, const std::vector<std::uint8_t>& rgb,
                                          int w, int h, int scale, double x_min, double x_max, double y_min,
                                          double y_max, const std::string& x_label,
                                          const std::string& y_label, const ColourBar& bar, int& out_width,
                                          int& out_height) {
  constexpr int kImgTop = 44, kImgLeft = 78, kImgBottom = 52, kBarGap = 24, kBarW = 22, kBarRight = 190;
  const int iw = w * scale, ih = h * scale;
  out_width = kImgLeft + iw + kBarGap + kBarW + kBarRight;
  // Room under the image for every swatch of the legend (16 px each below the axis labels).
  out_height = kImgTop + ih + std::max(kImgBottom, 30 + 16 * static_cast<int>(bar.swatches.size()));
  cv::Mat img(out_height, out_width, CV_8UC3, cv::Scalar(255, 255, 255));
  cv::putText(img, title, {kImgLeft, 24}, kFont, 0.55, kInk, 1, cv::LINE_AA);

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
  cv::rectangle(img, {bx - 1, kImgTop - 1}, {bx + kBarW, kImgTop + ih}, kInk, 1);
  for (const auto& [fraction, text] : bar.ticks) {
    const int y = kImgTop + ih - static_cast<int>(std::lround(std::clamp(fraction, 0.0, 1.0) * ih));
    cv::line(img, {bx + kBarW, y}, {bx + kBarW + 5, y}, kInk, 1);
    cv::putText(img, text, {bx + kBarW + 8, y + 4}, kFont, 0.4, kInk, 1, cv::LINE_AA);
  }
  putVertical(img, bar.label, bx + kBarW + 80, kImgTop + ih / 2, 0.45);
  int sy = kImgTop + ih + 22;
  for (const auto& [colour, text] : bar.swatches) {
    cv::rectangle(img, {bx, sy - 10}, {bx + 12, sy}, bgr(colour), cv::FILLED);
    cv::rectangle(img, {bx, sy - 10}, {bx + 12, sy}, kInk, 1);
    cv::putText(img, text, {bx + 18, sy}, kFont, 0.4, kInk, 1, cv::LINE_AA);
    sy += 16;
  }
  return toRgb(img);
}

}  // namespace pav::avoidance
