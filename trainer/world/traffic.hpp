// Traffic of a scenario, compiled: the explicit PAVs and the airways' flows (drawn from the seed) as routes,
// and a route as a timed motion script (the moving-obstacle machinery: kinematic bodies, true velocities).
#pragma once

#include <vector>

#include "recordings/scenario/scenario.hpp"
#include "trainer/world/world.hpp"

namespace pav::trainer {

/// Every traffic PAV: the explicit ones, then each flow's in spawn order. A flow flies its airway's polyline
/// (reversed if asked) on the centreline at the middle of the band of each leg's heading layer (the airway's
/// band without layers); spawn times first + i interval +- jitter and speeds speed +- speed_jitter are drawn
/// uniformly from the scenario's and the traffic's seeds (pinned sampler).
std::vector<recordings::TrafficPavSpec> trafficPavs(const recordings::Scenario& scenario);

/// The motion of a PAV: waypoints at the times its legs' speeds give from spawn (a route of sharp corners),
/// or its path of legs and fly-by / fly-over turns (recordings/scenario/traffic_path.hpp); active from spawn
/// to the end of its route, parked (index-th slot far below the ground) outside that.
MotionScript trafficMotion(const recordings::TrafficPavSpec& pav, std::size_t index);

}  // namespace pav::trainer
