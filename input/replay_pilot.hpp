// A replay pilot: feeds back, tick by tick, what a recorded session's pilot
// gave. Plain data in (the session reader fills it); nothing here reads files.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "input/pilot.hpp"
#include "input/stick.hpp"

namespace pav::input {

/// One recorded control tick of the pilot.
struct ReplaySample {
  std::int64_t tick = 0;
  vehicle::Command command;                       // the shaped command that was flown
  std::array<double, 4> raw{0.0, 0.0, 0.0, 0.0};  // the raw axes
  bool connected = true;
};

enum class ReplaySource {
  kCommand,  // the recorded shaped commands: the same binary and scenario give the same session, bit for bit
  kRaw,      // the recorded raw axes through a (possibly new) shaping: what if this pilot had had more expo
};

class ReplayPilot : public Pilot {
 public:
  /// samples: increasing ticks. recorded: what the session header said about the original pilot.
  /// kRaw needs the shaping, the limits and the hover thrust to turn axes into commands.
  ReplayPilot(std::vector<ReplaySample> samples, PilotInfo recorded,
              ReplaySource source = ReplaySource::kCommand,
              const StickShaping& shaping = StickShaping::linear(), const vehicle::CommandLimits& limits = {},
              double hover_thrust_n = 0.0);
  /// `replay` re-applies the recorded flight-mode switches: the pilot says the mode it started in (the
  /// header's) and takes each switch, so the re-flight records them again (the commands are the recorded
  /// ones whatever the mode). Without it (fly --pilot replay) it has no modes.
  void startFlightMode(FlightMode mode) { mode_ = mode; }
  /// The latest recorded sample at or before tick (the first one before the recording starts); past the last
  /// recorded tick the input is over: connected = false, so the loop holds a hover.
  PilotSample sample(std::int64_t tick, double t_s, const vehicle::VehicleState& state) override;
  PilotInfo info() const override;
  std::optional<FlightMode> flightMode() const override { return mode_; }
  bool setFlightMode(FlightMode mode) override;

 private:
  std::optional<FlightMode> mode_;
  std::vector<ReplaySample> samples_;
  PilotInfo recorded_;
  ReplaySource source_;
  StickShaping shaping_;
  vehicle::CommandLimits limits_;
  double hover_thrust_n_;
  std::size_t cursor_ = 0;
};

}  // namespace pav::input
