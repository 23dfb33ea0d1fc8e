// A pilot that feeds back the inputs recorded in a session, tick by tick.
#pragma once

#include <cstdint>
#include <vector>

#include "input/pilot.hpp"

namespace pav::input {

/// One recorded control tick of pilot input.
struct RecordedInput {
  std::int64_t tick = 0;
  PilotSample sample;
};

class ReplayPilot : public Pilot {
 public:
  /// inputs sorted by tick, one per control tick of the recorded session; info is the recorded pilot's.
  ReplayPilot(std::vector<RecordedInput> inputs, PilotInfo recorded);
  /// The input recorded at this tick; after the recording ends, or at a tick it never had, the pilot is
  /// reported disconnected (the loop then holds a hover) rather than inventing input.
  PilotSample sample(std::int64_t tick, double t_s, const vehicle::VehicleState& state) override;
  PilotInfo info() const override;

 private:
  std::vector<RecordedInput> inputs_;
  PilotInfo recorded_;
  std::size_t next_ = 0;
};

}  // namespace pav::input
