// The HUD over the scene, in pixels (x right, y down), a function a panel: heading tape, speed and altitude,
// the stick panels, the assist force's readout, the corridor's band, the radar, the status column, the task
// band, the warnings, the instructor's timeline and the artificial horizon. Shapes through pav_render's GL
// drawing (trainer/render/gl/overlay.hpp), text queued on a HudText. Internal to pav_view.
#pragma once

#include <Eigen/Core>
#include <optional>

#include "avoidance/camera.hpp"
#include "recordings/scenario/scenario.hpp"
#include "trainer/view/hud.hpp"
#include "trainer/view/hud_text.hpp"
#include "trainer/world/world.hpp"

namespace pav::trainer {

/// What a HUD frame is drawn from besides the state.
struct HudView {
  const recordings::Scenario& sc;
  const World& world;                        // its traffic, on the radar
  const avoidance::PinholeCamera& camera;    // the image's size, and the focal length for the pitch ladder
  HudText& text;                             // where the HUD's strings go
  double horizon_y = 0.0;                    // where the camera draws the horizon (image y)
  std::optional<Eigen::Vector2d> force_tip;  // the assist arrow's tip in the image; none: not drawn
};

/// The whole HUD, drawn inside the renderer's overlay after the scene's marks.
void drawHud(const HudView& view, const HudState& st);

}  // namespace pav::trainer
