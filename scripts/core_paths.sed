# core/ (the one parameter thrower, units, enum names, the RNG) and the renamed session files: old include
# paths and names -> new. Apply to code written before them:
#   git grep -lz -e 'noise.hpp' -e 'rng.hpp' -e 'check.hpp' -e 'experiment.hpp' -e 'support.hpp' -- '*.cpp' '*.hpp' |
#     xargs -0 sed -i -f scripts/core_paths.sed
# (then clang-format: the include blocks are sorted). Unqualified uses of trainer::Rng inside namespace
# pav::trainer become core::Rng by hand; input::participantSeed is in input/scripted_pilot.hpp.
s|"input/noise\.hpp"|"core/random.hpp"|g
s|"trainer/world/rng\.hpp"|"core/random.hpp"|g
s|"input/check\.hpp"|"core/check.hpp"|g
s|#include "support\.hpp"|#include "core/random.hpp"|g
s|"trainer/session/experiment\.hpp"|"trainer/session/optical_axes.hpp"|g
s/\bpav::test::Rng\b/pav::core::Rng/g
s/\binput::NoiseSource\b/core::Rng/g
s/\binput::mixSeed\b/core::mixSeed/g
s/\btrainer::Rng\b/core::Rng/g
s/\binput::detail::check(/core::checkField(/g
s/\bExperimentStats\b/OpticalAxesStats/g
s/\bexperimentStats(/opticalAxesStats(/g
s/\bwriteExperimentPlot(/writeOpticalAxesPlot(/g
