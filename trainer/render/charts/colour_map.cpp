#include "trainer/render/charts/colour_map.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace pav::trainer {
namespace {

// The colour at f along N stops spaced evenly over [0, 1], each channel rounded to the nearest byte.
template <std::size_t N>
std::array<std::uint8_t, 3> alongStops(const double (&stops)[N][3], double f) {
  static_assert(N >= 2, "a ramp needs two stops");
  f = std::clamp(std::isfinite(f) ? f : 0.0, 0.0, 1.0) * static_cast<double>(N - 1);
  const int i = std::min(static_cast<int>(f), static_cast<int>(N) - 2);
  const double u = f - i;
  std::array<std::uint8_t, 3> out;
  for (int k = 0; k < 3; ++k) {
    out[static_cast<std::size_t>(k)] =
        static_cast<std::uint8_t>(std::lround(stops[i][k] + u * (stops[i + 1][k] - stops[i][k])));
  }
  return out;
}

}  // namespace

std::array<std::uint8_t, 3> viridis(double f) {
  static constexpr double kStops[5][3] = {
      {68, 1, 84}, {59, 82, 139}, {33, 145, 140}, {94, 201, 98}, {253, 231, 37}};
  return alongStops(kStops, f);
}

std::array<std::uint8_t, 3> inferno(double f) {
  static constexpr double kStops[6][3] = {{0, 0, 4},     {66, 10, 104},  {147, 38, 103},
                                          {221, 81, 58}, {252, 165, 10}, {252, 255, 164}};
  return alongStops(kStops, f);
}

}  // namespace pav::trainer
