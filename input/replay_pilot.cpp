#include "input/replay_pilot.hpp"

#include <stdexcept>

namespace pav::input {

ReplayPilot::ReplayPilot(std::vector<ReplaySample> samples, PilotInfo recorded, ReplaySource source,
                         const StickShaping& shaping, const vehicle::CommandLimits& limits,
                         double hover_thrust_n)
    : samples_(std::move(samples)),
      recorded_(std::move(recorded)),
      source_(source),
      shaping_(shaping),
      limits_(limits),
      hover_thrust_n_(hover_thrust_n) {
  if (samples_.empty()) throw std::invalid_argument("replay: the recording has no frames");
  for (std::size_t i = 1; i < samples_.size(); ++i) {
    if (samples_[i].tick <= samples_[i - 1].tick) {
      throw std::invalid_argument("replay: frames[" + std::to_string(i) +
                                  "].tick = " + std::to_string(samples_[i].tick) + ": ticks must increase");
    }
  }
  validate(shaping_);
}

PilotSample ReplayPilot::sample(std::int64_t tick, double, const vehicle::VehicleState&) {
  PilotSample out;
  if (tick > samples_.back().tick) {
    out.connected = false;
    out.raw = samples_.back().raw;
    return out;
  }
  // The loop asks in increasing ticks; a jump back (a new run with the same pilot) restarts the search.
  if (tick < samples_[cursor_].tick) cursor_ = 0;
  while (cursor_ + 1 < samples_.size() && samples_[cursor_ + 1].tick <= tick) ++cursor_;
  const ReplaySample& s = samples_[cursor_];
  out.raw = s.raw;
  out.connected = s.connected;
  out.command =
      source_ == ReplaySource::kCommand ? s.command : shapeCommand(s.raw, shaping_, limits_, hover_thrust_n_);
  return out;
}

bool ReplayPilot::setFlightMode(FlightMode mode) {
  if (!mode_) return false;
  mode_ = mode;
  return true;
}

PilotInfo ReplayPilot::info() const {
  PilotInfo i = recorded_;
  i.mapping = std::string(source_ == ReplaySource::kCommand ? "replay of recorded commands"
                                                            : "replay of raw axes: ") +
              (source_ == ReplaySource::kRaw ? describe(shaping_) : "") +
              (recorded_.type.empty() ? "" : " (" + recorded_.type + ")");
  i.type = "replay";
  return i;
}

}  // namespace pav::input
