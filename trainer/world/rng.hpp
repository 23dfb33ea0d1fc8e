// The trainer's name for the project's seeded engine (input/noise.hpp): one
// pinned sampler for world points, textures, sensor noise and pilots.
#pragma once

#include "input/noise.hpp"

namespace pav::trainer {
using Rng = input::NoiseSource;
}  // namespace pav::trainer
