// writeFlightPlot against an oracle: a session of constant series, decoded with libpng, must have its traces
// on the rows the documented y ranges put those constants on (panel frames found in the pixels, not assumed).
#include "trainer/render/charts/flight_plot.hpp"

#include <png.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <vector>

#include "recordings/json/scenario_file.hpp"
#include "recordings/scenario/scenario.hpp"
#include "trainer/render/charts/heatmap.hpp"
#include "trainer/render/charts/line_plot.hpp"
#include "trainer/session/runner.hpp"

namespace {

namespace fs = std::filesystem;
using Rgb = std::array<int, 3>;
constexpr Rgb kInk{40, 40, 40}, kRed{214, 39, 40}, kGreen{44, 160, 44}, kBlue{31, 119, 180};

struct Image {
  int width = 0, height = 0;
  std::vector<png_byte> rgb;
  Rgb at(int x, int y) const {
    const auto i =
        3 * (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x));
    return {rgb[i], rgb[i + 1], rgb[i + 2]};
  }
};

Image readPng(const std::string& path) {
  png_image img{};
  img.version = PNG_IMAGE_VERSION;
  REQUIRE(png_image_begin_read_from_file(&img, path.c_str()) != 0);
  img.format = PNG_FORMAT_RGB;
  Image out;
  out.width = static_cast<int>(img.width);
  out.height = static_cast<int>(img.height);
  out.rgb.resize(PNG_IMAGE_SIZE(img));
  REQUIRE(png_image_finish_read(&img, nullptr, out.rgb.data(), 0, nullptr) != 0);
  return out;
}

int distance2(const Rgb& a, const Rgb& b) {
  int d = 0;
  for (int k = 0; k < 3; ++k) d += (a[k] - b[k]) * (a[k] - b[k]);
  return d;
}

// A panel's frame: rows whose longest run of the border colour spans more than half the image.
struct Frame {
  int top, bottom, left, right;
};
std::vector<Frame> panelFrames(const Image& img) {
  std::vector<int> rows;
  int left = 0, right = 0;
  for (int y = 0; y < img.height; ++y) {
    int run = 0, best = 0, best_end = 0;
    for (int x = 0; x < img.width; ++x) {
      run = img.at(x, y) == kInk ? run + 1 : 0;
      if (run > best) {
        best = run;
        best_end = x;
      }
    }
    if (2 * best > img.width) {
      rows.push_back(y);
      left = best_end - best + 1;
      right = best_end;
    }
  }
  std::vector<Frame> frames;
  for (std::size_t i = 0; i + 1 < rows.size(); i += 2) frames.push_back({rows[i], rows[i + 1], left, right});
  return frames;
}

// Rows inside the frame where a pixel of this colour (within anti-aliasing) lies in columns [x0, x0 + 12).
std::vector<int> rowsOf(const Image& img, const Frame& f, int x0, const Rgb& colour) {
  std::vector<int> rows;
  for (int y = f.top + 1; y < f.bottom; ++y) {
    for (int x = x0; x < x0 + 12; ++x) {
      if (distance2(img.at(x, y), colour) < 40 * 40) {
        rows.push_back(y);
        break;
      }
    }
  }
  return rows;
}

// The row renderLinePlot's linear map puts v on, for a frame spanning [lo, hi].
int rowOf(const Frame& f, double v, double lo, double hi) {
  return f.bottom - static_cast<int>(std::lround((v - lo) / (hi - lo) * (f.bottom - f.top)));
}

// Every row found is within a pixel of an expected row, and every expected row is found.
void requireRowsAt(const std::vector<int>& found, const std::vector<int>& expected) {
  CAPTURE(found, expected);
  REQUIRE_FALSE(found.empty());
  for (int y : found) {
    bool near = false;
    for (int e : expected) near = near || std::abs(y - e) <= 1;
    REQUIRE(near);
  }
  for (int e : expected) {
    bool hit = false;
    for (int y : found) hit = hit || std::abs(y - e) <= 1;
    REQUIRE(hit);
  }
}

}  // namespace

