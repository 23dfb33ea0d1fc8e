// The HUD's colours and number formatting, shared by the view renderer's parts (the HUD, the marks in the
// scene, the results screen). Internal to pav_view.
#pragma once

#include <array>
#include <cstdint>
#include <cstdio>
#include <string>

namespace pav::trainer {

using HudRgb = std::array<std::uint8_t, 3>;

inline constexpr HudRgb kHudGreen{80, 255, 120};
inline constexpr HudRgb kHudWhite{240, 240, 240};
inline constexpr HudRgb kHudRed{255, 70, 60};
inline constexpr HudRgb kHudAmber{255, 190, 40};
inline constexpr HudRgb kHudCyan{90, 220, 255};
inline constexpr HudRgb kHudGrey{150, 150, 150};  // what is off or done: an assist turned off, a gate passed
inline constexpr HudRgb kHudBlack{0, 0, 0};
inline constexpr HudRgb kTrafficOrange{255, 140, 30};
inline constexpr HudRgb kForce{255, 235, 0};  // the assist force: yellow with a black outline, reads on red

/// One number through a printf pattern ("%5.1f m/s").
inline std::string hudNumber(const char* pattern, double v) {
  char b[64];
  std::snprintf(b, sizeof b, pattern, v);
  return b;
}

}  // namespace pav::trainer
