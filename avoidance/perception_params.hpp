// Parameters of the perception pipeline (avoidance/perception.hpp) and their checks: plain structs, no
// OpenCV or PCL, so the scenario reader can hold and validate them without linking the pipeline.
#pragma once

namespace pav::avoidance {

enum class MatcherType {
  kBlockMatching,  // cv::StereoBM: the paper's "open-source block-matching stereo pipeline"
  kSemiGlobal,     // cv::StereoSGBM
};

/// Stereo matcher parameters (OpenCV's names and units; disparities in pixels).
struct MatcherParams {
  MatcherType type = MatcherType::kBlockMatching;
  int num_disparities = 64;  // search range, a multiple of 16; min depth = fx * baseline / (min + num - 1)
  int min_disparity = 0;
  int block_size = 15;            // odd; BM: 5..255
  int prefilter_cap = 31;         // 1..63
  int texture_threshold = 10;     // BM only: blocks with less texture are invalid
  int uniqueness_ratio = 15;      // percent margin of the best match over the second best
  int speckle_window_size = 100;  // 0 = no speckle filter
  int speckle_range = 2;          // max disparity variation within a speckle component
  int disp12_max_diff = -1;       // left-right check tolerance in pixels; < 0 = off
  int p1 = 0, p2 = 0;             // SGBM smoothness; 0 = 8 and 32 times channels * block_size^2
};

/// What survives between reprojection and the field.
struct CloudFilterParams {
  double min_depth_m = 0.2;  // crop along the optical axis z_C
  double max_depth_m = 10.0;
  double voxel_leaf_m = 0.1;  // edge of the voxel grid's cubes; 0 = no voxel filter
  // Reproject every n-th pixel of every n-th row (the disparity is still computed at full resolution).
  // Loses nothing the voxel grid keeps while n <= voxel_leaf * fx / max_depth (3.3 px for 0.1 m at 10 m
  // with the VI-Sensor), and divides the voxel grid's work by n^2.
  int pixel_stride = 1;
};

/// Throws std::invalid_argument naming the field and value if a parameter is out of range.
void validate(const MatcherParams& params);
void validate(const CloudFilterParams& params);

}  // namespace pav::avoidance
