// The safety suite's encounters (docs/safety.md): seeded scenarios of nine families, each flown by the
// careless pilot (input/autopilot.hpp) at a speed up to the field's braking limit, with the points sensor.
// Encounter i of a suite depends only on (suite seed, i): any index range can be generated alone (the --jobs
// workers do), and the same seed gives the same encounters everywhere.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "input/autopilot.hpp"
#include "recordings/scenario/scenario.hpp"

namespace pav::safety {

enum class Family {
  kHeadOn,    // the paper's cube, the target a little left or right, up or down
  kOblique,   // a wide face met at 20-60 deg
  kOffset,    // a cube passed so close that the hull clips its edge (glancing)
  kOvertake,  // a slower vehicle ahead on the same line
  kCrossing,  // a pedestrian or a PAV crossing the path, timed to meet it
  kLow,       // near the ground, at a low obstacle (braking nose-up tilts the camera off it)
  kHigh,      // at roof height, at a tall building's edge
  kDescent,   // a long block: over its front face, then down toward the target's height onto its roof
  kWall,      // along a long wall, converging on it at a shallow angle (slow sideways creep)
  // The urban airways' cases (the city's: street canyons, courtyards, gaps between buildings, wind).
  kCorridor,   // between two long walls (a street canyon), the path converging on one of them
  kUTrap,      // into a U of three walls opening toward the vehicle, the target behind its back wall
  kNarrowGap,  // through the gap between two buildings, 1.2-3 m wide
  kGusts,      // at a block in a mean wind with Dryden gusts (MIL-F-8785C, light to moderate)
  // Random geometry: prisms over random footprints at random orientations, the whole encounter
  // turned to a random heading, the faces on the city's default lattice (docs/safety.md, "Random geometry").
  kPolygon,      // a random simple polygon, convex or star-shaped concave
  kInnerCorner,  // an L or V pocket whose inner corner faces the approach
  kSlantedWall,  // a wall met at 20-70 deg
  kSlantedGap,   // the gap, 0.8-2 m, between two slanted walls
  kPoles,        // thin poles near the path
  kSlab,         // a raised slab (an overhang) across the path near its edge's height
  kBlocks,       // a procedural cluster of rotated blocks and polygons
  kMovers,       // boxes and pedestrians at random headings and speeds, timed to meet the vehicle
};
inline constexpr int kFamilyCount = 21;
/// The first of the random-geometry families: [kFirstRandom, kFamilyCount) are the families no assist was
/// tuned on before the random-geometry families.
inline constexpr int kFirstRandom = 13;

/// "head-on", "oblique", "offset", "overtake", "crossing", "low", "high", "descent", "wall", "corridor",
/// "u-trap", "narrow-gap", "gusts", "polygon", "inner-corner", "slanted-wall", "slanted-gap", "poles",
/// "slab", "blocks", "movers".
const char* familyName(Family family);

struct Encounter {
  std::size_t index = 0;
  Family family = Family::kHeadOn;
  recordings::Scenario scenario;  // assist on, paper mode, points sensor; obstacles, start, duration
  input::CarelessParams pilot;    // target and speed; max tilt the careless pilot's 30 deg
  double speed_mps = 0.0;
  double nominal_s = 0.0;  // the straight path from the start to the target at speed
};

/// The speed whose braking distance at the field's a_max is the SOI radius, sqrt(2 a_max r_soi): 7.07 m/s for
/// the paper's field. Encounters fly at speeds in [1 m/s, this).
double brakingLimit_mps(const avoidance::FieldParams& field);

/// Encounter `index` of the suite seeded `seed`: family index mod kFamilyCount (equal shares), geometry and
/// speed from an engine seeded by (seed, index) alone. `careless`: the pilot script's parameters (its max
/// tilt); target and speed are the encounter's. Deterministic.
Encounter makeEncounter(std::uint64_t seed, std::size_t index, const input::CarelessParams& careless);

/// The same with the family given instead of index mod kFamilyCount: every other draw is the same. With
/// Family(index % 13) it is the encounter of the suite's former 13-family numbering (the regression
/// cases name encounters by that numbering).
Encounter makeEncounter(std::uint64_t seed, std::size_t index, const input::CarelessParams& careless,
                        Family family);

/// Encounters [first, first + count) of the suite.
std::vector<Encounter> makeEncounters(std::uint64_t seed, std::size_t first, std::size_t count,
                                      const input::CarelessParams& careless);

/// The careless pilot's task: reached when the vehicle crosses the plane through the target square to the
/// plan direction start -> target, within 2 m of it across track and in height.
struct Task {
  Eigen::Vector3d start_W, target_W;
  /// The first frame time at which the task is reached, or a negative number.
  double reachedAt(const std::vector<Eigen::Vector3d>& p_W, const std::vector<double>& t_s) const;
};

}  // namespace pav::safety