TEST_CASE("writeFlightPlot draws constant series on the rows their values map to", "[functional]") {
  pav::recordings::Session s;
  s.scenario.name = "constant";
  s.scenario.converter.f_max = {10.0, 10.0, 10.0};
  for (int i = 0; i <= 200; ++i) {
    pav::recordings::Frame f;
    f.t_s = 0.05 * i;
    f.F_rep_B = {6.0, -3.0, 2.0};
    f.avoidance.pitch_rad = 0.05;  // 2.865 deg
    f.pilot.roll_rad = -0.03;      // -1.719 deg
    f.pilot.thrust_n = 39.0;
    f.p_WB = {0.2 * f.t_s, 0.0, 1.0};
    f.clearance_m = 3.0;
    f.closest_point_m = 3.2;
    s.frames.push_back(f);
  }
  const auto path =
      (fs::temp_directory_path() / ("pav_flight_plot_" + std::to_string(::getpid()) + ".png")).string();
  pav::trainer::writeFlightPlot(s, path);
  const Image img = readPng(path);
  fs::remove(path);

  REQUIRE(img.width == 1100);
  REQUIRE(img.height == pav::trainer::linePlotHeight(6, 140));
  const auto frames = panelFrames(img);
  REQUIRE(frames.size() == 6);
  for (const auto& f : frames) REQUIRE(f.bottom - f.top == 140);
  // A column a third of the way in: away from the legend, past the first samples.
  const Frame& force = frames[0];
  const int x0 = force.left + (force.right - force.left) / 3 + 3;

  // Forces: y range +-1.1 max(F_max, max |F|) = +-11.
  requireRowsAt(rowsOf(img, force, x0, kRed), {rowOf(force, 6.0, -11.0, 11.0)});
  requireRowsAt(rowsOf(img, force, x0, kGreen), {rowOf(force, -3.0, -11.0, 11.0)});
  requireRowsAt(rowsOf(img, force, x0, kBlue), {rowOf(force, 2.0, -11.0, 11.0)});

  // Roll and pitch in degrees: every angle under 5 deg, so the range is +-5.5 deg. Red: the assist's roll (0)
  // and the pilot's (-1.719 deg, dashed); blue: the assist's pitch (2.865 deg) and the pilot's (0, dashed).
  const Frame& att = frames[1];
  const double deg = 180.0 / 3.14159265358979323846;
  requireRowsAt(rowsOf(img, att, x0, kRed), {rowOf(att, 0.0, -5.5, 5.5), rowOf(att, -0.03 * deg, -5.5, 5.5)});
  requireRowsAt(rowsOf(img, att, x0, kBlue), {rowOf(att, 0.0, -5.5, 5.5), rowOf(att, 0.05 * deg, -5.5, 5.5)});
}

TEST_CASE("writeFlightPlot names the path it cannot write", "[functional]") {
  pav::recordings::Session s;
  s.frames.resize(3);
  REQUIRE_THROWS_WITH(pav::trainer::writeFlightPlot(s, "/nonexistent-dir/plot.png"),
                      Catch::Contains("/nonexistent-dir/plot.png"));
}

TEST_CASE("fly --plot writes the flight's PNG, and an unwritable --plot is refused before flying",
          "[functional]") {
  const auto png =
      (fs::temp_directory_path() / ("pav_fly_plot_" + std::to_string(::getpid()) + ".png")).string();
  const std::string fly = std::string(PAV_TRAINER_EXE) +
                          " fly --scenario " PAV_SOURCE_DIR
                          "/assets/scenarios/paper-headon.json --duration 4 --plot ";
  const int ok = std::system((fly + png + " >/dev/null 2>&1").c_str());
  REQUIRE(WIFEXITED(ok));
  REQUIRE(WEXITSTATUS(ok) == 0);
  const Image img = readPng(png);
  fs::remove(png);
  CHECK(img.width == 1100);
  CHECK(img.height == pav::trainer::linePlotHeight(6, 140));
  const int bad = std::system((fly + "/nonexistent-dir/plot.png >/dev/null 2>&1").c_str());
  REQUIRE(WIFEXITED(bad));
  CHECK(WEXITSTATUS(bad) == 2);
}

