#include "avoidance/perception_plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

namespace pav::avoidance {
namespace {

cv::Scalar bgr(const std::array<std::uint8_t, 3>& c) { return {double(c[2]), double(c[1]), double(c[0])}; }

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

}  // namespace

std::vector<std::uint8_t> renderLinePlot(const std::string& title, const std::vector<double>& t,
                                         const std::vector<PlotPanel>& panels, int width, int panel_height) {
  constexpr int kTop = 52, kLeft = 64, kRight = 150, kBottom = 36, kGap = 30;
  const int n = static_cast<int>(panels.size());
  const int height = kTop + n * panel_height + (n - 1) * kGap + kBottom;
  cv::Mat img(height, width, CV_8UC3, cv::Scalar(255, 255, 255));
  const auto font = cv::FONT_HERSHEY_SIMPLEX;
  const cv::Scalar ink(40, 40, 40), grid(225, 225, 225);
  cv::putText(img, title, {kLeft, 22}, font, 0.6, ink, 1, cv::LINE_AA);
  const double t0 = t.empty() ? 0.0 : t.front(), t1 = t.empty() ? 1.0 : std::max(t.back(), t0 + 1e-9);
  const int plot_w = width - kLeft - kRight;
  const auto xOf = [&](double tt) { return kLeft + static_cast<int>(std::lround((tt - t0) / (t1 - t0) * plot_w)); };
  const double t_step = niceStep(t1 - t0, 10);

  for (int p = 0; p < n; ++p) {
    const PlotPanel& panel = panels[static_cast<std::size_t>(p)];
    const int y_top = kTop + p * (panel_height + kGap), y_bot = y_top + panel_height;
    double lo = panel.y_min, hi = panel.y_max;
    if (!(hi > lo)) {  // fit, symmetric about zero so signs read at a glance
      double m = 0.0;
      for (const auto& s : panel.series) {
        for (double v : s.y) {
          if (std::isfinite(v)) m = std::max(m, std::abs(v));
        }
      }
      m = m > 0.0 ? 1.1 * m : 1.0;
      lo = -m;
      hi = m;
    }
    const auto yOf = [&](double v) {
      return y_bot - static_cast<int>(std::lround((std::clamp(v, lo, hi) - lo) / (hi - lo) * panel_height));
    };
    // Grid, ticks and labels.
    const double v_step = niceStep(hi - lo, 6);
    for (double v = std::ceil(lo / v_step) * v_step; v <= hi + 1e-12; v += v_step) {
      const double vv = std::abs(v) < 1e-12 ? 0.0 : v;
      cv::line(img, {kLeft, yOf(vv)}, {kLeft + plot_w, yOf(vv)}, vv == 0.0 ? cv::Scalar(150, 150, 150) : grid, 1);
      cv::putText(img, number(vv), {4, yOf(vv) + 4}, font, 0.38, ink, 1, cv::LINE_AA);
    }
    for (double tt = std::ceil(t0 / t_step) * t_step; tt <= t1 + 1e-12; tt += t_step) {
      cv::line(img, {xOf(tt), y_top}, {xOf(tt), y_bot}, grid, 1);
      if (p == n - 1) cv::putText(img, number(tt), {xOf(tt) - 8, y_bot + 16}, font, 0.38, ink, 1, cv::LINE_AA);
    }
    for (double g : panel.guides) {
      for (int x = kLeft; x < kLeft + plot_w; x += 8) {
        cv::line(img, {x, yOf(g)}, {std::min(x + 4, kLeft + plot_w), yOf(g)}, cv::Scalar(120, 120, 120), 1);
      }
    }
    cv::rectangle(img, {kLeft, y_top}, {kLeft + plot_w, y_bot}, ink, 1);
    cv::putText(img, panel.title, {kLeft + 4, y_top - 6}, font, 0.45, ink, 1, cv::LINE_AA);
    // Series and legend.
    for (std::size_t s = 0; s < panel.series.size(); ++s) {
      const PlotSeries& series = panel.series[s];
      std::vector<cv::Point> run;
      const auto flush = [&] {
        if (run.size() > 1) cv::polylines(img, run, false, bgr(series.rgb), 1, cv::LINE_AA);
        run.clear();
      };
      for (std::size_t i = 0; i < std::min(series.y.size(), t.size()); ++i) {
        if (!std::isfinite(series.y[i])) {
          flush();
          continue;
        }
        run.emplace_back(xOf(t[i]), yOf(series.y[i]));
      }
      flush();
      const int ly = y_top + 14 + static_cast<int>(s) * 18;
      cv::line(img, {kLeft + plot_w + 10, ly - 4}, {kLeft + plot_w + 30, ly - 4}, bgr(series.rgb), 2);
      cv::putText(img, series.label, {kLeft + plot_w + 36, ly}, font, 0.42, ink, 1, cv::LINE_AA);
    }
  }
  cv::putText(img, "t [s]", {kLeft + plot_w / 2 - 10, height - 6}, font, 0.42, ink, 1, cv::LINE_AA);

  std::vector<std::uint8_t> rgb(static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 3);
  cv::Mat out(height, width, CV_8UC3, rgb.data());
  cv::cvtColor(img, out, cv::COLOR_BGR2RGB);
  return rgb;
}

}  // namespace pav::avoidance
