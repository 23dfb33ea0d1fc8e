// The wind of a scenario: a mean and seeded gusts, a function of time only (the vehicle is small against the
// gusts' scale lengths). Gusts: along-wind u, cross-wind v and vertical w, each a first-order Gauss-Markov
// process with the Dryden longitudinal spectrum
//   Phi_i(omega) = sigma_i^2 (2 L_i / (pi V)) / (1 + (L_i omega / V)^2)   (one-sided, omega in rad/s),
// i.e. variance sigma_i^2 and autocorrelation exp(-V |tau| / L_i), with V = max(|mean wind|, 1 m/s) (frozen
// turbulence carried past by the mean wind). sigma and L from MIL-F-8785C's low-altitude model
// (docs/scenario.md).
#pragma once

#include <Eigen/Core>
#include <cstdint>

#include "core/random.hpp"
#include "recordings/scenario/urban.hpp"

namespace pav::trainer {

/// The gusts' intensities, scale lengths (u, v, w) and carrying speed.
struct GustParams {
  Eigen::Vector3d sigma_mps = Eigen::Vector3d::Zero();
  Eigen::Vector3d length_m = Eigen::Vector3d::Ones();
  double airspeed_mps = 1.0;
};

/// MIL-F-8785C low altitude (h in ft, below 1000 ft): L_w = h, L_u = L_v = h / (0.177 + 0.000823 h)^1.2,
/// sigma_w = 0.1 w20, sigma_u = sigma_v = sigma_w / (0.177 + 0.000823 h)^0.4; explicit sigma / length in the
/// spec replace them axis by axis.
GustParams gustParams(const recordings::WindSpec& wind);

/// The wind at the vehicle, stepped with the physics. Deterministic from the spec and the scenario's seed.
class WindModel {
 public:
  WindModel(const recordings::WindSpec& wind, std::uint64_t scenario_seed, double dt_s);
  /// The wind (world frame) over the step from now; then advances the gusts by dt.
  Eigen::Vector3d step();
  /// The wind (world frame) over the step from now, without advancing: what step() returns next.
  Eigen::Vector3d now() const { return mean_W_ + R_W_uvw_ * gust_; }
  /// The gust in (u, v, w) now.
  const Eigen::Vector3d& gust_uvw() const { return gust_; }
  const GustParams& params() const { return params_; }

 private:
  Eigen::Vector3d mean_W_;
  Eigen::Matrix3d R_W_uvw_;  // columns: along-wind, cross-wind, up
  GustParams params_;
  Eigen::Vector3d a_, b_;  // g <- a g + b n
  Eigen::Vector3d gust_ = Eigen::Vector3d::Zero();
  bool gusts_ = false;
  core::Rng rng_;
};

}  // namespace pav::trainer
