// The haptic cue as a part of the tick (stage 4, afterConverter): the scenario's law (haptics/law.hpp) reads
// the tick's F_rep, the potential and time to collision of the cloud and the pilot's stick, records the cue
// in the frame (Frame::extra "haptics.*", recordings/session/extra_fields.hpp, docs/session-format.md), lets
// a simulated pilot feel it (input::Pilot::feel) and hands it to the sinks (rumble, force-feedback stick, UDP
// stream). Replay adds the same component, so the recorded cues are reproduced bit for bit.
#pragma once

#include <array>
#include <vector>

#include "haptics/law.hpp"
#include "haptics/sink.hpp"
#include "input/pilot.hpp"
#include "trainer/session/runner.hpp"

namespace pav::trainer {

class HapticsCue final : public SessionComponent {
 public:
  /// params.law must not be off. feels: the pilot that feels the cue (may be null); sinks outlive this.
  HapticsCue(const haptics::HapticsParams& params, int control_hz, input::Pilot* feels = nullptr,
             std::vector<haptics::CueSink*> sinks = {});
  void afterConverter(const TickContext& ctx, const TickData& d, recordings::Frame& f,
                      EventSink& events) override;
  void afterControl(const TickContext& ctx, const TickData& d, recordings::Frame& f,
                    EventSink& events) override;
  void onEvent(const recordings::Event& e) override;
  /// Tells every sink the session ended (once): the runner calls it as the tick loop ends (onSessionEnd),
  /// before the session file is written; calling it again does nothing.
  void end(bool aborted);
  void onSessionEnd(bool aborted) override { end(aborted); }
  const haptics::Cue& last() const { return last_; }
  /// The live view's haptics toggle: muted, the sinks get a still cue; the frames record the law's cue as
  /// ever (so a replay is unchanged).
  void setMuted(bool muted) { muted_ = muted; }

 private:
  haptics::HapticLaw law_;
  double dt_s_;
  input::Pilot* feels_;
  std::vector<haptics::CueSink*> sinks_;
  std::array<double, 4> stick_{0.0, 0.0, 0.0, 0.0};  // the pilot's raw axes of the last tick
  std::array<double, 3> correction_{0.0, 0.0, 0.0};  // the assist's correction of the last tick (full scale)
  haptics::Cue last_;
  double t_s_ = 0.0;
  bool saturated_ = false, ended_ = false, muted_ = false;
};

}  // namespace pav::trainer
