// The paper's Section VI experiments: a stationary sensor (on a tripod, no
// vehicle dynamics) watches obstacles move; the field and the converter run
// on every control tick and their output is recorded, in the body frame and
// on the left camera's optical axes, as the paper plots them (Figs 11-13).
#pragma once

#include <Eigen/Core>
#include <string>

#include "avoidance/converter.hpp"
#include "recordings/session.hpp"
#include "trainer/sensor.hpp"
#include "trainer/session_loop.hpp"
#include "trainer/world.hpp"

namespace pav::trainer {

/// The converter on optical axes: each axis of F_C capped at the F_max of the body axis it lies on
/// (x_C: y_B, y_C: z_B, z_C: x_B), scaled by that axis' u_max / F_max, dead-band applied.
/// For the experiments (equal limits) x_C is the roll input, y_C minus the thrust input, z_C the pitch input.
Eigen::Vector3d opticalControl(const avoidance::ConverterParams& converter, const Eigen::Vector3d& F_C);

/// The pilot an experiment session names in its header: nobody flies; replay re-runs the experiment.
inline constexpr const char* kExperimentPilot = "none";

/// Runs the scenario with the vehicle held still at its initial position, level, heading +x.
recordings::Session runExperiment(const recordings::Scenario& scenario, const World& world, Sensor& sensor,
                                  const Eigen::Matrix3d& R_BC, const LoopOptions& options = {});

/// Per optical axis over the frames with points in the SOI: what docs/vision.md compares with the paper.
struct AxisStats {
  double f_min = 0.0, f_max = 0.0, f_mean = 0.0;  // force
  double u_min = 0.0, u_max = 0.0, u_mean = 0.0;  // control input
  double dominant_share = 0.0;  // fraction of frames where this axis has the largest |u| (ties: none)
};
struct ExperimentStats {
  std::size_t frames = 0, frames_in_soi = 0;
  AxisStats axis[3];
};
ExperimentStats experimentStats(const recordings::Session& session);

/// Forces, control inputs and nearest point over time as a PNG (three panels). Throws naming the path.
void writeExperimentPlot(const recordings::Session& session, const std::string& png_path);

}  // namespace pav::trainer
