#include "input/replay_pilot.hpp"

#include <algorithm>

namespace pav::input {

ReplayPilot::ReplayPilot(std::vector<RecordedInput> inputs, PilotInfo recorded)
    : inputs_(std::move(inputs)), recorded_(std::move(recorded)) {}

PilotSample ReplayPilot::sample(std::int64_t tick, double, const vehicle::VehicleState&) {
  // Ticks arrive in order; a cursor keeps this O(1) per tick.
  while (next_ < inputs_.size() && inputs_[next_].tick < tick) ++next_;
  if (next_ < inputs_.size() && inputs_[next_].tick == tick) return inputs_[next_].sample;
  PilotSample none;
  none.connected = false;
  return none;
}

PilotInfo ReplayPilot::info() const {
  PilotInfo i = recorded_;
  i.type = "replay:" + recorded_.type;
  return i;
}

}  // namespace pav::input
