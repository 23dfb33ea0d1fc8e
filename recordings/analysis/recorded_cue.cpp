#include "recordings/analysis/recorded_cue.hpp"

#include "recordings/analysis/debrief.hpp"
#include "recordings/session/extra_fields.hpp"

namespace pav::recordings {

namespace hf = haptic_fields;

std::optional<haptics::Cue> recordedCue(const Frame& f) {
  const auto law = frameExtra(f, hf::kLaw);
  if (!law) return std::nullopt;
  const auto get = [&](const char* name) { return frameExtra(f, name).value_or(0.0); };
  haptics::Cue c;
  c.law = static_cast<haptics::Law>(static_cast<int>(*law));
  c.axes = {get(hf::kCueRoll), get(hf::kCuePitch), get(hf::kCueThrottle)};
  c.stiffness = {get(hf::kStiffnessRoll), get(hf::kStiffnessPitch), get(hf::kStiffnessThrottle)};
  c.vibration = get(hf::kVibration);
  c.intensity = get(hf::kIntensity);
  c.saturated = get(hf::kSaturated) != 0.0;
  c.active = c.intensity > 0.0;
  return c;
}

}  // namespace pav::recordings