namespace {

// Distinct colours in a rectangle (a blank region has one or two).
std::size_t coloursIn(const Image& img, int x0, int y0, int x1, int y1) {
  std::vector<Rgb> seen;
  for (int y = std::max(y0, 0); y < std::min(y1, img.height); ++y) {
    for (int x = std::max(x0, 0); x < std::min(x1, img.width); ++x) {
      const Rgb c = img.at(x, y);
      if (std::find(seen.begin(), seen.end(), c) == seen.end()) seen.push_back(c);
    }
  }
  return seen.size();
}

// Pixels of about this colour in a rectangle.
int countNear(const Image& img, int x0, int y0, int x1, int y1, const Rgb& colour) {
  int n = 0;
  for (int y = std::max(y0, 0); y < std::min(y1, img.height); ++y) {
    for (int x = std::max(x0, 0); x < std::min(x1, img.width); ++x)
      n += distance2(img.at(x, y), colour) < 30 * 30;
  }
  return n;
}

// Dark pixels (text and ticks, anti-aliased: darker than mid grey) in a rectangle.
int countDark(const Image& img, int x0, int y0, int x1, int y1) {
  int n = 0;
  for (int y = std::max(y0, 0); y < std::min(y1, img.height); ++y) {
    for (int x = std::max(x0, 0); x < std::min(x1, img.width); ++x) {
      const Rgb c = img.at(x, y);
      n += c[0] + c[1] + c[2] < 3 * 128;
    }
  }
  return n;
}

// renderImagePlot's layout (trainer/render/charts/line_plot.cpp): the image at (78, 44), a 24 px gap, a 22 px
// colour bar, 190 px for its ticks and label (at least: more where a label needs it, line_plot_test.cpp).
constexpr int kImgLeft = 78, kImgTop = 44, kBarX0 = 24, kBarW = 22;

}  // namespace

