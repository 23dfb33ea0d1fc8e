#include "trainer/session/assist.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>

#include "avoidance/filter.hpp"
#include "avoidance/improved.hpp"

namespace pav::trainer {
namespace {

namespace ev = recordings::events;

vehicle::Command assistCommand(const avoidance::Correction& c) {
  vehicle::Command a;
  a.roll_rad = c.roll;
  a.pitch_rad = c.pitch;
  a.yaw_rate_radps = 0.0;  // the field never turns the vehicle
  a.thrust_n = c.thrust;
  return a;
}

/// assist.mode = paper: eq 13 over the reading, eq 14 on its force; the correction added as it is.
class PaperAssist final : public Assist {
 public:
  explicit PaperAssist(const recordings::Scenario& sc) : sc_(sc) {}
  void sense(const TickContext& ctx, TickData& d) override {
    const Eigen::Vector3d v_WB_B = ctx.state.q_WB.conjugate() * ctx.state.v_WB_W;
    d.cloud = fieldFromReading(sc_.field, d.reading, v_WB_B);
    d.correction = avoidance::convert(sc_.converter, d.cloud.force_total_B);
  }
  void correct(const TickContext&, bool assist_on, bool, TickData& d, recordings::Frame&) override {
    if (assist_on) d.assist = assistCommand(d.correction);
  }

 private:
  const recordings::Scenario& sc_;
};

/// assist.mode = improved: the improved field (its memory lives for the session), eq 14, then the authority
/// rule on the pilot's command.
class ImprovedStage final : public Assist {
 public:
  explicit ImprovedStage(const recordings::Scenario& sc)
      : sc_(sc),
        improved_(sc.field, sc.converter, sc.improved, sc.vehicle.arm_radius_m,
                  sc.vehicle.mass_kg * sc.vehicle.gravity_mps2) {}
  void sense(const TickContext& ctx, TickData& d) override {
    const vehicle::VehicleState& s = ctx.state;
    d.cloud = improved_.update(d.reading.points_B, d.reading.velocities_B, d.reading.valid, s.p_WB, s.q_WB,
                               s.v_WB_W, ctx.t_s);
    d.correction = avoidance::convert(sc_.converter, d.cloud.force_total_B);
  }
  void correct(const TickContext&, bool assist_on, bool has_pilot, TickData& d, recordings::Frame&) override {
    if (!assist_on) return;
    const vehicle::Command& p = d.pilot.command;
    d.assist = assistCommand(
        has_pilot ? improved_.authority(d.correction, p.roll_rad, p.pitch_rad, p.thrust_n) : d.correction);
  }
  void record(const TickContext&, recordings::Frame& f, EventSink&) override {
    f.extra.push_back({"assist.n_memory", static_cast<double>(improved_.last().n_memory)});
    f.extra.push_back({"assist.authority", improved_.last().authority});
    if (sc_.improved.ground.on) f.extra.push_back({"assist.ground", improved_.last().ground});
  }

