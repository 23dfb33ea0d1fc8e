// Line plots of time series (the experiments' forces and controls), drawn with
// OpenCV's imgproc inside pav_perception so no other target includes OpenCV.
// The caller writes the pixels (trainer/ writes PNGs with libpng).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace pav::avoidance {

struct PlotSeries {
  std::string label;
  std::vector<double> y;  // one per time sample; non-finite values break the line
  std::array<std::uint8_t, 3> rgb{0, 0, 0};
};

struct PlotPanel {
  std::string title;
  std::vector<PlotSeries> series;
  double y_min = 0.0, y_max = 0.0;  // equal: fitted to the data (symmetric about 0)
  std::vector<double> guides;       // dashed horizontal lines (e.g. the dead-band)
};

/// An RGB8 image (row-major, top row first) of the panels stacked over a shared time axis.
std::vector<std::uint8_t> renderLinePlot(const std::string& title, const std::vector<double>& t_s,
                                         const std::vector<PlotPanel>& panels, int width, int panel_height);

}  // namespace pav::avoidance