TEST_CASE(
    "the field's heat map figure: axes, colour bar, circles, the vehicle and infinite cells in their colour",
    "[functional]") {
  // 101 x 101 cells over +-10 m: infinite within 2 m of the centre, else 100 / r (finite, positive).
  const int n = 101;
  std::vector<double> u(static_cast<std::size_t>(n * n));
  for (int row = 0; row < n; ++row) {
    for (int col = 0; col < n; ++col) {
      const double x = -10.0 + 20.0 * col / (n - 1), y = 10.0 - 20.0 * row / (n - 1), r = std::hypot(x, y);
      u[static_cast<std::size_t>(row * n + col)] = r <= 2.0 ? INFINITY : 100.0 / r;
    }
  }
  pav::trainer::HeatmapFigure fig;
  fig.title = "test field";
  fig.x_label = "x [m]";
  fig.y_label = "y [m]";
  fig.value_label = "U";
  fig.x_min = fig.y_min = -10.0;
  fig.x_max = fig.y_max = 10.0;
  fig.circles = {{8.0, {120, 230, 120}, "r_soi = 8 m"}};
  fig.velocity_label = "vehicle";
  fig.velocity_m = {4.0, 0.0};
  const fs::path file =
      fs::temp_directory_path() / ("pav_heatmap_figure." + std::to_string(::getpid()) + ".png");
  pav::trainer::writeHeatmapFigure(file.string(), u, n, n, 50.0, fig);
  const Image img = readPng(file.string());
  fs::remove(file);
  const int scale = static_cast<int>(std::lround(600.0 / n));  // about 600 px
  const int side = n * scale;
  CHECK(img.width == kImgLeft + side + kBarX0 + kBarW + 190);
  CHECK(img.height >= kImgTop + side + 52);
  // Colour bar: a ramp of many colours; its tick labels (ink) to its right.
  const int bar_x = kImgLeft + side + kBarX0;
  CHECK(coloursIn(img, bar_x + 2, kImgTop, bar_x + kBarW - 2, kImgTop + side) > 100);
  CHECK(countDark(img, bar_x + kBarW + 6, kImgTop, bar_x + kBarW + 70, kImgTop + side) > 50);
  // Axes: tick labels under the image and left of it.
  CHECK(countDark(img, kImgLeft, kImgTop + side + 4, kImgLeft + side, kImgTop + side + 24) > 50);
  CHECK(countDark(img, 20, kImgTop, kImgLeft - 4, kImgTop + side) > 50);
  // Infinite cells in their own colour, 1.5 m off the centre (the vehicle's disc and arrow are at the centre
  // and along +x).
  const int cx = kImgLeft + side / 2, cy = kImgTop + side / 2, m = side / 20;  // pixels per metre
  const Rgb inf{pav::trainer::kInfiniteRgb[0], pav::trainer::kInfiniteRgb[1], pav::trainer::kInfiniteRgb[2]};
  CHECK(distance2(img.at(cx, cy - 3 * m / 2), inf) == 0);
  CHECK(distance2(img.at(cx, cy), Rgb{255, 255, 255}) == 0);  // the vehicle
  CHECK(countNear(img, cx + 3 * m, cy - 2, cx + 4 * m, cy + 3, Rgb{255, 255, 255}) >
        5);  // its velocity arrow
  // The r_soi circle: green pixels at 8 m from the centre (on a dash: some of the 4 compass points).
  int on_circle = 0;
  for (const auto& [dx, dy] : {std::pair{8, 0}, {-8, 0}, {0, 8}, {0, -8}})
    on_circle += countNear(img, cx + dx * m - 3, cy + dy * m - 3, cx + dx * m + 4, cy + dy * m + 4,
                           Rgb{120, 230, 120}) > 0;
  CHECK(on_circle >= 2);
}

TEST_CASE(
    "plot: a session's figures, trajectory with axes in metres and a time colour bar, commands and events",
    "[functional]") {
  auto sc = pav::recordings::loadScenario(PAV_SOURCE_DIR "/assets/scenarios/paper-headon.json");
  sc.assist = false;
  sc.duration_s = 8.0;
  const auto session = pav::trainer::runSession(sc);
  const fs::path dir = fs::temp_directory_path() / ("pav_plot_test." + std::to_string(::getpid()));
  fs::create_directories(dir);
  const auto files = pav::trainer::writeSessionFigures(session, dir.string());
  REQUIRE(files.size() == 4);
  for (const auto& f : files) CHECK(fs::file_size(f) > 5000);
  const Image top = readPng((dir / "trajectory-top.png").string());
  CHECK(top.width == kImgLeft + 800 + kBarX0 + kBarW + 190);
  const int bar_x = kImgLeft + 800 + kBarX0;
  const int h = top.height - kImgTop - 52;
  CHECK(coloursIn(top, bar_x + 2, kImgTop, bar_x + kBarW - 2, kImgTop + std::max(h - 60, 20)) > 50);
  CHECK(countDark(top, kImgLeft - 20, top.height - 60, kImgLeft + 800, top.height) >
        50);  // x ticks and label
  CHECK(countNear(top, kImgLeft, kImgTop, kImgLeft + 800, top.height - 40, Rgb{214, 39, 40}) >
        5);  // the impact
  CHECK(countNear(top, kImgLeft, kImgTop, kImgLeft + 800, top.height - 40, Rgb{170, 170, 170}) >
        100);  // the cube
  const Image commands = readPng((dir / "commands.png").string());
  CHECK(commands.width == 1100);
  CHECK(commands.height == pav::trainer::linePlotHeight(3, 160));  // events as lines across the panels
  // The events row: the collision (red, the first type after soi_enter's) is drawn.
  CHECK(countNear(commands, 0, commands.height * 3 / 4, commands.width, commands.height, kGreen) > 3);
  fs::remove_all(dir);
}
