#include "trainer/session/haptics.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>

namespace pav::trainer {

namespace hf = haptic_fields;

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

std::optional<haptics::Cue> recordedCue(const recordings::Frame& f) {
  const auto get = [&](const char* name) -> std::optional<double> {
    for (const auto& e : f.extra) {
      if (e.name == name) return e.value;
    }
    return std::nullopt;
  };
  const auto law = get(hf::kLaw);
  if (!law) return std::nullopt;
  haptics::Cue c;
  c.law = static_cast<haptics::Law>(static_cast<int>(*law));
  c.axes = {get(hf::kCueRoll).value_or(0.0), get(hf::kCuePitch).value_or(0.0),
            get(hf::kCueThrottle).value_or(0.0)};
  c.stiffness = {get(hf::kStiffnessRoll).value_or(0.0), get(hf::kStiffnessPitch).value_or(0.0),
                 get(hf::kStiffnessThrottle).value_or(0.0)};
  c.vibration = get(hf::kVibration).value_or(0.0);
  c.intensity = get(hf::kIntensity).value_or(0.0);
  c.saturated = get(hf::kSaturated).value_or(0.0) != 0.0;
  c.active = c.intensity > 0.0;
  return c;
}

std::optional<haptics::CueStats> cueStats(const recordings::Session& s) {
  std::vector<haptics::CueSample> samples;
  samples.reserve(s.frames.size());
  for (const auto& f : s.frames) {
    const auto c = recordedCue(f);
    if (!c) continue;
    samples.push_back({c->axes, c->intensity, c->saturated});
  }
  if (samples.empty()) return std::nullopt;
  return haptics::cueStatistics(samples, 1.0 / s.scenario.control_hz);
}

std::string cueStatsTable(const std::vector<SessionCueStats>& sessions) {
  std::string out;
  char line[512];
  for (const auto& row : sessions) {
    const std::string& path = row.path;
    const haptics::CueStats* st = &row.stats;
    if (out.empty()) {
      out =
          "\nhaptic cues (full scale; axes roll / pitch / throttle)\n"
          "session                         law        mean|cue|           max|cue|            intensity "
          "mean/max  active s  saturated s  sign reversals r/p/t\n";
    }
    std::snprintf(line, sizeof line,
                  "%-31s %-10s %.3f/%.3f/%.3f   %.3f/%.3f/%.3f   %.3f/%.3f         %8.2f  %11.2f  %d/%d/%d\n",
                  path.substr(path.size() > 31 ? path.size() - 31 : 0).c_str(), row.law.c_str(),
                  st->mean_abs[0], st->mean_abs[1], st->mean_abs[2], st->max_abs[0], st->max_abs[1],
                  st->max_abs[2], st->mean_intensity, st->max_intensity, st->time_active_s,
                  st->time_saturated_s, st->sign_reversals[0], st->sign_reversals[1], st->sign_reversals[2]);
    out += line;
  }
  return out;
}

}  // namespace pav::trainer
