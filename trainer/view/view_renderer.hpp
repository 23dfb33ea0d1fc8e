// A person's view of a session: the scene in colour from a chase, first-person or top-down camera, the
// airspace (corridors, gates, geofences), the vehicle as a small model, traffic, and the HUD over it. Drawn
// offscreen with OSMesa through the camera sensors' own scene code (trainer/render: Renderer::renderColour),
// so the live window and the debrief video show the same pixels. SDL_ttf sets the HUD's text. No SDL or GL
// in this header.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "recordings/scenario/scenario.hpp"
#include "trainer/view/hud.hpp"
#include "trainer/world/world.hpp"

namespace pav::trainer {

class SagatPage;
class TlxQuestionnaire;

class ViewRenderer {
 public:
  /// width x height pixels (each in [64, 4096]); the scenario and world must outlive the renderer. Throws
  /// std::invalid_argument for a bad size, std::runtime_error if OSMesa cannot start.
  ViewRenderer(const recordings::Scenario& scenario, const World& world, int width, int height,
               bool hud = true);
  ~ViewRenderer();
  ViewRenderer(const ViewRenderer&) = delete;
  ViewRenderer& operator=(const ViewRenderer&) = delete;

  /// One frame of the state's view into rgb (width * height * 3, top row first).
  void render(const HudState& state, std::vector<std::uint8_t>& rgb);
  /// The results screen over a frame this renderer drew (the last of the flight), dimmed. Draws no scene, so
  /// it is safe after the session, once the world the renderer was made with is gone.
  void renderResults(const std::vector<std::uint8_t>& frame, const ResultsScreen& results,
                     std::vector<std::uint8_t>& rgb);
  /// The NASA-TLX questionnaire's page over a frame this renderer drew, dimmed (no scene, like the results).
  void renderQuestionnaire(const std::vector<std::uint8_t>& frame, const TlxQuestionnaire& questionnaire,
                           std::vector<std::uint8_t>& rgb);
  /// The SAGAT probe's page over a blank screen: the scene is hidden while the pilot answers from memory.
  void renderSagat(const SagatPage& page, std::vector<std::uint8_t>& rgb);
  /// The camera pose (optical frame: x right, y down, z forward) a mode uses for the vehicle at this state.
  Eigen::Isometry3d cameraPose(ViewMode mode, const Eigen::Vector3d& p_WB,
                               const Eigen::Quaterniond& q_WB) const;
  /// Where a world point falls in the image (pixel coordinates, x right, y down); none behind the camera.
  std::optional<Eigen::Vector2d> project(const Eigen::Isometry3d& X_WC, const Eigen::Vector3d& p_W) const;
  int width() const;
  int height() const;
  /// Draw the HUD (the benchmark's baseline draws the scene alone).
  void setHud(bool on);
  /// Whether a font was found for the HUD's text (fonts-dejavu-core); without one the HUD has no text.
  bool hasText() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace pav::trainer
