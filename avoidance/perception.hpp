// Perception: stereo images or a depth image -> a point cloud in the body
// frame, thinned by a voxel grid (the paper's Section VI pipeline).
//
// Target pav_perception. OpenCV (StereoBM / StereoSGBM, reprojection) and PCL
// (VoxelGrid) are used only inside perception*.cpp; this header speaks Eigen
// and std. Nothing here reads a clock; nothing in process() throws.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "avoidance/camera.hpp"
#include "avoidance/perception_params.hpp"

namespace pav::avoidance {

/// An 8-bit grey image, row-major, top row first, no padding.
struct GrayView {
  const std::uint8_t* data = nullptr;
  int width = 0, height = 0;
};

/// Metric depth along z_C per pixel, row-major, top row first; <= 0 or non-finite = no return.
struct DepthView {
  const float* data = nullptr;
  int width = 0, height = 0;
};

/// Ground truth for point velocities: a label per pixel of the left image and each label's velocity v_WP_B.
struct VelocityLabels {
  const std::uint16_t* labels = nullptr;             // width * height, as the image
  std::span<const Eigen::Vector3f> v_WP_B_by_label;  // indexed by label; labels beyond it move with 0
};

/// A body-frame cloud, optionally with a velocity per point.
struct Cloud {
  std::vector<Eigen::Vector3f> points_B;
  std::vector<Eigen::Vector3f> velocities_B;  // empty, or one per point
  std::size_t n_reprojected = 0;              // points before the voxel filter
  bool failed = false;  // the capture gave no data (bad images, a matcher error): not "nothing in view"
  void clear() {
    points_B.clear();
    velocities_B.clear();
    n_reprojected = 0;
    failed = false;
  }
};

/// Fixed-point disparity scale of OpenCV's matchers: 16 per pixel.
inline constexpr int kDisparityScale = 16;

/// The stereo pipeline of one rig: match -> reproject valid disparities -> crop -> body frame -> voxel grid.
/// The stages are public so benchmarks and tests can time and probe them; process() runs them all.
class StereoPipeline {
 public:
  StereoPipeline(const StereoRig& rig, const MatcherParams& matcher, const CloudFilterParams& filter);
  ~StereoPipeline();
  StereoPipeline(const StereoPipeline&) = delete;
  StereoPipeline& operator=(const StereoPipeline&) = delete;

  /// All stages. Images of the wrong size or a matcher error give an empty cloud marked failed. Never throws.
  void process(const GrayView& left, const GrayView& right, const VelocityLabels* truth, Cloud& out);

  /// Stage 1: disparity of the left image (fixed point, kDisparityScale per pixel; invalid <= 0).
  bool match(const GrayView& left, const GrayView& right);
  /// Block matching in horizontal bands run in parallel, then one speckle filter over the whole map: the same
  /// disparities as one whole-image StereoBM call (tested), with the work split evenly across threads.
  /// 0 = one band per OpenCV thread (the default), 1 = the whole image in one call. SGBM always uses 1.
  void setMatchBands(int bands);
  int matchBands() const;
  /// Replaces the disparity map (tests: all-invalid maps); size width * height.
  void setDisparity(std::span<const std::int16_t> disparity);
  /// Stage 2: valid disparities inside the depth crop -> body-frame points (velocities from truth if given).
  void reproject(const VelocityLabels* truth, Cloud& out);
  /// Stage 3: voxel grid over out (PCL VoxelGrid; centroids, velocities averaged alike).
  void voxel(Cloud& out);

  /// The plain path, for benchmarks: cv::reprojectImageTo3D over the full image, every finite point into a
  /// PCL cloud, crop, VoxelGrid, then to the body frame.
  void plainPath(Cloud& out);

  std::span<const std::int16_t> disparity() const;
  /// Depth z_C of a fixed-point disparity (inf for d <= 0).
  double depthOf(std::int16_t disparity_fixed) const;
  const StereoRig& rig() const { return rig_; }

 private:
  struct Impl;
  int bandContextRows() const;
  void filterSpecklesBanded(Impl& m, int bands, int h) const;

  StereoRig rig_;
  MatcherParams matcher_;
  CloudFilterParams filter_;
  std::unique_ptr<Impl> impl_;
};

/// An ideal depth camera: every pixel with a return inside the crop -> a body-frame point, voxel grid.
/// X_BC: the camera's optical frame in B. A depth image of the wrong size gives an empty cloud marked failed.
/// Never throws.
void depthCloud(const PinholeCamera& camera, const Eigen::Isometry3d& X_BC, const DepthView& depth,
                const CloudFilterParams& filter, const VelocityLabels* truth, Cloud& out);

/// The voxel grid alone (PCL VoxelGrid): one centroid per occupied cube of edge leaf_m. Non-finite points are
/// dropped first; leaf_m <= 0 only drops them.
void voxelFilter(Cloud& cloud, double leaf_m);

}  // namespace pav::avoidance
