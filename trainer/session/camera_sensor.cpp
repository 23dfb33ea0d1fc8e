#include "trainer/session/camera_sensor.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <optional>

#include "trainer/render/gl/scene.hpp"

namespace pav::trainer {
namespace {

Eigen::Isometry3d X_WB(const vehicle::VehicleState& s) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = s.q_WB.toRotationMatrix();
  X.translation() = s.p_WB;
  return X;
}

// The velocities of an image's labels (ground truth) when the scenario asks for them (true_velocities): what
// the pipelines take as their labels, or none.
class LabelVelocities {
 public:
  LabelVelocities(bool truth, const std::vector<std::uint16_t>& image_labels, const World& world, double t_s,
                  const vehicle::VehicleState& state) {
    if (!truth) return;
    v_ = labelVelocities_B(world, t_s, state);
    labels_ = avoidance::VelocityLabels{image_labels.data(), v_};
  }
  const avoidance::VelocityLabels* get() const { return labels_ ? &*labels_ : nullptr; }

 private:
  std::vector<Eigen::Vector3f> v_;
  std::optional<avoidance::VelocityLabels> labels_;
};

}  // namespace

std::vector<Eigen::Vector3f> labelVelocities_B(const World& world, double t, const vehicle::VehicleState& s) {
  std::vector<Eigen::Vector3f> v(world.objects.size() + 1, Eigen::Vector3f::Zero());
  const Eigen::Matrix3d R_BW = s.q_WB.toRotationMatrix().transpose();
  for (std::size_t k = 0; k < world.objects.size(); ++k) {
    v[world.objects[k].label] = (R_BW * poseAt(world, k, t).v_W).cast<float>();
  }
  return v;
}

TimedSensor::TimedSensor(const recordings::SensorSpec& spec, int physics_hz)
    : rate_hz_(spec.rate_hz),
      latency_ticks_(std::llround(spec.latency_s * physics_hz)),
      max_age_ticks_(std::llround(spec.max_age_s * physics_hz)),
      physics_hz_(physics_hz),
      motion_compensation_(spec.motion_compensation) {}

SensorReading TimedSensor::read(std::int64_t tick, double t_s, const vehicle::VehicleState& state) {
  const auto captureTick = [&](std::int64_t k) {
    return std::llround(static_cast<double>(k) * physics_hz_ / rate_hz_);
  };
  const bool due = rate_hz_ <= 0.0 || captureTick(next_index_) <= tick;
  if (due) {
    // Captures between control ticks happen at the first control tick after their time; missed ones are
    // skipped.
    if (rate_hz_ > 0.0) {
      while (captureTick(next_index_) <= tick) ++next_index_;
    }
    // A fresh cloud per capture (20 Hz: negligible next to rendering); the current one stays readable.
    Pending slot;
    slot.capture_tick = tick;
    slot.deliver_tick = tick + latency_ticks_;
    slot.X_WB = X_WB(state);
    capture(tick, t_s, state, slot.cloud);
    ++captures_;
    pending_.push_back(std::move(slot));
  }
  // Deliver: the newest capture whose latency has passed replaces the current cloud.
  std::size_t delivered = 0;
  while (delivered < pending_.size() && pending_[delivered].deliver_tick <= tick) ++delivered;
  if (delivered > 0) {
    current_ = std::move(pending_[delivered - 1]);
    pending_.erase(pending_.begin(), pending_.begin() + static_cast<std::ptrdiff_t>(delivered));
  }
  SensorReading r;
  if (!current_) {
    r.valid = false;
    r.age_s = std::numeric_limits<double>::infinity();
    return r;
  }
  const std::int64_t age = tick - current_->capture_tick;
  r.age_s = static_cast<double>(age) / physics_hz_;
  r.valid = age <= max_age_ticks_ && !current_->cloud.failed;
  r.fault = current_->cloud.failed;
  r.points_B = current_->cloud.points_B;
  r.velocities_B = current_->cloud.velocities_B;
  if (motion_compensation_ && age > 0) {
    // p_B(now) = X_B(now)W X_WB(capture) p_B(capture); velocities (v_WP in B) rotate alike.
    const Eigen::Isometry3d X = X_WB(state).inverse() * current_->X_WB;
    const Eigen::Matrix3f R = X.linear().cast<float>();
    const Eigen::Vector3f t = X.translation().cast<float>();
    const auto& c = current_->cloud;
    compensated_points_.resize(c.points_B.size());
    for (std::size_t i = 0; i < c.points_B.size(); ++i) compensated_points_[i] = R * c.points_B[i] + t;
    compensated_velocities_.resize(c.velocities_B.size());
    for (std::size_t i = 0; i < c.velocities_B.size(); ++i)
      compensated_velocities_[i] = R * c.velocities_B[i];
    r.points_B = compensated_points_;
    r.velocities_B = compensated_velocities_;
  }
  return r;
}

RenderingSensor::RenderingSensor(const recordings::Scenario& sc, const World& world)
    : TimedSensor(sc.sensor, sc.physics_hz),
      scenario_(sc),
      world_(world),
      view_radius_m_(viewRadius(sc.sensor)),
      renderer_(sc.sensor.rig.camera, renderOptions(sc)) {}

StereoSensor::StereoSensor(const recordings::Scenario& sc, const World& world)
    : RenderingSensor(sc, world),
      pipeline_(sc.sensor.rig, sc.sensor.matcher, sc.sensor.filter),
      noise_(sc.sensor.image_noise_sigma, sc.seed ^ 0x1a9eu,
             static_cast<std::size_t>(sc.sensor.rig.camera.width_px) *
                 static_cast<std::size_t>(sc.sensor.rig.camera.height_px)) {}

