// Helpers shared by the tests.
#pragma once

#include "trainer/world/rng.hpp"

namespace pav::test {
using Rng = pav::trainer::Rng;  // seeded, pinned sampler: tests are deterministic
}  // namespace pav::test
