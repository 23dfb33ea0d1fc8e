#include "trainer/session/sagat_probes.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "core/units.hpp"
#include "recordings/scenario/airspace_geometry.hpp"
#include "recordings/scenario/polygon.hpp"

namespace pav::trainer {
namespace {

using recordings::SagatQuery;
using recordings::SagatTruth;

struct Nearest {
  double distance = std::numeric_limits<double>::infinity();
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  void offer(const Eigen::Vector3d& p_W, const Eigen::Vector3d& q) {
    const double d = (q - p_W).norm();
    if (d < distance) {
      distance = d;
      point = q;
    }
  }
};

Eigen::Vector3d closestOnBox(const Eigen::Vector3d& center, const Eigen::Vector3d& size,
                             const Eigen::Vector3d& p) {
  const Eigen::Vector3d half = 0.5 * size;
  return p.cwiseMax(center - half).cwiseMin(center + half);
}

// The nearest point of a solid prism: inside it, p itself; over or under its footprint, straight up or
// down; else the footprint's nearest boundary point at p's height clamped to the prism's.
Eigen::Vector3d closestOnPrism(const Prism& pr, const Eigen::Vector3d& p) {
  const Eigen::Vector2d xy = p.head<2>();
  const double z = std::clamp(p.z(), pr.base_m, pr.top_m);
  if (recordings::insidePolygon(pr.footprint_W, xy)) return {xy.x(), xy.y(), z};
  Eigen::Vector2d best = pr.footprint_W.front();
  double best_d = std::numeric_limits<double>::infinity();
  const std::size_t n = pr.footprint_W.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d& a = pr.footprint_W[i];
    const Eigen::Vector2d& b = pr.footprint_W[(i + 1) % n];
    const Eigen::Vector2d ab = b - a;
    const double len2 = ab.squaredNorm();
    const double u = len2 > 0 ? std::clamp((xy - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
    const Eigen::Vector2d q = a + u * ab;
    if ((q - xy).norm() < best_d) {
      best_d = (q - xy).norm();
      best = q;
    }
  }
  return {best.x(), best.y(), z};
}

Nearest nearestObstacle(const World& world, double t, const Eigen::Vector3d& p) {
  Nearest n;
  for (std::size_t k = 0; k < world.objects.size(); ++k) {
    if (world.isTraffic(k)) continue;
    const WorldObject& obj = world.objects[k];
    if (obj.prism >= 0) {
      n.offer(p, closestOnPrism(world.prisms[static_cast<std::size_t>(obj.prism)], p));
    } else if (obj.moving()) {
      const Eigen::Vector3d c = poseAt(world, k, t).p_W;
      for (std::size_t i = obj.boxes.first; i < obj.boxes.first + obj.boxes.count; ++i) {
        const MovingBox& m = world.moving_boxes[i];
        n.offer(p, closestOnBox(c + m.offset_m, m.size_m, p));
      }
    } else {
      for (std::size_t i = obj.boxes.first; i < obj.boxes.first + obj.boxes.count; ++i)
        n.offer(p, closestOnBox(world.boxes[i].center_W, world.boxes[i].size_m, p));
    }
  }
  return n;
}

Nearest nearestTraffic(const World& world, double t, const Eigen::Vector3d& p) {
  Nearest n;
  for (std::size_t k = world.traffic.first; k < world.traffic.first + world.traffic.count; ++k) {
    const MotionScript& m = world.objects[k].motion;
    if (t >= m.active_from_s && t < m.active_until_s) n.offer(p, poseAt(world, k, t).p_W);
  }
  return n;
}

// Where q lies from p for a vehicle with this yaw: distance, and the bearing clockwise from the nose seen
// from above (none when q is steeply above or below).
SagatTruth located(const Nearest& n, const Eigen::Vector3d& p, double yaw, bool with_bearing) {
  SagatTruth t;
  if (!(n.distance <= recordings::kSagatRange_m)) return t;
  t.distance_m = n.distance;
  if (!with_bearing) return t;
  const Eigen::Vector3d d = n.point - p;
  const double horizontal = d.head<2>().norm();
  const double elevation = std::atan2(std::abs(d.z()), horizontal) * 180.0 / core::kPi;
  if (horizontal <= 0.0 || elevation > recordings::kSagatMaxElevation_deg) return t;
  const double ccw = std::atan2(d.y(), d.x()) - yaw;  // counter-clockwise from the nose
  double b = std::fmod(-ccw * 180.0 / core::kPi, 360.0);
  if (b < 0) b += 360.0;
  if (b >= 360.0) b = 0.0;
  t.bearing_deg = b;
  return t;
}

// The next gate by the HUD's count: the first in the route's order numbered at least next_gate.
std::optional<recordings::GateSpec> nextGate(const recordings::Scenario& sc, std::int64_t next_gate) {
  for (const auto& g : recordings::gatesInOrder(sc.airspace))
    if (g.order >= next_gate) return g;
  return std::nullopt;
}

double yawOf(const Eigen::Quaterniond& q) {
  const Eigen::Matrix3d r = q.normalized().toRotationMatrix();
  return std::atan2(r(1, 0), r(0, 0));
}

std::string itemWord(const recordings::SagatItem& it) {
  return std::string(recordings::sagatQueryKey(it.query)) +
         (recordings::sagatCorrect(it) ? " right" : " wrong");
}

}  // namespace

SagatTruth sagatTruth(SagatQuery q, const World& world, const recordings::Scenario& sc, double t,
                      const Eigen::Vector3d& p, double yaw, std::int64_t next_gate) {
  switch (q) {
    case SagatQuery::kObstacle:
      return located(nearestObstacle(world, t, p), p, yaw, true);
    case SagatQuery::kTraffic:
      return located(nearestTraffic(world, t, p), p, yaw, true);
    case SagatQuery::kGate: {
      Nearest n;
      if (const auto g = nextGate(sc, next_gate)) n.offer(p, g->center_W);
      return located(n, p, yaw, false);
    }
    case SagatQuery::kAltitude: {
      Nearest n;
      n.offer(p, {p.x(), p.y(), 0.0});
      return located(n, p, yaw, false);
    }
  }
  return {};
}

std::vector<SagatQuery> sagatQueriesFor(const recordings::SagatPlan& plan, const recordings::Scenario& sc,
                                        const World& world) {
  const bool traffic = world.traffic.count > 0;
  const bool gates = !recordings::gatesInOrder(sc.airspace).empty();
  std::vector<SagatQuery> all;
  for (std::size_t i = 0; i < recordings::kSagatQueries; ++i) {
    const auto q = static_cast<SagatQuery>(i);
    if ((q == SagatQuery::kTraffic && !traffic) || (q == SagatQuery::kGate && !gates)) continue;
    if (plan.queries.empty() || std::find(plan.queries.begin(), plan.queries.end(), q) != plan.queries.end())
      all.push_back(q);
  }
  return all;
}

SagatProbes::SagatProbes(std::vector<double> times_s, std::vector<SagatQuery> queries,
                         const recordings::Scenario& scenario, const World& world, SagatAnswerer& answerer)
    : times_(std::move(times_s)),
      queries_(std::move(queries)),
      scenario_(scenario),
      world_(world),
      answerer_(answerer),
      window_(static_cast<std::size_t>(std::max(1.0, std::round(5.0 * scenario.control_hz)))) {
  sagat_.source = answerer.source();
}

void SagatProbes::beforeControl(const TickContext& ctx) {
  while (next_ < times_.size() && ctx.t_s >= times_[next_] - 1e-9) {
    const auto& st = ctx.state;
    const double yaw = yawOf(st.q_WB);
    SagatAsk ask;
    ask.index = static_cast<int>(next_);
    ask.count = static_cast<int>(times_.size());
    ask.t_s = ctx.t_s;
    for (const auto q : queries_) {
      const auto truth = sagatTruth(q, world_, scenario_, ctx.t_s, st.p_WB, yaw, next_gate_);
      if (q == SagatQuery::kGate && !truth.distance_m) continue;  // every gate flown: nothing to ask
      ask.queries.push_back(q);
      ask.truth.push_back(truth);
    }
    double assist = 0, pilot = 0;
    for (const auto& [a, p] : window_) {
      assist += a;
      pilot += p;
    }
    ask.recent_assist_share = assist + pilot > 0 ? assist / (assist + pilot) : 0.0;
    ask.speed_mps = st.v_WB_W.allFinite() ? st.v_WB_W.norm() : 0.0;
    // The simulation waits here: no time passes until the answerer returns.
    const auto answers = answerer_.answer(ask);
    recordings::SagatProbe probe;
    probe.tick = ctx.tick;
    probe.t_s = ctx.t_s;
    for (std::size_t i = 0; i < ask.queries.size(); ++i) {
      recordings::SagatItem it;
      it.query = ask.queries[i];
      it.truth = ask.truth[i];
      if (answers && i < answers->size()) it.answer = (*answers)[i];
      probe.items.push_back(it);
    }
    sagat_.probes.push_back(std::move(probe));
    ++next_;
    ++unreported_;
  }
}

void SagatProbes::afterControl(const TickContext&, const TickData&, recordings::Frame& f, EventSink& events) {
  window_[ring_at_] = {std::abs(f.avoidance.roll_rad) + std::abs(f.avoidance.pitch_rad),
                       std::abs(f.pilot.roll_rad) + std::abs(f.pilot.pitch_rad)};
  if (!std::isfinite(window_[ring_at_].first) || !std::isfinite(window_[ring_at_].second))
    window_[ring_at_] = {0.0, 0.0};
  ring_at_ = (ring_at_ + 1) % window_.size();
  for (; unreported_ > 0; --unreported_) {
    const std::size_t k = sagat_.probes.size() - unreported_;
    events.emit("sagat_probe", sagatProbeDetail(k, sagat_.probes[k]));
  }
}

std::string sagatProbeDetail(std::size_t k, const recordings::SagatProbe& p) {
  std::size_t right = 0;
  std::string words;
  for (const auto& it : p.items) {
    right += recordings::sagatCorrect(it) ? 1 : 0;
    words += (words.empty() ? "" : ", ") + itemWord(it);
  }
  char head[120];
  std::snprintf(head, sizeof head, "probe %zu at %.2f s: %zu of %zu right", k + 1, p.t_s, right,
                p.items.size());
  return std::string(head) + (words.empty() ? "" : " (" + words + ")");
}

void RecordedSagat::afterControl(const TickContext& ctx, const TickData&, recordings::Frame&,
                                 EventSink& events) {
  for (; next_ < sagat_.probes.size() && sagat_.probes[next_].tick <= ctx.tick; ++next_)
    events.emit("sagat_probe", sagatProbeDetail(next_, sagat_.probes[next_]));
}

void SagatProbes::onEvent(const recordings::Event& e) {
  if (const auto order = recordings::gateOrderOfEvent(e))
    next_gate_ = std::max<std::int64_t>(next_gate_, *order + 1);
}

ModelSagatAnswerer::ModelSagatAnswerer(recordings::SagatModelInput input) : input_(std::move(input)) {}

std::optional<std::vector<recordings::SagatAnswer>> ModelSagatAnswerer::answer(const SagatAsk& ask) {
  std::vector<recordings::SagatAnswer> out;
  for (std::size_t i = 0; i < ask.queries.size(); ++i) {
    recordings::SagatSituation s;
    s.query = ask.queries[i];
    s.truth = ask.truth[i];
    s.probe = ask.index;
    s.recent_assist_share = ask.recent_assist_share;
    s.speed_mps = ask.speed_mps;
    out.push_back(recordings::simulatedSagatAnswer(input_, s));
  }
  return out;
}

}  // namespace pav::trainer
