#include "trainer/world/wind.hpp"

#include <algorithm>
#include <cmath>

namespace pav::trainer {

GustParams gustParams(const recordings::WindSpec& w) {
  constexpr double kFt = 0.3048;
  const double h_ft = std::clamp(w.altitude_m / kFt, 10.0, 1000.0);  // the model's range
  const double k = 0.177 + 0.000823 * h_ft;
  const double sigma_w = 0.1 * w.w20_mps, sigma_uv = sigma_w / std::pow(k, 0.4);
  const double l_w = h_ft * kFt, l_uv = h_ft / std::pow(k, 1.2) * kFt;
  GustParams g;
  g.sigma_mps = Eigen::Vector3d(sigma_uv, sigma_uv, sigma_w);
  g.length_m = Eigen::Vector3d(l_uv, l_uv, l_w);
  for (int i = 0; i < 3; ++i) {
    if (w.sigma_mps[i] >= 0.0) g.sigma_mps[i] = w.sigma_mps[i];
    if (w.length_m[i] > 0.0) g.length_m[i] = w.length_m[i];
  }
  g.airspeed_mps = std::max(w.mean_W.norm(), 1.0);
  return g;
}

WindModel::WindModel(const recordings::WindSpec& w, std::uint64_t seed, double dt)
    : mean_W_(w.mean_W),
      params_(gustParams(w)),
      gusts_(w.gusts),
      rng_(core::mixSeed(seed ^ 0x3d1au, w.seed)) {
  // u along the mean wind's horizontal direction (east without one), v to its left, w up.
  Eigen::Vector2d along = w.mean_W.head<2>();
  along = along.norm() > 1e-9 ? along.normalized() : Eigen::Vector2d(1.0, 0.0);
  R_W_uvw_ << along.x(), -along.y(), 0.0, along.y(), along.x(), 0.0, 0.0, 0.0, 1.0;
  for (int i = 0; i < 3; ++i) {
    // Exact discretisation of dg = -(V/L) g dt + sigma sqrt(2V/L) dW: the variance stays sigma^2 at any dt.
    a_[i] = std::exp(-params_.airspeed_mps * dt / params_.length_m[i]);
    b_[i] = params_.sigma_mps[i] * std::sqrt(1.0 - a_[i] * a_[i]);
    // Start in the stationary distribution, not calm.
    if (gusts_) gust_[i] = params_.sigma_mps[i] * rng_.normal();
  }
}

Eigen::Vector3d WindModel::step() {
  const Eigen::Vector3d w = now();
  if (gusts_) {
    for (int i = 0; i < 3; ++i) gust_[i] = a_[i] * gust_[i] + b_[i] * rng_.normal();
  }
  return w;
}

}  // namespace pav::trainer
