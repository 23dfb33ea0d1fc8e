#include "trainer/render/heatmap.hpp"

#include <png.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "avoidance/perception_plot.hpp"

namespace pav::trainer {
namespace {

using Rgb = std::array<unsigned char, 3>;

// A dark-to-bright ramp (after matplotlib's "inferno" stops): monotone in lightness, readable in grey.
Rgb ramp(double s) {
  static constexpr double kStops[6][3] = {{0, 0, 4},     {66, 10, 104},  {147, 38, 103},
                                          {221, 81, 58}, {252, 165, 10}, {252, 255, 164}};
  s = std::clamp(s, 0.0, 1.0) * 5.0;
  const int i = std::min(static_cast<int>(s), 4);
  const double f = s - i;
  Rgb out;
  for (int k = 0; k < 3; ++k) {
    out[static_cast<std::size_t>(k)] =
        static_cast<unsigned char>(std::lround(kStops[i][k] + f * (kStops[i + 1][k] - kStops[i][k])));
  }
  return out;
}

// libpng reports errors by longjmp back here; nothing in this frame is modified after setjmp.
bool encode(FILE* file, int width, int height, png_bytep* rows) {
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!png || !info) {
    png_destroy_write_struct(&png, &info);
    return false;
  }
  if (setjmp(png_jmpbuf(png)) != 0) {
    png_destroy_write_struct(&png, &info);
    return false;
  }
  png_init_io(png, file);
  png_set_IHDR(png, info, static_cast<png_uint_32>(width), static_cast<png_uint_32>(height), 8,
               PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  png_write_image(png, rows);
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return true;
}

std::vector<png_byte> heatmapPixels(const std::vector<double>& values, int width, int height, double vmax) {
  const auto w = static_cast<std::size_t>(width), h = static_cast<std::size_t>(height);
  std::vector<png_byte> pixels(w * h * 3);
  const double scale = std::log1p(std::max(vmax, 1e-12));
  for (std::size_t i = 0; i < w * h; ++i) {
    const double v = values[i];
    const Rgb c = std::isinf(v) ? Rgb{255, 255, 255} : ramp(std::log1p(std::max(v, 0.0)) / scale);
    std::copy(c.begin(), c.end(), pixels.begin() + static_cast<std::ptrdiff_t>(3 * i));
  }
  return pixels;
}

}  // namespace

void writeHeatmapPng(const std::string& path, const std::vector<double>& values, int width, int height,
                     double vmax) {
  writeRgbPng(path, heatmapPixels(values, width, height, vmax), width, height);
}

void writeHeatmapFigure(const std::string& path, const std::vector<double>& values, int width, int height,
                        double vmax, const HeatmapFigure& fig) {
  avoidance::ColourBar bar;
  bar.label = fig.value_label;
  for (int k = 0; k < 256; ++k) bar.ramp.push_back(ramp(k / 255.0));
  // The ramp is log1p(U) / log1p(vmax): ticks where that fraction is 0, 1/4, ... 1, labelled with U there.
  const double top = std::log1p(std::max(vmax, 1e-12));
  for (double f : {0.0, 0.25, 0.5, 0.75, 1.0}) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.3g", std::expm1(f * top));
    bar.ticks.emplace_back(f, buf);
  }
  bar.ticks.back().second = std::string(">= ") + bar.ticks.back().second;
  bar.swatches = {{Rgb{255, 255, 255}, "inf (r <= r_m)"}, {ramp(0.0), "0"}};
  const int scale =
      std::max(1, static_cast<int>(std::lround(600.0 / std::max(width, height))));  // about 600 px
  int out_w = 0, out_h = 0;
  const auto rgb = avoidance::renderImagePlot(fig.title, heatmapPixels(values, width, height, vmax), width,
                                              height, scale, fig.x_min, fig.x_max, fig.y_min, fig.y_max,
                                              fig.x_label, fig.y_label, bar, out_w, out_h);
  writeRgbPng(path, rgb, out_w, out_h);
}

void writeRgbPng(const std::string& path, const std::vector<unsigned char>& rgb, int width, int height) {
  const auto w = static_cast<std::size_t>(width), h = static_cast<std::size_t>(height);
  std::vector<unsigned char> pixels(rgb);  // libpng takes non-const rows
  std::vector<png_bytep> rows(h);
  for (std::size_t y = 0; y < h; ++y) rows[y] = pixels.data() + 3 * w * y;

  const std::string tmp = path + ".tmp";
  FILE* file = std::fopen(tmp.c_str(), "wb");
  if (!file) throw std::runtime_error(path + ": cannot create the PNG file");
  bool ok = encode(file, width, height, rows.data());
  ok = std::fclose(file) == 0 && ok;
  std::error_code ec;
  if (ok) std::filesystem::rename(tmp, path, ec);
  if (!ok || ec) {
    std::filesystem::remove(tmp, ec);
    throw std::runtime_error(path + ": failed to write the PNG file");
  }
}

}  // namespace pav::trainer
