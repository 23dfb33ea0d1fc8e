#include "trainer/render/charts/heatmap.hpp"

#include <png.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "trainer/render/charts/colour_map.hpp"
#include "trainer/render/charts/line_plot.hpp"

namespace pav::trainer {
namespace {

using Rgb = std::array<unsigned char, 3>;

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

// Where a value sits on the colour ramp, 0 to 1: log1p(U) / log1p(vmax), or U / vmax.
double rampFraction(double v, double vmax, bool log_scale) {
  const double top = std::max(vmax, 1e-12);
  return log_scale ? std::log1p(std::max(v, 0.0)) / std::log1p(top) : std::max(v, 0.0) / top;
}

std::vector<png_byte> heatmapPixels(const std::vector<double>& values, int width, int height, double vmax,
                                    bool log_scale = true) {
  const auto w = static_cast<std::size_t>(width), h = static_cast<std::size_t>(height);
  std::vector<png_byte> pixels(w * h * 3);
  for (std::size_t i = 0; i < w * h; ++i) {
    const double v = values[i];
    const Rgb c = std::isinf(v) ? kInfiniteRgb : inferno(rampFraction(v, vmax, log_scale));
    std::copy(c.begin(), c.end(), pixels.begin() + static_cast<std::ptrdiff_t>(3 * i));
  }
  return pixels;
}

// The cells enlarged scale times (nearest neighbour), then the figure's circles, vehicle and velocity drawn
// over them at that resolution, so the lines stay one pixel wide.
std::vector<png_byte> overlaid(const std::vector<png_byte>& cells, int w, int h, int scale,
                               const HeatmapFigure& fig) {
  const int W = w * scale, H = h * scale;
  std::vector<png_byte> out(static_cast<std::size_t>(W) * static_cast<std::size_t>(H) * 3);
  for (int y = 0; y < H; ++y) {
    for (int x = 0; x < W; ++x) {
      const auto src = 3 * (static_cast<std::size_t>(y / scale) * static_cast<std::size_t>(w) +
                            static_cast<std::size_t>(x / scale));
      std::copy_n(cells.begin() + static_cast<std::ptrdiff_t>(src), 3,
                  out.begin() + 3 * (static_cast<std::ptrdiff_t>(y) * W + x));
    }
  }
  const auto put = [&](int x, int y, const Rgb& c) {
    if (x < 0 || y < 0 || x >= W || y >= H) return;
    std::copy(c.begin(), c.end(), out.begin() + 3 * (static_cast<std::ptrdiff_t>(y) * W + x));
  };
  // Pixel centres to plot units and back (y up).
  const double px_per_x = W / (fig.x_max - fig.x_min), px_per_y = H / (fig.y_max - fig.y_min);
  const double x0 = -fig.x_min * px_per_x, y0 = fig.y_max * px_per_y;  // the origin in pixels
  for (const auto& c : fig.circles) {
    const double r_px = c.radius_m * px_per_x;
    const int n = std::max(64, static_cast<int>(8.0 * r_px));
    for (int k = 0; k < n; ++k) {
      if ((k * 24 / n) % 2 == 1) continue;  // dashed: 12 dashes round the circle
      const double a = 2.0 * M_PI * k / n;
      const int x = static_cast<int>(std::lround(x0 + r_px * std::cos(a))),
                y = static_cast<int>(std::lround(y0 - c.radius_m * px_per_y * std::sin(a)));
      put(x, y, c.rgb), put(x + 1, y, c.rgb), put(x, y + 1, c.rgb);  // 2 px: visible on the bright ramp too
    }
  }
  if (!fig.velocity_label.empty()) {
    const Rgb white{255, 255, 255}, ink{0, 0, 0};
    const double tip_x = x0 + fig.velocity_m[0] * px_per_x, tip_y = y0 - fig.velocity_m[1] * px_per_y;
    const double len = std::hypot(tip_x - x0, tip_y - y0);
    const auto line = [&](double ax, double ay, double bx, double by) {
      const int steps = std::max(1, static_cast<int>(2.0 * std::hypot(bx - ax, by - ay)));
      for (int k = 0; k <= steps; ++k) {
        const double f = static_cast<double>(k) / steps;
        const int x = static_cast<int>(std::lround(ax + f * (bx - ax))),
                  y = static_cast<int>(std::lround(ay + f * (by - ay)));
        put(x, y, white);
        put(x, y + 1, white);
      }
    };
    if (len > 1.0) {
      line(x0, y0, tip_x, tip_y);
      const double ux = (tip_x - x0) / len, uy = (tip_y - y0) / len, head = std::min(12.0, 0.4 * len);
      line(tip_x, tip_y, tip_x - head * (ux - 0.5 * uy), tip_y - head * (uy + 0.5 * ux));
      line(tip_x, tip_y, tip_x - head * (ux + 0.5 * uy), tip_y - head * (uy - 0.5 * ux));
    }
    // The vehicle: a white disc with a black rim.
    for (int dy = -6; dy <= 6; ++dy) {
      for (int dx = -6; dx <= 6; ++dx) {
        const double r = std::hypot(dx, dy);
        if (r <= 6.5) put(static_cast<int>(x0) + dx, static_cast<int>(y0) + dy, r > 4.5 ? ink : white);
      }
    }
  }
  return out;
}

}  // namespace

void writeHeatmapPng(const std::string& path, const std::vector<double>& values, int width, int height,
                     double vmax) {
  writeRgbPng(path, heatmapPixels(values, width, height, vmax), width, height);
}

void writeHeatmapFigure(const std::string& path, const std::vector<double>& values, int width, int height,
                        double vmax, const HeatmapFigure& fig) {
  ColourBar bar;
  bar.label = fig.value_label;
  for (int k = 0; k < 256; ++k) bar.ramp.push_back(inferno(k / 255.0));
  // Ticks where the ramp fraction is 0, 1/4, ... 1, labelled with U there (log: log1p(U) / log1p(vmax)).
  const double top = std::max(vmax, 1e-12);
  for (double f : {0.0, 0.25, 0.5, 0.75, 1.0}) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.3g", fig.log_scale ? std::expm1(f * std::log1p(top)) : f * top);
    bar.ticks.emplace_back(f, buf);
  }
  bar.ticks.back().second = std::string(">= ") + bar.ticks.back().second;
  bar.swatches = {{kInfiniteRgb, "inf (r <= r_m)"}, {inferno(0.0), "0"}};
  for (const auto& c : fig.circles) bar.swatches.emplace_back(c.rgb, c.label);
  if (!fig.velocity_label.empty()) bar.swatches.emplace_back(Rgb{255, 255, 255}, fig.velocity_label);
  const int scale =
      std::max(1, static_cast<int>(std::lround(600.0 / std::max(width, height))));  // about 600 px
  int out_w = 0, out_h = 0;
  const auto cells =
      overlaid(heatmapPixels(values, width, height, vmax, fig.log_scale), width, height, scale, fig);
  const auto rgb = renderImagePlot(fig.title, cells, width * scale, height * scale, 1, fig.x_min, fig.x_max,
                                   fig.y_min, fig.y_max, fig.x_label, fig.y_label, bar, out_w, out_h);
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