ImageNoise::ImageNoise(double sigma, std::uint64_t seed, std::size_t pixels) : rng_(seed) {
  if (!(sigma > 0.0)) return;
  table_.resize(std::max(std::size_t{1} << 21, std::bit_ceil(4 * pixels)));
  for (auto& v : table_)
    v = static_cast<std::int8_t>(std::clamp(std::lround(sigma * rng_.normal()), -127L, 127L));
}

void ImageNoise::add(std::vector<std::uint8_t>& image, std::size_t offset) const {
  // The window wraps around the table at most once: two contiguous runs, which the compiler vectorises.
  const auto run = [](std::uint8_t* px, const std::int8_t* noise, std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) {
      const int v = int(px[i]) + int(noise[i]);
      px[i] = static_cast<std::uint8_t>(v < 0 ? 0 : v > 255 ? 255 : v);
    }
  };
  offset &= table_.size() - 1;
  const std::size_t first = std::min(image.size(), table_.size() - offset);
  run(image.data(), table_.data() + offset, first);
  run(image.data() + first, table_.data(), image.size() - first);
}

void ImageNoise::apply(std::vector<std::uint8_t>& left, std::vector<std::uint8_t>& right) {
  if (!enabled()) return;
  const std::size_t n = std::max(left.size(), right.size()), N = table_.size();
  if (4 * n > N) return;  // not the camera the table was drawn for
  const auto pick = [&](std::size_t range) {
    return std::min(range - 1, static_cast<std::size_t>(rng_.uniform() * static_cast<double>(range)));
  };
  const std::size_t l = pick(N);
  const std::size_t r = l + n + pick(N - 2 * n + 1);  // [l + n, l + N - n]: disjoint, mod N
  add(left, l);
  add(right, r);
}

void StereoSensor::capture(std::int64_t, double t_s, const vehicle::VehicleState& state,
                           avoidance::Cloud& out) {
  const RenderScene scene = sceneAt(scenario_, world_, t_s, state.p_WB, view_radius_m_);
  const Eigen::Isometry3d X = X_WB(state);
  const auto& rig = scenario_.sensor.rig;
  const bool truth = scenario_.sensor.true_velocities;
  renderer_.render(scene, X * rig.X_BL(), left_, false, truth);
  renderer_.render(scene, X * rig.X_BR(), right_, false, false);
  noise_.apply(left_.grey, right_.grey);
  const avoidance::GrayView l{left_.grey.data(), left_.width, left_.height};
  const avoidance::GrayView r{right_.grey.data(), right_.width, right_.height};
  const LabelVelocities labels(truth, left_.labels, world_, t_s, state);
  pipeline_.process(l, r, labels.get(), out);
  last_ = out;
}

DepthSensor::DepthSensor(const recordings::Scenario& sc, const World& world)
    : RenderingSensor(sc, world), rng_(sc.seed ^ 0xde97u) {}

void DepthSensor::capture(std::int64_t, double t_s, const vehicle::VehicleState& state,
                          avoidance::Cloud& out) {
  const auto& spec = scenario_.sensor;
  const bool truth = spec.true_velocities;
  renderer_.render(sceneAt(scenario_, world_, t_s, state.p_WB, view_radius_m_), X_WB(state) * spec.rig.X_BL(),
                   image_, true, truth);
  if (spec.noise_sigma_m > 0.0 || spec.noise_quadratic_per_m > 0.0 || spec.dropout > 0.0) {
    // Gaussian from the pinned sampler (Box-Muller): the same seed gives the same noise everywhere.
    for (float& z : image_.depth_m) {
      if (!std::isfinite(z)) continue;
      if (spec.dropout > 0.0 && rng_.uniform() < spec.dropout) {
        z = std::numeric_limits<float>::quiet_NaN();
        continue;
      }
      const double sigma = spec.noise_sigma_m + spec.noise_quadratic_per_m * double(z) * double(z);
      if (sigma > 0.0) z += static_cast<float>(sigma * rng_.normal());
    }
  }
  const avoidance::DepthView d{image_.depth_m.data(), image_.width, image_.height};
  const LabelVelocities labels(truth, image_.labels, world_, t_s, state);
  avoidance::depthCloud(spec.rig.camera, spec.rig.X_BL(), d, spec.filter, labels.get(), out);
}

TimedPointsSensor::TimedPointsSensor(const recordings::Scenario& sc, const World& world)
    : TimedSensor(sc.sensor, sc.physics_hz), points_(world, sc.sensor.far_m) {}

void TimedPointsSensor::capture(std::int64_t tick, double t_s, const vehicle::VehicleState& state,
                                avoidance::Cloud& out) {
  const SensorReading r = points_.read(tick, t_s, state);
  out.points_B.assign(r.points_B.begin(), r.points_B.end());
  out.velocities_B.assign(r.velocities_B.begin(), r.velocities_B.end());
  out.n_reprojected = out.points_B.size();
}

std::unique_ptr<Sensor> makeSensor(const recordings::Scenario& sc, const World& world) {
  switch (sc.sensor.type) {
    case recordings::SensorSpec::Type::kStereo:
      return std::make_unique<StereoSensor>(sc, world);
    case recordings::SensorSpec::Type::kDepth:
      return std::make_unique<DepthSensor>(sc, world);
    case recordings::SensorSpec::Type::kPoints:
      requireVisibleObstacles(sc, "(scenario)");
      break;
  }
  if (sc.sensor.rate_hz > 0.0 || sc.sensor.latency_s > 0.0)
    return std::make_unique<TimedPointsSensor>(sc, world);
  return std::make_unique<PointsSensor>(world, sc.sensor.far_m);
}

}  // namespace pav::trainer