 private:
  const recordings::Scenario& sc_;
  avoidance::ImprovedAssist improved_;
};

avoidance::SafetyFilter makeFilter(const recordings::Scenario& sc, const World& world) {
  const avoidance::FilterVehicle fv{sc.vehicle.arm_radius_m, sc.vehicle.mass_kg, sc.vehicle.gravity_mps2,
                                    sc.vehicle.limits.max_tilt_rad, sc.vehicle.limits.max_thrust_n};
  avoidance::FilterParams fp = sc.filter;
  // At least the lattice's coverage radius, and the sampled obstacles' measured one (docs/field.md, A1).
  fp.margin_m = std::max(recordings::filterMargin_m(sc), sampledCoverage_m(world));
  // A camera sensor sees only its frustum.
  return avoidance::SafetyFilter(fp, fv, sc.field, sc.converter,
                                 sc.sensor.type != recordings::SensorSpec::Type::kPoints,
                                 1.0 / sc.control_hz);
}

/// assist.mode = filter: the safety filter's constraints from the reading, then the pilot's command made
/// safe (zero correction where it is). Records its activity and its assumptions' breaches.
class FilterStage final : public Assist {
 public:
  FilterStage(const recordings::Scenario& sc, const World& world) : filter_(makeFilter(sc, world)) {}
  void sense(const TickContext& ctx, TickData& d) override {
    const vehicle::VehicleState& s = ctx.state;
    filter_.update(d.reading.points_B, d.reading.velocities_B, d.reading.valid, s.p_WB, s.q_WB, s.v_WB_W);
    d.cloud = filterCloud(filter_.last());
  }
  void correct(const TickContext&, bool assist_on, bool has_pilot, TickData& d,
               recordings::Frame& f) override {
    if (!has_pilot) {
      if (assist_on) d.assist = assistCommand(d.correction);
      return;
    }
    const vehicle::Command& p = d.pilot.command;
    const avoidance::Correction c =
        assist_on ? filter_.filter(p.roll_rad, p.pitch_rad, p.thrust_n) : avoidance::Correction{};
    force_B_ = c.force_capped_B;
    d.correction = c;
    f.F_rep_B = c.force_capped_B;  // the filter's correction as eq 14's force: what the cues render
    f.F_capped_B = c.force_capped_B;
    if (assist_on) d.assist = assistCommand(c);
  }
  void record(const TickContext&, recordings::Frame& f, EventSink& events) override {
    const avoidance::FilterTick& ft = filter_.last();
    f.extra.push_back({"filter.active", static_cast<double>(ft.n_active)});
    f.extra.push_back({"filter.changed", ft.changed ? 1.0 : 0.0});
    f.extra.push_back(
        {"filter.barrier", std::isfinite(ft.barrier_m) ? std::optional<double>(ft.barrier_m) : std::nullopt});
    if (breach_.update(ft.barrier_m < -1e-3))
      events.emit(breach_.on ? ev::kFilterBreach : ev::kFilterClear, breachText(ft));
    if (infeasible_.update(!ft.feasible)) {
      events.emit(infeasible_.on ? ev::kFilterInfeasible : ev::kFilterFeasible,
                  infeasible_.on ? "no command meets every bound: braking against the motion"
                                 : "the bounds can be met again");
    }
  }

 private:
  // What the frame and the cues read of a filter tick, in the field's terms: the points used, those that bind
  // (the "set" of the filter), the nearest, and the last tick's correction as the force.
  avoidance::CloudField filterCloud(const avoidance::FilterTick& ft) const {
    avoidance::CloudField c;
    c.n_points = ft.n_points;
    c.n_nonfinite = ft.n_nonfinite;
    c.n_in_set = ft.n_sensed;
    c.closest_m = ft.nearest_m;
    c.force_total_B = force_B_;
    return c;
  }
  std::string breachText(const avoidance::FilterTick& ft) const {
    char text[200];
    if (breach_.on) {
      std::snprintf(text, sizeof text,
                    "a %s point %.2f m from the centre, closing at %.2f m/s, is %.2f m inside the braking "
                    "barrier: outside the guarantee's assumptions",
                    ft.barrier_moving ? "moving" : "static", ft.barrier_range_m, ft.barrier_closing_mps,
                    -ft.barrier_m);
    } else {
      std::snprintf(text, sizeof text, "every barrier met again");
    }
    return text;
  }

  avoidance::SafetyFilter filter_;
  Eigen::Vector3d force_B_ = Eigen::Vector3d::Zero();  // the last correction (eq 14 units)
  Latch breach_, infeasible_;
};

}  // namespace

avoidance::CloudField fieldFromReading(const avoidance::FieldParams& field, const SensorReading& reading,
                                       const Eigen::Vector3d& v_WB_B) {
  if (!reading.valid) {
    avoidance::CloudField none;
    none.closest_m = std::numeric_limits<double>::infinity();
    return none;
  }
  return reading.velocities_B.empty()
             ? avoidance::cloudField(field, reading.points_B, v_WB_B)
             : avoidance::cloudField(field, reading.points_B, v_WB_B, reading.velocities_B);
}

std::unique_ptr<Assist> makeAssist(const recordings::Scenario& sc, const World& world) {
  switch (sc.assist_mode) {
    case avoidance::AssistMode::kImproved:
      return std::make_unique<ImprovedStage>(sc);
    case avoidance::AssistMode::kFilter:
      return std::make_unique<FilterStage>(sc, world);
    case avoidance::AssistMode::kPaper:
      break;
  }
  return std::make_unique<PaperAssist>(sc);
}

}  // namespace pav::trainer
