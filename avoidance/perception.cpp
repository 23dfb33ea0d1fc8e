#include "avoidance/perception.hpp"

#include <pcl/filters/voxel_grid.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/core/utility.hpp>
#include <stdexcept>
#include <string>

#include "core/check.hpp"

namespace pav::avoidance {
namespace {

// PCL's VoxelGrid indexes cubes with 32-bit integers; past that it warns and returns the input unfiltered.
// Checked here so a leaf too small for the cloud's extent degrades to "no voxel filter" silently and visibly
// (n_reprojected == size) rather than spamming stderr from the tick.
bool voxelIndexFits(const Eigen::Vector3f& lo, const Eigen::Vector3f& hi, float leaf) {
  double cells = 1.0;
  for (int k = 0; k < 3; ++k) cells *= std::floor((hi[k] - lo[k]) / leaf) + 1.0;
  return cells < static_cast<double>(std::numeric_limits<std::int32_t>::max());
}

void velocitiesFromLabels(Cloud& c, std::span<const Eigen::Vector3f> v_by_label,
                          const std::vector<std::uint32_t>& labels) {
  c.velocities_B.resize(labels.size());
  for (std::size_t i = 0; i < labels.size(); ++i) {
    c.velocities_B[i] = labels[i] < v_by_label.size() ? v_by_label[labels[i]] : Eigen::Vector3f::Zero();
  }
}

// Clouds this small are thinned in one piece: splitting costs more than it saves.
constexpr std::size_t kMinPointsPerSlab = 8000;
// Slabs per large cloud: fixed, not the thread count, so a centroid's summation order, and with it its last
// bits, is the same on every machine and a session replays bit for bit elsewhere.
constexpr std::size_t kVoxelSlabs = 2;

// Labels carry ground-truth velocities through the grid: PCL takes each cube's majority label. False: the
// cloud was left as it is.
//
// Large clouds are cut into slabs along z_B at cube boundaries, and the slabs go through VoxelGrids of their
// own in parallel on OpenCV's threads. PCL's cubes are floor(p / leaf) in absolute coordinates, so no cube
// straddles a cut; PCL emits cubes in ascending (z, y, x) order, so the slabs' outputs in slab order are the
// one-piece output's order. A centroid may differ from the one-piece grid's in its last bits (its points are
// summed in another order).
template <class PointT>
bool voxelPcl(Cloud& c, float leaf, std::vector<std::uint32_t>* labels) {
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(std::numeric_limits<float>::max()), hi = -lo;
  for (const auto& p : c.points_B) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  if (c.points_B.empty() || !voxelIndexFits(lo, hi, leaf)) return false;
  const std::size_t n = c.points_B.size();
  // PCL's own cube index along z: floor(z * (1 / leaf)) in float.
  const float inverse_leaf = 1.0f / leaf;
  const auto cube_z = [&](const Eigen::Vector3f& p) {
    return static_cast<int>(std::floor(p.z() * inverse_leaf));
  };
  // Slabs only where the z cubes are few next to the points (the histogram below is one counter per cube)
  // and their index fits an int; otherwise one piece, as PCL alone would do it.
  const bool sliceable = std::abs(lo.z()) * inverse_leaf < 1e9f && std::abs(hi.z()) * inverse_leaf < 1e9f;
  const int z0 = sliceable ? cube_z(lo) : 0, nz = sliceable ? cube_z(hi) - z0 + 1 : 1;
  const int slabs = static_cast<std::size_t>(nz) > n
                        ? 1
                        : static_cast<int>(std::clamp<std::size_t>(
                              std::min(kVoxelSlabs, n / kMinPointsPerSlab), 1, static_cast<std::size_t>(nz)));
  // Slab of each point: cuts between z cubes where the running count passes k n / slabs.
  std::vector<std::uint8_t> slab_of_point;
  if (slabs > 1) {
    std::vector<int> cube(n);
    std::vector<std::size_t> count(static_cast<std::size_t>(nz), 0);
    for (std::size_t i = 0; i < n; ++i) {
      cube[i] = cube_z(c.points_B[i]) - z0;
      ++count[static_cast<std::size_t>(cube[i])];
    }
    std::vector<std::uint8_t> slab_of(static_cast<std::size_t>(nz), 0);
    std::size_t seen = 0;
    for (std::size_t k = 0; k < slab_of.size(); ++k) {
      slab_of[k] = static_cast<std::uint8_t>(std::min<std::size_t>(seen * static_cast<std::size_t>(slabs) / n,
                                                                   static_cast<std::size_t>(slabs - 1)));
      seen += count[k];
    }
    slab_of_point.resize(n);
    for (std::size_t i = 0; i < n; ++i) slab_of_point[i] = slab_of[static_cast<std::size_t>(cube[i])];
  }
  // Each slab gathers its own points (a scan of the whole cloud each: cheap next to the grid) and thins them.
  std::vector<pcl::PointCloud<PointT>> out(static_cast<std::size_t>(slabs));
  const auto thin = [&](const cv::Range& range) {
    for (int k = range.start; k < range.end; ++k) {
      auto slab = std::make_shared<pcl::PointCloud<PointT>>();
      slab->reserve(slabs == 1 ? n : 2 * n / static_cast<std::size_t>(slabs));
      for (std::size_t i = 0; i < n; ++i) {
        if (slabs > 1 && slab_of_point[i] != k) continue;
        const auto& q = c.points_B[i];
        PointT p;
        p.x = q.x();
        p.y = q.y();
        p.z = q.z();
        if constexpr (std::is_same_v<PointT, pcl::PointXYZL>) p.label = (*labels)[i];
        slab->push_back(p);
      }
      if (slab->empty()) continue;
      slab->is_dense = true;  // non-finite points were dropped before
      pcl::VoxelGrid<PointT> grid;
      grid.setInputCloud(slab);
      grid.setLeafSize(leaf, leaf, leaf);
      grid.filter(out[static_cast<std::size_t>(k)]);
    }
  };
  if (slabs == 1)
    thin(cv::Range(0, 1));
  else
    cv::parallel_for_(cv::Range(0, slabs), thin, slabs);
  c.points_B.clear();
  if (labels) labels->clear();
  for (const auto& slab : out) {
    for (const auto& p : slab) {
      c.points_B.emplace_back(p.x, p.y, p.z);
      if constexpr (std::is_same_v<PointT, pcl::PointXYZL>) labels->push_back(p.label);
    }
  }
  return true;
}

// Drops non-finite points, then thins. With labels, velocities are looked up per (centroid) label.
void voxelImpl(Cloud& c, double leaf_m, std::span<const Eigen::Vector3f> v_by_label,
               std::vector<std::uint32_t>* labels) {
  const bool own_v = !labels && !c.velocities_B.empty() && c.velocities_B.size() == c.points_B.size();
  std::size_t n = 0;
  for (std::size_t i = 0; i < c.points_B.size(); ++i) {
    if (!c.points_B[i].allFinite()) continue;
    c.points_B[n] = c.points_B[i];
    if (labels) (*labels)[n] = (*labels)[i];
    if (own_v) c.velocities_B[n] = c.velocities_B[i];
    ++n;
  }
  c.points_B.resize(n);
  if (labels) labels->resize(n);
  if (own_v) c.velocities_B.resize(n);
  const bool thin = leaf_m > 0.0 && n > 0;
  const auto leaf = static_cast<float>(leaf_m);
  if (labels) {
    if (thin) voxelPcl<pcl::PointXYZL>(c, leaf, labels);
    velocitiesFromLabels(c, v_by_label, *labels);
  } else if (thin && voxelPcl<pcl::PointXYZ>(c, leaf, nullptr)) {
    c.velocities_B.clear();  // a caller's own velocities cannot follow the centroids: the static case
  }
}

// Block matching fattens foreground objects by up to half a block: pixels just outside a moving object get
// its disparity, but the label pass shows the background there. A static label next to a moving object
// within that half block takes the nearest moving label (a cross search), so its velocity follows its depth.
std::uint32_t truthLabel(const VelocityLabels& t, int u, int v, int w, int h, int radius) {
  const auto moving = [&](std::uint16_t l) {
    return l < t.v_WP_B_by_label.size() && !t.v_WP_B_by_label[l].isZero();
  };
  const auto at = [&](int uu, int vv) { return t.labels[static_cast<std::size_t>(vv * w + uu)]; };
  const std::uint16_t own = at(u, v);
  if (moving(own)) return own;
  for (int k = 1; k <= radius; ++k) {
    if (u - k >= 0 && moving(at(u - k, v))) return at(u - k, v);
    if (u + k < w && moving(at(u + k, v))) return at(u + k, v);
    if (v - k >= 0 && moving(at(u, v - k))) return at(u, v - k);
    if (v + k < h && moving(at(u, v + k))) return at(u, v + k);
  }
  return own;
}

cv::Ptr<cv::StereoMatcher> makeMatcher(const MatcherParams& m) {
  if (m.type == MatcherType::kBlockMatching) {
    auto bm = cv::StereoBM::create(m.num_disparities, m.block_size);
    bm->setMinDisparity(m.min_disparity);
    bm->setPreFilterCap(m.prefilter_cap);
    bm->setTextureThreshold(m.texture_threshold);
    bm->setUniquenessRatio(m.uniqueness_ratio);
    bm->setSpeckleWindowSize(m.speckle_window_size);
    bm->setSpeckleRange(m.speckle_range);
    bm->setDisp12MaxDiff(m.disp12_max_diff);
    return bm;
  }
  const int area = m.block_size * m.block_size;
  return cv::StereoSGBM::create(m.min_disparity, m.num_disparities, m.block_size, m.p1 > 0 ? m.p1 : 8 * area,
                                m.p2 > 0 ? m.p2 : 32 * area, m.disp12_max_diff, m.prefilter_cap,
                                m.uniqueness_ratio, m.speckle_window_size, m.speckle_range,
                                cv::StereoSGBM::MODE_SGBM);
}

}  // namespace

struct StereoPipeline::Impl {
  cv::Ptr<cv::StereoMatcher> matcher;  // the whole image at once (OpenCV splits it into its own stripes)
  // Banded block matching: one matcher per horizontal band (speckle filter off), each band with context rows
  // above and below, run on OpenCV's thread pool; the speckle filter then runs once over the whole map.
  std::vector<cv::Ptr<cv::StereoMatcher>> band_matchers;
  std::vector<cv::Mat> band_disparity;
  cv::Mat speckle_buffer;
  struct SpeckleBand {
    cv::Mat map, buffer;
  };
  std::vector<SpeckleBand> speckle_bands;
  cv::Mat filtered;                         // the banded speckle filter's output, swapped with disparity
  cv::Mat disparity;                        // CV_16S, kDisparityScale per pixel
  std::vector<float> depth_of_fixed;        // z_C by fixed-point disparity: fx b 16 / d
  std::vector<float> x_of_u, y_of_v;        // (u - cx) / fx, (v - cy) / fy
  std::vector<std::uint32_t> labels;        // label of each reprojected point
  std::vector<Eigen::Vector3f> v_by_label;  // the truth of the last reproject()
  bool labelled = false;
  Eigen::Matrix3f R_BC;
  Eigen::Vector3f p_BL_B;
  cv::Mat Q;  // the plain path's reprojection matrix
};

StereoPipeline::StereoPipeline(const StereoRig& rig, const MatcherParams& matcher,
                               const CloudFilterParams& filter)
    : rig_(rig), matcher_(matcher), filter_(filter), impl_(std::make_unique<Impl>()) {
  validate(matcher);
  validate(filter);
  if (rig.camera.width_px <= matcher.num_disparities + matcher.min_disparity + matcher.block_size) {
    core::rejectField("camera.width", std::to_string(static_cast<double>(rig.camera.width_px)),
                      "leaves no columns to match (num_disparities + block_size)");
  }
  auto& m = *impl_;
  m.matcher = makeMatcher(matcher);
  const int w = rig.camera.width_px, h = rig.camera.height_px;
  setMatchBands(0);
  m.disparity = cv::Mat(h, w, CV_16S, cv::Scalar(-kDisparityScale));
  const double fx = rig.camera.fx(), fb = fx * rig.baseline_m;
  const int max_fixed = (matcher.min_disparity + matcher.num_disparities) * kDisparityScale + 1;
  m.depth_of_fixed.assign(static_cast<std::size_t>(max_fixed) + 1, std::numeric_limits<float>::infinity());
  for (int d = 1; d <= max_fixed; ++d) {
    m.depth_of_fixed[static_cast<std::size_t>(d)] = static_cast<float>(fb * kDisparityScale / d);
  }
  m.x_of_u.resize(static_cast<std::size_t>(w));
  m.y_of_v.resize(static_cast<std::size_t>(h));
  for (int u = 0; u < w; ++u)
    m.x_of_u[static_cast<std::size_t>(u)] = static_cast<float>((u - rig.camera.cx()) / fx);
  for (int v = 0; v < h; ++v)
    m.y_of_v[static_cast<std::size_t>(v)] = static_cast<float>((v - rig.camera.cy()) / fx);
  m.R_BC = rig.R_BC().cast<float>();
  m.p_BL_B = rig.p_BL_B.cast<float>();
  // Q of cv::stereoRectify for this rig: W = d / b, Z = fx / W.
  m.Q = (cv::Mat_<double>(4, 4) << 1, 0, 0, -rig.camera.cx(), 0, 1, 0, -rig.camera.cy(), 0, 0, 0, fx, 0, 0,
         1.0 / rig.baseline_m, 0);
}

StereoPipeline::~StereoPipeline() = default;

void StereoPipeline::setMatchBands(int bands) {
  auto& m = *impl_;
  m.band_matchers.clear();
  m.band_disparity.clear();
  const int h = rig_.camera.height_px;
  if (bands <= 0) bands = cv::getNumThreads();
  // A band must be taller than its context, or the split costs more than it gains.
  bands = std::clamp(bands, 1, std::max(1, h / (4 * bandContextRows())));
  if (matcher_.type != MatcherType::kBlockMatching || bands == 1)
    return;  // SGBM's paths span the whole image
  MatcherParams band = matcher_;
  band.speckle_window_size = 0;  // over the whole map afterwards: speckles cross band edges
  for (int k = 0; k < bands; ++k) m.band_matchers.push_back(makeMatcher(band));
  m.band_disparity.resize(static_cast<std::size_t>(bands));
}

int StereoPipeline::matchBands() const {
  return impl_->band_matchers.empty() ? 1 : static_cast<int>(impl_->band_matchers.size());
}

// Rows of context a band needs on each side so that its own rows come out as in a whole-image match: half a
// block for the SAD window, one more for the sliding sums, one more for the Sobel prefilter.
int StereoPipeline::bandContextRows() const {
  return matcher_.block_size / 2 + 2;
}

// The speckle filter in bands too. A speckle (a 4-connected component of similar disparities) of at most S
// pixels spans at most S rows, and a larger component reaching a band's row reaches at least S + 1 pixels
// within S rows of it: so filtering each band with S rows of context above and below, from the whole map,
// decides every pixel of the band as the whole-image filter does. Bands read the map and write a copy.
void StereoPipeline::filterSpecklesBanded(Impl& m, int bands, int h) const {
  const std::int16_t invalid = static_cast<std::int16_t>((matcher_.min_disparity - 1) * kDisparityScale);
  const int ctx = matcher_.speckle_window_size;
  if (bands < 2 || ctx >= h / bands) {
    cv::filterSpeckles(m.disparity, invalid, matcher_.speckle_window_size, matcher_.speckle_range,
                       m.speckle_buffer);
    return;
  }
  m.filtered.create(m.disparity.size(), m.disparity.type());
  m.speckle_bands.resize(static_cast<std::size_t>(bands));
  cv::parallel_for_(
      cv::Range(0, bands),
      [&](const cv::Range& range) {
        for (int k = range.start; k < range.end; ++k) {
          const int row0 = k * h / bands, row1 = (k + 1) * h / bands;
          const int in0 = std::max(0, row0 - ctx), in1 = std::min(h, row1 + ctx);
          auto& band = m.speckle_bands[static_cast<std::size_t>(k)];
          m.disparity.rowRange(in0, in1).copyTo(band.map);
          cv::filterSpeckles(band.map, invalid, matcher_.speckle_window_size, matcher_.speckle_range,
                             band.buffer);
          band.map.rowRange(row0 - in0, row1 - in0).copyTo(m.filtered.rowRange(row0, row1));
        }
      },
      bands);
  std::swap(m.disparity, m.filtered);
}

bool StereoPipeline::match(const GrayView& left, const GrayView& right) {
  auto& m = *impl_;
  const int w = rig_.camera.width_px, h = rig_.camera.height_px;
  if (!left.data || !right.data || left.width != w || left.height != h || right.width != w ||
      right.height != h) {
    m.disparity.setTo(cv::Scalar(-kDisparityScale));
    return false;
  }
  // OpenCV wants non-const Mats; compute() only reads its inputs.
  const cv::Mat l(h, w, CV_8UC1, const_cast<std::uint8_t*>(left.data));
  const cv::Mat r(h, w, CV_8UC1, const_cast<std::uint8_t*>(right.data));
  try {
    if (m.band_matchers.empty()) {
      m.matcher->compute(l, r, m.disparity);
      return true;
    }
    // OpenCV's own split of StereoBM gives 752x480 three stripes, so on two threads one does two thirds of
    // the work. Equal bands, one per thread, each with its context; nested parallel loops in OpenCV run
    // serially.
    const int bands = static_cast<int>(m.band_matchers.size()), ctx = bandContextRows();
    std::atomic<bool> failed{false};
    cv::parallel_for_(
        cv::Range(0, bands),
        [&](const cv::Range& range) {
          for (int k = range.start; k < range.end; ++k) {
            const int row0 = k * h / bands, row1 = (k + 1) * h / bands;
            int in0 = std::max(0, row0 - ctx), in1 = std::min(h, row1 + ctx);
            // The Sobel prefilter works on pairs of rows and fills an odd last row with a constant: a band
            // that ends at the image's bottom must have the parity of the image.
            if ((in1 - in0) % 2 != h % 2) {
              if (in0 > 0)
                --in0;
              else
                ++in1;
            }
            auto& band = m.band_disparity[static_cast<std::size_t>(k)];
            try {
              m.band_matchers[static_cast<std::size_t>(k)]->compute(l.rowRange(in0, in1),
                                                                    r.rowRange(in0, in1), band);
              band.rowRange(row0 - in0, row1 - in0).copyTo(m.disparity.rowRange(row0, row1));
            } catch (...) {  // OpenCV's or an allocation's: the band, and so the frame, has no data
              failed = true;
            }
          }
        },
        bands);
    if (!failed && matcher_.speckle_window_size > 0) filterSpecklesBanded(m, bands, h);
    if (failed) {
      m.disparity.setTo(cv::Scalar(-kDisparityScale));
      return false;
    }
  } catch (...) {
    m.disparity.setTo(cv::Scalar(-kDisparityScale));  // the tick degrades to no data
    return false;
  }
  return true;
}

void StereoPipeline::setDisparity(std::span<const std::int16_t> d) {
  auto& disp = impl_->disparity;
  if (d.size() != disp.total()) return;
  std::copy(d.begin(), d.end(), disp.ptr<std::int16_t>());
}

std::span<const std::int16_t> StereoPipeline::disparity() const {
  return {impl_->disparity.ptr<std::int16_t>(), impl_->disparity.total()};
}

double StereoPipeline::depthOf(std::int16_t d) const {
  if (d <= 0) return std::numeric_limits<double>::infinity();
  return rig_.camera.fx() * rig_.baseline_m * kDisparityScale / d;
}

void StereoPipeline::reproject(const VelocityLabels* truth, Cloud& out) {
  auto& m = *impl_;
  out.clear();
  m.labels.clear();
  const int w = rig_.camera.width_px, h = rig_.camera.height_px;
  const auto zmin = static_cast<float>(filter_.min_depth_m), zmax = static_cast<float>(filter_.max_depth_m);
  const auto n_fixed = static_cast<int>(m.depth_of_fixed.size());
  // OpenCV marks invalid matches (min_disparity - 1) * 16: with a positive min_disparity that is positive.
  const int min_fixed = std::max(1, matcher_.min_disparity * kDisparityScale);
  // p_B = R_BC (x z, y z, z) + p_BL = z (x c0 + y c1 + c2) + p_BL, with c_k the columns of R_BC.
  const Eigen::Vector3f c0 = m.R_BC.col(0), c1 = m.R_BC.col(1), c2 = m.R_BC.col(2);
  const int step = filter_.pixel_stride;
  for (int v = 0; v < h; v += step) {
    const std::int16_t* row = m.disparity.ptr<std::int16_t>(v);
    const Eigen::Vector3f row_dir = m.y_of_v[static_cast<std::size_t>(v)] * c1 + c2;
    for (int u = 0; u < w; u += step) {
      const int d = row[u];
      if (d < min_fixed || d >= n_fixed) continue;  // invalid match
      const float z = m.depth_of_fixed[static_cast<std::size_t>(d)];
      if (z < zmin || z > zmax) continue;
      out.points_B.push_back(z * (m.x_of_u[static_cast<std::size_t>(u)] * c0 + row_dir) + m.p_BL_B);
      if (truth && truth->labels) m.labels.push_back(truthLabel(*truth, u, v, w, h, matcher_.block_size / 2));
    }
  }
  out.n_reprojected = out.points_B.size();
  m.labelled = truth && truth->labels;
  m.v_by_label.clear();
  if (m.labelled) {
    m.v_by_label.assign(truth->v_WP_B_by_label.begin(), truth->v_WP_B_by_label.end());
    velocitiesFromLabels(out, m.v_by_label, m.labels);
  }
}

void StereoPipeline::voxel(Cloud& out) {
  // The labels of reproject() travel with the points; velocities are looked up again per centroid.
  auto& m = *impl_;
  if (m.labelled && m.labels.size() == out.points_B.size()) {
    voxelImpl(out, filter_.voxel_leaf_m, m.v_by_label, &m.labels);
  } else {
    voxelImpl(out, filter_.voxel_leaf_m, {}, nullptr);
  }
}

void StereoPipeline::process(const GrayView& left, const GrayView& right, const VelocityLabels* truth,
                             Cloud& out) {
  if (!match(left, right)) {
    out.clear();
    out.failed = true;
    return;
  }
  reproject(truth, out);
  voxel(out);
}

void StereoPipeline::plainPath(Cloud& out) {
  auto& m = *impl_;
  cv::Mat disp_f, xyz;
  m.disparity.convertTo(disp_f, CV_32F, 1.0 / kDisparityScale);
  cv::reprojectImageTo3D(disp_f, xyz, m.Q, true);  // missing disparities go to z = 10000
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud_C(new pcl::PointCloud<pcl::PointXYZ>);
  cloud_C->reserve(xyz.total());
  const auto zmin = static_cast<float>(filter_.min_depth_m), zmax = static_cast<float>(filter_.max_depth_m);
  for (int v = 0; v < xyz.rows; ++v) {
    const auto* row = xyz.ptr<cv::Vec3f>(v);
    for (int u = 0; u < xyz.cols; ++u) {
      const cv::Vec3f& p = row[u];
      if (std::isfinite(p[2]) && p[2] >= zmin && p[2] <= zmax)
        cloud_C->push_back(pcl::PointXYZ(p[0], p[1], p[2]));
    }
  }
  out.clear();
  out.n_reprojected = cloud_C->size();
  pcl::PointCloud<pcl::PointXYZ> thinned;
  if (filter_.voxel_leaf_m > 0.0 && !cloud_C->empty()) {
    pcl::VoxelGrid<pcl::PointXYZ> grid;
    grid.setInputCloud(cloud_C);
    const auto leaf = static_cast<float>(filter_.voxel_leaf_m);
    grid.setLeafSize(leaf, leaf, leaf);
    grid.filter(thinned);
  } else {
    thinned = *cloud_C;
  }
  out.points_B.reserve(thinned.size());
  for (const auto& p : thinned) out.points_B.push_back(m.R_BC * Eigen::Vector3f(p.x, p.y, p.z) + m.p_BL_B);
}

void depthCloud(const PinholeCamera& camera, const Eigen::Isometry3d& X_BC, const DepthView& depth,
                const CloudFilterParams& filter, const VelocityLabels* truth, Cloud& out) {
  out.clear();
  const int w = camera.width_px, h = camera.height_px;
  if (!depth.data || depth.width != w || depth.height != h) {
    out.failed = true;
    return;
  }
  const auto fx = static_cast<float>(camera.fx()), cx = static_cast<float>(camera.cx()),
             cy = static_cast<float>(camera.cy());
  const Eigen::Matrix3f R = X_BC.linear().cast<float>();
  const Eigen::Vector3f t = X_BC.translation().cast<float>();
  const auto zmin = static_cast<float>(filter.min_depth_m), zmax = static_cast<float>(filter.max_depth_m);
  const bool labelled = truth && truth->labels;
  std::vector<std::uint32_t> labels;
  const int step = filter.pixel_stride;
  for (int v = 0; v < h; v += step) {
    const float y = (static_cast<float>(v) - cy) / fx;
    for (int u = 0; u < w; u += step) {
      const std::size_t i = static_cast<std::size_t>(v * w + u);
      const float z = depth.data[i];
      if (!(z >= zmin && z <= zmax)) continue;  // also drops NaN and no-return pixels
      out.points_B.push_back(R * Eigen::Vector3f((static_cast<float>(u) - cx) / fx * z, y * z, z) + t);
      if (labelled) labels.push_back(truth->labels[i]);
    }
  }
  out.n_reprojected = out.points_B.size();
  voxelImpl(out, filter.voxel_leaf_m, labelled ? truth->v_WP_B_by_label : std::span<const Eigen::Vector3f>{},
            labelled ? &labels : nullptr);
}

void voxelFilter(Cloud& cloud, double leaf_m) {
  voxelImpl(cloud, leaf_m, {}, nullptr);
}

}  // namespace pav::avoidance
