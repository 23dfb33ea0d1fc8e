// What the view draws into the scene in world coordinates, over the rendered boxes (through pav_render's GL
// drawing, trainer/render/gl/overlay.hpp): the airspace (corridors, gates, geofences, vertiports), the
// vehicle's model and the assist force's arrow. Internal to pav_view.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>

#include "recordings/scenario/scenario.hpp"
#include "trainer/view/hud.hpp"

namespace pav::trainer {

/// Corridors (edges and a faint floor), gates (the next one bold green, passed ones grey), the geofences
/// active at the state's time, vertiports (the destination's H amber).
void drawAirspace(const recordings::AirspaceSpec& airspace, const HudState& st);

/// A quad-X at the pose: body, two arms, four rotors, the front arms red (FLU body frame).
void drawVehicle(const recordings::Scenario& sc, const Eigen::Vector3d& p_WB, const Eigen::Quaterniond& q_WB);

/// Whether the assist force is shown: the converter's output is non-zero (above its dead-band) and the
/// assist is on.
bool forceShown(const recordings::Scenario& sc, const HudState& st);

/// The assist force as a 3-D arrow at the vehicle (in first person 1.5 m ahead of the eye), in the world
/// with its lift: 3 m at F_max, drawn over everything, yellow on a black outline, its width scaled to an
/// image height_px tall. Returns its tip; none when it is not shown.
std::optional<Eigen::Vector3d> drawForce(const recordings::Scenario& sc, const HudState& st,
                                         const Eigen::Quaterniond& q_WB, int height_px);

}  // namespace pav::trainer
