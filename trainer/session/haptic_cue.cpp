#include "trainer/session/haptic_cue.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <optional>
#include <string>

#include "recordings/session/extra_fields.hpp"

namespace pav::trainer {

namespace hf = recordings::haptic_fields;

HapticsCue::HapticsCue(const haptics::HapticsParams& params, int control_hz, input::Pilot* feels,
                       std::vector<haptics::CueSink*> sinks)
    : law_(params), dt_s_(1.0 / control_hz), feels_(feels), sinks_(std::move(sinks)) {}

void HapticsCue::afterConverter(const TickContext& ctx, const TickData& d, recordings::Frame& f,
                                EventSink& events) {
  haptics::CueInput in;
  in.valid = d.reading.valid;
  in.F_rep_B = d.cloud.force_total_B;
  in.stick = stick_;
  in.correction = correction_;
  if (d.reading.valid &&
      d.cloud.n_in_set > 0) {  // outside the SOI nothing can be in U: no pass over the cloud
    const Eigen::Vector3d v_WB_B = ctx.state.q_WB.conjugate() * ctx.state.v_WB_W;
    const auto s =
        haptics::summarizeField(ctx.scenario.field, d.reading.points_B, d.reading.velocities_B, v_WB_B);
    in.potential = s.potential;
    in.ttc_s = s.ttc_s;
  }
  const haptics::Cue cue = law_.step(in, dt_s_);
  last_ = cue;
  t_s_ = ctx.t_s;
  const auto opt = [](double v) { return std::isfinite(v) ? std::optional<double>(v) : std::nullopt; };
  f.extra.push_back({hf::kLaw, static_cast<double>(cue.law)});
  f.extra.push_back({hf::kCueRoll, cue.axes[0]});
  f.extra.push_back({hf::kCuePitch, cue.axes[1]});
  f.extra.push_back({hf::kCueThrottle, cue.axes[2]});
  f.extra.push_back({hf::kStiffnessRoll, cue.stiffness[0]});
  f.extra.push_back({hf::kStiffnessPitch, cue.stiffness[1]});
  f.extra.push_back({hf::kStiffnessThrottle, cue.stiffness[2]});
  f.extra.push_back({hf::kVibration, cue.vibration});
  f.extra.push_back({hf::kIntensity, cue.intensity});
  f.extra.push_back({hf::kSaturated, cue.saturated ? 1.0 : 0.0});
  f.extra.push_back({hf::kPotential, opt(in.potential)});
  f.extra.push_back({hf::kTtc, opt(in.ttc_s)});
  if (cue.saturated != saturated_) {
    saturated_ = cue.saturated;
    events.emit(saturated_ ? "haptics_saturated" : "haptics_unsaturated",
                std::string(haptics::lawName(cue.law)) + " cue " + (saturated_ ? "clipped" : "within") +
                    " the saturation");
  }
  if (feels_) feels_->feel({cue.axes[0], cue.axes[1], 0.0, cue.axes[2]});
  if (muted_) {
    haptics::Cue quiet;  // the devices go still; the recorded cue is unchanged
    quiet.law = cue.law;
    for (auto* s : sinks_) s->send(quiet, ctx.t_s);
  } else {
    for (auto* s : sinks_) s->send(cue, ctx.t_s);
  }
}

void HapticsCue::afterControl(const TickContext& ctx, const TickData& d, recordings::Frame&, EventSink&) {
  stick_ = d.pilot.raw;  // the stiffness law's deflection at the next tick (this tick's pilot came after it)
  // The filter law's correction at the next tick, likewise: over the pilot's full range per channel.
  const Eigen::Vector3d& range = ctx.scenario.converter.pilot_range;  // pitch, roll, thrust
  correction_ = {d.assist.roll_rad / range.y(), d.assist.pitch_rad / range.x(),
                 d.assist.thrust_n / range.z()};
}

void HapticsCue::onEvent(const recordings::Event&) {}

void HapticsCue::end(bool aborted) {
  if (ended_) return;
  ended_ = true;
  for (auto* s : sinks_) s->end(t_s_, aborted);
}

}  // namespace pav::trainer
