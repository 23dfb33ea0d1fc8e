#include "trainer/world/traffic.hpp"

#include <algorithm>
#include <memory>

#include "core/random.hpp"
#include "recordings/scenario/airspace_geometry.hpp"
#include "recordings/scenario/traffic_path.hpp"

namespace pav::trainer {

std::vector<recordings::TrafficPavSpec> trafficPavs(const recordings::Scenario& sc) {
  std::vector<recordings::TrafficPavSpec> out = sc.traffic.pavs;
  core::Rng rng(core::mixSeed(sc.seed, sc.traffic.seed));
  for (const auto& flow : sc.traffic.flows) {
    const recordings::AirwaySpec* way = nullptr;
    for (const auto& w : sc.airspace.airways) {
      if (w.name == flow.airway) way = &w;
    }
    if (!way) continue;  // validate(Scenario) refuses it
    std::vector<Eigen::Vector2d> line = way->polyline_W;
    if (flow.reverse) std::reverse(line.begin(), line.end());
    // Each leg at the middle of its heading's band; a vertex takes the altitude of the leg leaving it.
    std::vector<double> z(line.size());
    for (std::size_t k = 0; k + 1 < line.size(); ++k) {
      const Eigen::Vector2d dir = line[k + 1] - line[k];
      double lo = way->floor_m, hi = way->ceiling_m;
      for (const auto& l : sc.airspace.layers) {
        if (!recordings::inHeadingBand(recordings::compassHeadingDeg(dir), l.heading_from_deg,
                                       l.heading_to_deg))
          continue;
        lo = std::max(lo, l.floor_m);
        hi = std::min(hi, l.ceiling_m);
        break;
      }
      z[k] = 0.5 * (lo + hi);
    }
    z.back() = z[line.size() - 2];
    for (int i = 0; i < flow.count; ++i) {
      recordings::TrafficPavSpec p;
      p.id = flow.first_id + i;
      p.spawn_t_s = flow.first_t_s + i * flow.interval_s + rng.uniform(-flow.jitter_s, flow.jitter_s);
      const double speed = flow.speed_mps + rng.uniform(-flow.speed_jitter_mps, flow.speed_jitter_mps);
      for (std::size_t k = 0; k < line.size(); ++k)
        p.route.push_back({Eigen::Vector3d(line[k].x(), line[k].y(), z[k]), speed, flow.turn});
      out.push_back(p);
    }
  }
  return out;
}

MotionScript trafficMotion(const recordings::TrafficPavSpec& p, std::size_t index) {
  MotionScript m;
  m.parked_W = Eigen::Vector3d(0.0, 0.0, -1e4 - 10.0 * static_cast<double>(index));
  if (recordings::hasTurns(p)) {
    // Validated by the reader: the turns fit their legs.
    auto path = std::make_shared<recordings::TrafficPath>(
        recordings::trafficPath(p, "traffic.pav " + std::to_string(p.id)));
    m.center_W = p.route.front().p_W;
    m.active_from_s = path->t_begin_s;
    m.active_until_s = path->t_end_s;
    m.path = std::move(path);
    return m;
  }
  double t = p.spawn_t_s;
  m.waypoints.push_back({t, p.route.front().p_W});
  for (std::size_t k = 1; k < p.route.size(); ++k) {
    t += (p.route[k].p_W - p.route[k - 1].p_W).norm() / p.route[k].speed_mps;
    m.waypoints.push_back({t, p.route[k].p_W});
  }
  m.center_W = p.route.front().p_W;
  m.active_from_s = p.spawn_t_s;
  m.active_until_s = t;
  m.parked_W = Eigen::Vector3d(0.0, 0.0, -1e4 - 10.0 * static_cast<double>(index));
  return m;
}

}  // namespace pav::trainer
