// Pinhole camera and stereo rig geometry, shared by the renderer (trainer/)
// and the perception pipeline. Pure Eigen, header only.
//
// Frames: the optical frame C of a camera is x right, y down, z forward (the
// paper's Section VI and OpenCV's convention); the body frame B is FLU. The
// rig is mounted by the pose of the LEFT camera in B; the right camera sits
// baseline_m further along the left camera's +x_C (to its right).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>

#include "core/units.hpp"

namespace pav::avoidance {

/// An ideal pinhole camera: square pixels, principal point at the image centre, no distortion.
struct PinholeCamera {
  int width_px = 752;  // the VI-Sensor's
  int height_px = 480;
  double fov_h_deg = 98.0;  // horizontal field of view; the vertical follows from the aspect ratio

  /// Focal length in pixels: half the width over tan(fov_h / 2).
  double fx() const { return 0.5 * width_px / std::tan(core::degToRad(0.5 * fov_h_deg)); }
  /// Principal point in OpenCV pixel coordinates (pixel i's centre at i): the image centre.
  double cx() const { return 0.5 * (width_px - 1); }
  double cy() const { return 0.5 * (height_px - 1); }
  /// Vertical field of view of the same focal length.
  double fovVDeg() const { return core::radToDeg(2.0 * std::atan(0.5 * height_px / fx())); }
};

/// Rotation from the optical frame C to a forward-looking body frame: z_C -> +x_B, x_C -> -y_B, y_C -> -z_B.
inline Eigen::Matrix3d R_BC_forward() {
  Eigen::Matrix3d R;
  R << 0, 0, 1,  //
      -1, 0, 0,  //
      0, -1, 0;
  return R;
}

/// A rectified stereo pair mounted on the vehicle.
struct StereoRig {
  PinholeCamera camera;
  double baseline_m = 0.11;                                   // VI-Sensor
  Eigen::Vector3d p_BL_B = Eigen::Vector3d(0.1, 0.055, 0.0);  // left camera centre in the body frame
  // Mount rotation as roll, pitch, yaw (Z-Y-X, degrees) of the camera's forward frame relative to B;
  // zero looks along +x_B.
  Eigen::Vector3d rpy_deg = Eigen::Vector3d::Zero();

  /// Rotation from the left (and right) optical frame to the body frame.
  Eigen::Matrix3d R_BC() const {
    const double k = core::kRadPerDeg;
    const Eigen::Matrix3d R_mount = (Eigen::AngleAxisd(rpy_deg.z() * k, Eigen::Vector3d::UnitZ()) *
                                     Eigen::AngleAxisd(rpy_deg.y() * k, Eigen::Vector3d::UnitY()) *
                                     Eigen::AngleAxisd(rpy_deg.x() * k, Eigen::Vector3d::UnitX()))
                                        .toRotationMatrix();
    return R_mount * R_BC_forward();
  }
  /// Pose of the left optical frame in B.
  Eigen::Isometry3d X_BL() const {
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.linear() = R_BC();
    X.translation() = p_BL_B;
    return X;
  }
  /// Pose of the right optical frame in B: the left one moved by the baseline along its own +x.
  Eigen::Isometry3d X_BR() const {
    Eigen::Isometry3d X = X_BL();
    X.translation() += R_BC() * Eigen::Vector3d(baseline_m, 0.0, 0.0);
    return X;
  }
};

}  // namespace pav::avoidance
