// Writes a grid of scalar values as a PNG heat map (libpng).
#pragma once

#include <string>
#include <vector>

namespace pav::trainer {

/// values: row-major, width x height, row 0 at the top. 0 is drawn dark, larger values along a warm ramp on
/// a log scale up to vmax, +infinity white. Throws std::runtime_error naming the path on failure.
void writeHeatmapPng(const std::string& path, const std::vector<double>& values, int width, int height,
                     double vmax);

/// rgb: width x height x 3 bytes, row 0 at the top. Written atomically; throws std::runtime_error naming the path.
void writeRgbPng(const std::string& path, const std::vector<unsigned char>& rgb, int width, int height);

}  // namespace pav::trainer
