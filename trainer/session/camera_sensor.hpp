// Sensors with their own clock, and the camera sensors: a stereo
// rig (render both eyes, block matching, voxel grid) and an ideal depth camera
// (the depth buffer, optional noise and dropout). Timing: a capture every
// 1/rate_hz (on the first control tick at or after it), delivered latency_s
// later; the field uses the newest delivered cloud; older than max_age_s it is
// no data (valid = false, the loop records sensor_stale). With motion
// compensation the delivered cloud is moved into the body frame of the reading.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "avoidance/perception.hpp"
#include "core/random.hpp"
#include "recordings/scenario/scenario.hpp"
#include "trainer/render/gl/render.hpp"
#include "trainer/session/sensor.hpp"
#include "trainer/world/world.hpp"

namespace pav::trainer {

/// Velocities by render label (a label past the end moves with 0), rotated into the body frame of the vehicle
/// at state (ground truth).
std::vector<Eigen::Vector3f> labelVelocities_B(const World& world, double t_s,
                                               const vehicle::VehicleState& state);

/// A sensor that captures at its own rate and delivers after a latency.
class TimedSensor : public Sensor {
 public:
  TimedSensor(const recordings::SensorSpec& spec, int physics_hz);
  SensorReading read(std::int64_t tick, double t_s, const vehicle::VehicleState& state) final;
  std::int64_t captures() const { return captures_; }

 protected:
  /// One capture at this tick from this state, into out (body frame of that state).
  virtual void capture(std::int64_t tick, double t_s, const vehicle::VehicleState& state,
                       avoidance::Cloud& out) = 0;

 private:
  struct Pending {
    std::int64_t capture_tick = 0, deliver_tick = 0;
    Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();  // the body frame the cloud is in
    avoidance::Cloud cloud;
  };
  double rate_hz_;
  std::int64_t latency_ticks_, max_age_ticks_;
  int physics_hz_;
  bool motion_compensation_;
  std::vector<Eigen::Vector3f> compensated_points_, compensated_velocities_;  // the current cloud in B of now
  std::int64_t next_index_ = 0, captures_ = 0;
  std::vector<Pending> pending_;  // captured, not yet delivered, in capture order
  std::optional<Pending> current_;
};

/// Camera read noise: Gaussian in grey levels, added to 8-bit images with saturation. The samples come from a
/// table of seeded normals drawn once (2^21, or the power of two at least four images' pixels); each image
/// reads a window of it at a seeded offset, and the two eyes of one capture read windows that never overlap,
/// so their noise cannot match as a disparity would.
class ImageNoise {
 public:
  /// sigma_grey 0: off, apply() changes nothing.
  ImageNoise(double sigma_grey, std::uint64_t seed, std::size_t pixels_per_image);
  /// Adds noise to both images of a capture (each of at most pixels_per_image pixels; larger ones are left
  /// as they are).
  void apply(std::vector<std::uint8_t>& left, std::vector<std::uint8_t>& right);
  bool enabled() const { return !table_.empty(); }

 private:
  void add(std::vector<std::uint8_t>& image, std::size_t offset) const;
  std::vector<std::int8_t> table_;
  core::Rng rng_;
};

/// A timed sensor that renders the world from the rig's left eye (the stereo rig adds the right one): what
/// the stereo and depth sensors share. The scenario and world must outlive it.
class RenderingSensor : public TimedSensor {
 protected:
  RenderingSensor(const recordings::Scenario& scenario, const World& world);

  const recordings::Scenario& scenario_;
  const World& world_;
  double view_radius_m_;
  Renderer renderer_;
};

/// The stereo rig of the paper: left/right renders -> StereoBM/SGBM -> reprojection -> crop -> voxel grid.
class StereoSensor : public RenderingSensor {
 public:
  StereoSensor(const recordings::Scenario& scenario, const World& world);
  std::string name() const override { return "stereo"; }
  const EyeImage& left() const { return left_; }
  const EyeImage& right() const { return right_; }
  const avoidance::Cloud& lastCapture() const { return last_; }

 protected:
  void capture(std::int64_t tick, double t_s, const vehicle::VehicleState& state,
               avoidance::Cloud& out) override;

 private:
  avoidance::StereoPipeline pipeline_;
  ImageNoise noise_;
  EyeImage left_, right_;
  avoidance::Cloud last_;
};

/// An ideal depth camera at the left eye's pose, optionally noisy (seeded, pinned sampler).
class DepthSensor : public RenderingSensor {
 public:
  DepthSensor(const recordings::Scenario& scenario, const World& world);
  std::string name() const override { return "depth"; }
  const EyeImage& image() const { return image_; }

 protected:
  void capture(std::int64_t tick, double t_s, const vehicle::VehicleState& state,
               avoidance::Cloud& out) override;

 private:
  core::Rng rng_;
  EyeImage image_;
};

/// The points sensor behind a rate and a latency.
class TimedPointsSensor : public TimedSensor {
 public:
  TimedPointsSensor(const recordings::Scenario& scenario, const World& world);
  std::string name() const override { return "points"; }

 protected:
  void capture(std::int64_t tick, double t_s, const vehicle::VehicleState& state,
               avoidance::Cloud& out) override;

 private:
  PointsSensor points_;
};

/// The scenario's sensor: points (untimed when rate_hz is 0), stereo or depth.
std::unique_ptr<Sensor> makeSensor(const recordings::Scenario& scenario, const World& world);

}  // namespace pav::trainer
