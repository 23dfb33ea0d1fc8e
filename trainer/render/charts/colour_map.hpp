// Colour maps for figures and pages: piecewise-linear runs between matplotlib's stops, monotone in lightness
// so they still read in grey. One definition for the PNG figures and the report's SVG.
#pragma once

#include <array>
#include <cstdint>

namespace pav::trainer {

/// Viridis (dark blue through green to yellow) at f in [0, 1], clamped, 0 when not finite: time along a path.
std::array<std::uint8_t, 3> viridis(double f);
/// Inferno (black through purple and red to pale yellow) at f in [0, 1], clamped, 0 when not finite: heat
/// maps (distinct from their cyan for infinite cells).
std::array<std::uint8_t, 3> inferno(double f);

}  // namespace pav::trainer
