#include "trainer/session/airspace_monitor.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <string>

namespace pav::trainer {
namespace {

namespace ev = recordings::events;

std::string fmt(const char* pattern, double a, double b = 0.0, double c = 0.0) {
  char buf[160];
  std::snprintf(buf, sizeof buf, pattern, a, b, c);
  return buf;
}

}  // namespace

bool hasAirspace(const recordings::Scenario& sc) {
  return !sc.airspace.empty() || !sc.traffic.empty();
}

AirspaceMonitor::AirspaceMonitor(const recordings::Scenario& sc, const World& world)
    : scenario_(sc),
      world_(world),
      gates_(recordings::gatesInOrder(sc.airspace)),
      gate_state_(gates_.size(), GateState::kPending),
      in_fence_(sc.airspace.geofences.size(), false),
      in_los_(world.traffic.count, false),
      in_conflict_(world.traffic.count, false),
      pads_(sc.airspace, 1.0 / sc.control_hz) {}

void AirspaceMonitor::afterControl(const TickContext& ctx, const TickData&, recordings::Frame& f,
                                   EventSink& events) {
  if (!ctx.state.p_WB.allFinite() || !ctx.state.v_WB_W.allFinite()) return;  // nothing to say of a lost state
  checkAirways(ctx, f, events);
  if (!first_) checkGates(ctx, events);
  checkGeofences(ctx, f, events);
  checkTraffic(ctx, f, events);
  checkPads(ctx, events);
  last_p_W_ = ctx.state.p_WB;
  first_ = false;
}

void AirspaceMonitor::checkAirways(const TickContext& ctx, recordings::Frame& f, EventSink& events) {
  const auto& a = scenario_.airspace;
  if (a.airways.empty()) return;
  const auto fix = recordings::airspaceFix(a, ctx.state.p_WB, ctx.state.v_WB_W);
  f.extra.push_back({"airway.deviation", fix.fix.deviation_m});
  const bool inside = fix.fix.deviation_m == 0.0;
  const std::string name = a.airways[static_cast<std::size_t>(fix.airway)].name;
  if (inside != in_airway_) {
    in_airway_ = inside;
    events.emit(inside ? ev::kAirwayEnter : ev::kAirwayExit,
                inside ? "into " + name + fmt(" (band %.1f-%.1f m)", fix.fix.floor_m, fix.fix.ceiling_m)
                       : "out of " + name +
                             fmt(" by %.2f m (lateral %.2f m from the centreline, altitude %.2f m)",
                                 fix.fix.deviation_m, fix.fix.lateral_m, ctx.state.p_WB.z()));
  }
  const bool wrong = inside && fix.fix.wrong_way;
  if (wrong && !wrong_way_) events.emit(ev::kWrongWay, name + " is one-way: flown against its direction");
  wrong_way_ = wrong;
  const double limit = a.airways[static_cast<std::size_t>(fix.airway)].speed_limit_mps;
  const double speed = ctx.state.v_WB_W.norm();
  const bool fast = inside && limit > 0.0 && speed > limit;
  if (fast && !speeding_) events.emit(ev::kSpeeding, name + fmt(": %.2f m/s, limit %.2f m/s", speed, limit));
  speeding_ = fast;
}

void AirspaceMonitor::checkGates(const TickContext& ctx, EventSink& events) {
  for (std::size_t i = 0; i < gates_.size(); ++i) {
    if (gate_state_[i] == GateState::kPassed) continue;
    const auto& g = gates_[i];
    const auto c = recordings::gateCrossing(g, last_p_W_, ctx.state.p_WB);
    if (!c.crossed) continue;
    if (!c.inside) {
      // Only a crossing near the gate is a miss: its plane extends through the whole city.
      if (gate_state_[i] == GateState::kPending && std::abs(c.lateral_m) <= 3.0 * g.size_m.x() &&
          std::abs(c.vertical_m) <= 3.0 * g.size_m.y()) {
        gate_state_[i] = GateState::kMissed;
        events.emit(ev::kGateMissed, "gate " + std::to_string(g.order) +
                                         fmt(": crossed outside it, %.2f m right and %.2f m above its centre",
                                             c.lateral_m, c.vertical_m));
      }
      continue;
    }
    bool in_order = true;
    for (std::size_t k = 0; k < i; ++k) {
      if (gate_state_[k] == GateState::kPassed) continue;
      in_order = false;
      if (gate_state_[k] == GateState::kPending) {
        gate_state_[k] = GateState::kMissed;
        events.emit(ev::kGateMissed, "gate " + std::to_string(gates_[k].order) + ": skipped (gate " +
                                         std::to_string(g.order) + " passed first)");
      }
    }
    gate_state_[i] = GateState::kPassed;
    events.emit(ev::kGate, "gate " + std::to_string(g.order) +
                               (in_order ? " passed in order" : " passed out of order") +
                               fmt(", %.2f m right and %.2f m above its centre", c.lateral_m, c.vertical_m));
  }
}

void AirspaceMonitor::checkGeofences(const TickContext& ctx, recordings::Frame& f, EventSink& events) {
  const auto& fences = scenario_.airspace.geofences;
  if (fences.empty()) return;
  double deepest = 0.0;
  for (std::size_t i = 0; i < fences.size(); ++i) {
    const double depth = recordings::geofenceDepth(fences[i], ctx.state.p_WB, ctx.t_s);
    deepest = std::max(deepest, depth);
    const bool inside = depth > 0.0;
    if (inside != in_fence_[i]) {
      in_fence_[i] = inside;
      events.emit(
          inside ? ev::kGeofence : ev::kGeofenceExit,
          (inside ? "into " : "out of ") + fences[i].name + (inside ? fmt(", %.2f m deep", depth) : ""));
    }
  }
  f.extra.push_back({"geofence.depth", deepest});
}

void AirspaceMonitor::checkTraffic(const TickContext& ctx, recordings::Frame& f, EventSink& events) {
  if (world_.traffic.count == 0) return;
  const auto& sep = scenario_.airspace.separation;
  const Eigen::Vector3d& p = ctx.state.p_WB;
  const Eigen::Vector3d& v = ctx.state.v_WB_W;
  const TrafficIndex& index = world_.traffic_index;
  const auto active = [&](std::size_t k) {
    const MotionScript& m = world_.objects[k].motion;
    return ctx.t_s >= m.active_from_s && ctx.t_s < m.active_until_s;
  };
  // The nearest active PAV, centre to centre.
  const double inf = std::numeric_limits<double>::infinity();
  const double nearest = index.nearest(
      ctx.t_s, p,
      [&](std::uint32_t k) { return active(k) ? (poseAt(world_, k, ctx.t_s).p_W - p).norm() : inf; }, inf);
  // A loss is within the protected cylinder's corner, sqrt(S_h^2 + S_v^2); a conflict at most look-ahead
  // times the closing speed farther: only the PAVs the index puts that near (and those in a loss or conflict
  // at the last tick, to end it) are looked at, in the world's order.
  const double reach =
      std::hypot(sep.horizontal_m, sep.vertical_m) + sep.lookahead_s * (index.maxSpeed() + v.norm()) + 1.0;
  index.within(ctx.t_s, p, reach, near_);
  for (const std::uint32_t k : flagged_) near_.push_back(k);
  std::sort(near_.begin(), near_.end());
  near_.erase(std::unique(near_.begin(), near_.end()), near_.end());
  flagged_.clear();
  double worst = 0.0;
  for (const std::uint32_t k : near_) {
    const std::size_t i = k - world_.traffic.first;
    const WorldObject& obj = world_.objects[k];
    bool los = false, conflict = false;
    double dist = 0.0;
    if (active(k)) {
      const ObjectPose pose = poseAt(world_, k, ctx.t_s);
      const Eigen::Vector3d d = pose.p_W - p;
      const double dh = d.head<2>().norm(), dv = std::abs(d.z());
      dist = d.norm();
      // Metropolis' intrusion: how far into the protected cylinder, the lesser of the two axes' shares.
      const double intrusion = std::min(1.0 - dh / sep.horizontal_m, 1.0 - dv / sep.vertical_m);
      los = intrusion > 0.0;
      if (los) worst = std::max(worst, intrusion);
      // Conflict: straight lines at the current velocities bring both within the minima inside the
      // look-ahead.
      const Eigen::Vector3d dvel = pose.v_W - v;
      const double a2 = dvel.head<2>().squaredNorm();
      const double t_cpa =
          a2 > 1e-12 ? std::clamp(-d.head<2>().dot(dvel.head<2>()) / a2, 0.0, sep.lookahead_s) : 0.0;
      const Eigen::Vector3d at = d + t_cpa * dvel;
      conflict = !los && at.head<2>().norm() < sep.horizontal_m && std::abs(at.z()) < sep.vertical_m;
    }
    if (los != in_los_[i]) {
      in_los_[i] = los;
      events.emit(los ? ev::kLosStart : ev::kLosEnd,
                  "PAV " + std::to_string(obj.id) + (los ? fmt(": %.2f m apart", dist) : ""));
    }
    if (conflict && !in_conflict_[i])
      events.emit(ev::kConflict, "PAV " + std::to_string(obj.id) + ": predicted loss of separation");
    in_conflict_[i] = conflict;
    if (los || conflict) flagged_.push_back(k);
  }
  f.extra.push_back(
      {"traffic.separation", std::isfinite(nearest) ? std::optional<double>(nearest) : std::nullopt});
  f.extra.push_back({"traffic.intrusion", worst});
}

void AirspaceMonitor::checkPads(const TickContext& ctx, EventSink& events) {
  if (scenario_.airspace.vertiports.empty()) return;
  if (const auto e = pads_.update(ctx.state.p_WB, ctx.state.v_WB_W)) events.emit(e->type, e->detail);
}

}  // namespace pav::trainer
