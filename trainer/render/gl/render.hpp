// Offscreen rendering of the world for the camera sensors: OSMesa (software
// GL, no display), used only in render*.cpp. One render gives, per pixel of
// an ideal pinhole camera: grey level, metric depth along the optical axis,
// and the 16-bit label of the object seen (the ground-truth pass: the same
// geometry drawn again, untextured, each box in its label's colour).
//
// Deterministic: no lighting model beyond a fixed per-face shade, no
// dithering, textures generated from a seed. The same scene and pose give the
// same bytes on one machine.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "avoidance/camera.hpp"

namespace pav::trainer {

/// Labels of the object-id pass. Obstacles use 1..kMaxObstacleLabel.
inline constexpr std::uint16_t kSkyLabel = 0;
inline constexpr std::uint16_t kGroundLabel = 0xFFFF;
inline constexpr std::uint16_t kMaxObstacleLabel = 0xFFFE;

/// An axis-aligned box to draw.
struct RenderBox {
  Eigen::Vector3d center_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d size_m = Eigen::Vector3d::Ones();
  std::uint16_t label = 1;
  bool textured = true;  // false: a plain facade of uniform grey (block matching fails on it)
  double albedo = 0.75;  // grey level in [0, 1] before the per-face shade
  // The texture is pinned to this point, so it moves with a moving object; offset_uv picks a different patch.
  Eigen::Vector3d texture_origin_W = Eigen::Vector3d::Zero();
  Eigen::Vector2d texture_offset = Eigen::Vector2d::Zero();
  bool facade = false;  // a building: walls carry windows over the noise (textured only)
  std::array<std::uint8_t, 3> rgb{190, 190, 190};  // renderColour only (a person's view): its colour
  // A building over a footprint polygon (counter-clockwise): drawn as that prism (walls, roof, floor), its
  // bounds center and size. Null: the box.
  const std::vector<Eigen::Vector2d>* footprint = nullptr;
};

enum class GroundStyle { kTextured, kPlain, kNone };

struct RenderScene {
  std::vector<RenderBox> boxes;
  GroundStyle ground = GroundStyle::kTextured;
  double sky_grey = 0.78;  // uniform: no texture, so no stereo matches in the sky
  // renderColour only: the sky and the ground's colours.
  std::array<std::uint8_t, 3> sky_rgb{150, 190, 230};
  std::array<std::uint8_t, 3> ground_rgb{150, 165, 140};
};

/// What one render produced (top row first, width * height each).
struct EyeImage {
  int width = 0, height = 0;
  std::vector<std::uint8_t> grey;
  std::vector<float> depth_m;         // along z_C; +inf where nothing was hit (sky, beyond far)
  std::vector<std::uint16_t> labels;  // kSkyLabel, kGroundLabel or an obstacle's label
};

struct RenderOptions {
  double near_m = 0.05;
  double far_m = 200.0;
  double texture_tile_m = 8.0;  // world size of one repeat of the procedural texture
  std::uint64_t texture_seed = 1;
};

/// The pose X_WC of an optical frame C (x right, y down, z forward: what Renderer renders from) whose axes
/// are x_W, y_W, z_W in the world (orthonormal, right-handed), its origin at origin_W.
Eigen::Isometry3d opticalFrame(const Eigen::Vector3d& x_W, const Eigen::Vector3d& y_W,
                               const Eigen::Vector3d& z_W, const Eigen::Vector3d& origin_W);

/// An OSMesa context of one camera's size. Not thread-safe; contexts are made current per call.
class Renderer {
 public:
  /// Throws std::runtime_error if OSMesa cannot create the context.
  Renderer(const avoidance::PinholeCamera& camera, const RenderOptions& options = {});
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  /// Renders the scene seen from the optical frame C at pose X_WC. Depth and labels only when asked (labels
  /// cost a second, untextured pass).
  void render(const RenderScene& scene, const Eigen::Isometry3d& X_WC, EyeImage& out, bool with_depth = true,
              bool with_labels = true);

  /// A person's view (the live window, the debrief video): the same scene drawn in colour, each face its
  /// box's rgb times the face shade (and the texture over it), then `overlay` with the context current and
  /// the camera's projection and view loaded (the caller's own GL calls: markers in the world, then a HUD),
  /// read back as RGB, top row first (width * height * 3). The camera sensors never call it.
  void renderColour(const RenderScene& scene, const Eigen::Isometry3d& X_WC, std::vector<std::uint8_t>& rgb,
                    const std::function<void()>& overlay = {});

  const avoidance::PinholeCamera& camera() const { return camera_; }

 private:
  struct Impl;
  void drawScene(const RenderScene& scene, const Eigen::Isometry3d& X_WC, bool colour);
  avoidance::PinholeCamera camera_;
  RenderOptions options_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace pav::trainer
