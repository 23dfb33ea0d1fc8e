// The paper's Section VI experiments (`pavtrainer experiment`): a stationary sensor (on a tripod, no vehicle
// dynamics) watches obstacles move; the one runner runs the field and the converter on every control tick
// and the OpticalAxes component records their output on the left camera's optical axes, as the paper plots
// them (Figs 11-13); statistics and the plot of such a session.
#pragma once

#include <Eigen/Core>
#include <string>

#include "recordings/session/session.hpp"
#include "trainer/session/runner.hpp"

namespace pav::trainer {

/// Records eq 13's force and the converter's inputs on the left camera's optical axes (x right, y down,
/// z forward) in every frame (Frame::F_rep_C, control_C), as the paper plots them: control_C is the
/// converter's per-axis input (pitch on x_B, -roll on y_B, thrust on z_B, eq 14 with its cap and dead-band)
/// rotated into C. For the experiments' forward-looking rig x_C is the roll input, y_C minus the thrust
/// input, z_C the pitch input.
class OpticalAxes final : public SessionComponent {
 public:
  explicit OpticalAxes(const Eigen::Matrix3d& R_BC) : R_CB_(R_BC.transpose()) {}
  void afterControl(const TickContext&, const TickData& d, recordings::Frame& f, EventSink&) override;

 private:
  Eigen::Matrix3d R_CB_;
};

/// The Section VI run: the sensor on a tripod (TripodPlant), nobody flying (the header's pilot kNoPilot);
/// OpticalAxes first, then the given components.
recordings::Session runOpticalAxes(const recordings::Scenario& scenario, const World& world, Sensor& sensor,
                                   std::span<SessionComponent* const> components = {},
                                   bool keep_frames = true);

/// Per optical axis over the frames with points in the SOI: what docs/vision.md compares with the paper.
struct AxisStats {
  double f_min = 0.0, f_max = 0.0, f_mean = 0.0;  // force
  double u_min = 0.0, u_max = 0.0, u_mean = 0.0;  // control input
  double dominant_share = 0.0;  // fraction of frames where this axis has the largest |u| (ties: none)
};
struct OpticalAxesStats {
  std::size_t frames = 0, frames_in_soi = 0;
  AxisStats axis[3];
};
OpticalAxesStats opticalAxesStats(const recordings::Session& session);

/// Forces, control inputs and nearest point over time as a PNG (three panels). Throws naming the path.
void writeOpticalAxesPlot(const recordings::Session& session, const std::string& png_path);

}  // namespace pav::trainer
