// The stereo pipeline against rendered ground truth (trainer/render), the
// depth camera, the camera-to-body transform, the voxel grid and bad input.
#include "avoidance/perception.hpp"

#include <algorithm>
#include <array>
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <map>
#include <vector>

#include "avoidance/field.hpp"
#include "core/random.hpp"
#include "trainer/render/gl/render.hpp"

namespace {

using pav::avoidance::Cloud;
using pav::avoidance::CloudFilterParams;
using pav::avoidance::MatcherParams;
using pav::avoidance::StereoPipeline;
using pav::avoidance::StereoRig;
using pav::trainer::EyeImage;
using pav::trainer::RenderScene;

// A rig on a vehicle at the world origin, level, heading +x: body = world.
struct Pair {
  EyeImage left, right;
};

RenderScene wallAhead(double depth_m, bool textured, const StereoRig& rig) {
  RenderScene scene;
  scene.ground = pav::trainer::GroundStyle::kNone;
  pav::trainer::RenderBox wall;
  wall.center_W = Eigen::Vector3d(rig.p_BL_B.x() + depth_m + 0.5, 0.0, 0.0);
  wall.size_m = Eigen::Vector3d(1.0, 30.0, 30.0);
  wall.textured = textured;
  scene.boxes.push_back(wall);
  return scene;
}

Pair renderPair(const RenderScene& scene, const StereoRig& rig) {
  pav::trainer::Renderer r(rig.camera);
  Pair p;
  r.render(scene, rig.X_BL(), p.left);
  r.render(scene, rig.X_BR(), p.right, false, false);
  return p;
}

pav::avoidance::GrayView view(const EyeImage& e) {
  return {e.grey.data(), e.width, e.height};
}

struct Overlap {
  std::size_t pixels = 0, valid = 0, within_3pct = 0;
};

// The overlap: columns the matcher can search (right of num_disparities), away from the block's border.
Overlap compare(const StereoPipeline& p, const EyeImage& left, const MatcherParams& m) {
  Overlap o;
  const auto d = p.disparity();
  const int half = m.block_size / 2;
  for (int v = half; v < left.height - half; ++v) {
    for (int u = m.num_disparities + half; u < left.width - half; ++u) {
      const std::size_t i = static_cast<std::size_t>(v * left.width + u);
      ++o.pixels;
      if (d[i] <= 0) continue;
      ++o.valid;
      const double z = p.depthOf(d[i]), z_true = left.depth_m[i];
      if (std::abs(z - z_true) <= 0.03 * z_true) ++o.within_3pct;
    }
  }
  return o;
}

}  // namespace

TEST_CASE("stereo: a textured plane 3 m ahead reconstructs at its rendered depth", "[functional]") {
  StereoRig rig;
  MatcherParams m;
  const Pair pair = renderPair(wallAhead(3.0, true, rig), rig);
  StereoPipeline p(rig, m, CloudFilterParams{});
  REQUIRE(p.match(view(pair.left), view(pair.right)));
  const Overlap o = compare(p, pair.left, m);
  const double valid = double(o.valid) / double(o.pixels), good = double(o.within_3pct) / double(o.valid);
  INFO("valid " << valid << ", within 3 % " << good);
  CHECK(valid > 0.9);
  CHECK(good > 0.99);
  // The cloud: every point on the plane x_B = p_BL.x + 3 within 3 %.
  Cloud cloud;
  p.reproject(nullptr, cloud);
  REQUIRE(cloud.points_B.size() >= o.valid);
  std::size_t off = 0;
  for (const auto& q : cloud.points_B) off += std::abs(q.x() - (rig.p_BL_B.x() + 3.0)) > 0.09;
  CHECK(double(off) / double(cloud.points_B.size()) < 0.01);
}

TEST_CASE("stereo: SGBM reconstructs the same plane", "[functional]") {
  StereoRig rig;
  MatcherParams m;
  m.type = pav::avoidance::MatcherType::kSemiGlobal;
  m.block_size = 5;
  const Pair pair = renderPair(wallAhead(3.0, true, rig), rig);
  StereoPipeline p(rig, m, CloudFilterParams{});
  REQUIRE(p.match(view(pair.left), view(pair.right)));
  const Overlap o = compare(p, pair.left, m);
  CHECK(double(o.valid) / double(o.pixels) > 0.9);
  CHECK(double(o.within_3pct) / double(o.valid) > 0.99);
}

TEST_CASE("stereo: an untextured wall gives far fewer valid points than a textured one", "[functional]") {
  StereoRig rig;
  MatcherParams m;
  const auto valid = [&](bool textured) {
    const Pair pair = renderPair(wallAhead(3.0, textured, rig), rig);
    StereoPipeline p(rig, m, CloudFilterParams{});
    p.match(view(pair.left), view(pair.right));
    return compare(p, pair.left, m).valid;
  };
  const std::size_t textured = valid(true), plain = valid(false);
  INFO("textured " << textured << ", plain " << plain);
  CHECK(plain * 20 < textured);
}

TEST_CASE("depth camera: a plane 3 m ahead within 1 cm", "[functional]") {
  StereoRig rig;
  const Pair pair = renderPair(wallAhead(3.0, true, rig), rig);
  CloudFilterParams f;
  f.voxel_leaf_m = 0.0;
  Cloud cloud;
  const pav::avoidance::DepthView d{pair.left.depth_m.data(), pair.left.width, pair.left.height};
  pav::avoidance::depthCloud(rig.camera, rig.X_BL(), d, f, nullptr, cloud);
  REQUIRE(cloud.points_B.size() == pair.left.depth_m.size());
  double worst = 0.0;
  for (const auto& q : cloud.points_B)
    worst = std::max(worst, std::abs(double(q.x()) - (rig.p_BL_B.x() + 3.0)));
  CHECK(worst < 0.01);
}

TEST_CASE("camera to body: straight ahead in the optical frame is +x body, right is -y", "[unit]") {
  StereoRig rig;
  const Eigen::Matrix3d R = rig.R_BC();
  CHECK((R * Eigen::Vector3d::UnitZ()).isApprox(Eigen::Vector3d::UnitX()));
  CHECK((R * Eigen::Vector3d::UnitX()).isApprox(-Eigen::Vector3d::UnitY()));
  CHECK((R * Eigen::Vector3d::UnitY()).isApprox(-Eigen::Vector3d::UnitZ()));
  // The right eye sits to the right (-y) of the left one by the baseline.
  CHECK(
      (rig.X_BR().translation() - rig.X_BL().translation()).isApprox(Eigen::Vector3d(0, -rig.baseline_m, 0)));

  SECTION("through the pipeline: a disparity at the centre and one right of it") {
    CloudFilterParams f;
    f.voxel_leaf_m = 0.0;
    StereoPipeline p(rig, MatcherParams{}, f);
    const int w = rig.camera.width_px, h = rig.camera.height_px;
    std::vector<std::int16_t> d(static_cast<std::size_t>(w * h), -16);
    const int cu = w / 2, cv = h / 2;
    d[static_cast<std::size_t>(cv * w + cu)] = 12 * 16;        // ~3 m
    d[static_cast<std::size_t>(cv * w + cu + 200)] = 12 * 16;  // same depth, to the right in the image
    p.setDisparity(d);
    Cloud cloud;
    p.reproject(nullptr, cloud);
    REQUIRE(cloud.points_B.size() == 2);
    const Eigen::Vector3f rel0 = cloud.points_B[0] - rig.p_BL_B.cast<float>();
    const Eigen::Vector3f rel1 = cloud.points_B[1] - rig.p_BL_B.cast<float>();
    CHECK(rel0.x() == Approx(rig.camera.fx() * rig.baseline_m / 12.0).epsilon(1e-5));
    CHECK(std::abs(rel0.y()) < 0.01);
    CHECK(rel1.y() < -1.0);  // right is -y
    CHECK(rel1.x() == Approx(rel0.x()));
  }

  SECTION("a camera yawed 90 deg left looks along +y body") {
    StereoRig left = rig;
    left.rpy_deg = Eigen::Vector3d(0, 0, 90);
    CHECK((left.R_BC() * Eigen::Vector3d::UnitZ()).isApprox(Eigen::Vector3d::UnitY()));
  }
}

TEST_CASE("voxel grid: the leaf bounds the count, centroids stay inside the cloud's box", "[unit]") {
  pav::core::Rng rng(7);
  Cloud c;
  for (int i = 0; i < 20000; ++i) {
    c.points_B.emplace_back(float(rng.uniform(2.0, 3.0)), float(rng.uniform(-0.5, 0.5)),
                            float(rng.uniform(0, 1)));
  }
  for (double leaf : {0.05, 0.1, 0.25, 0.5}) {
    Cloud thin = c;
    pav::avoidance::voxelFilter(thin, leaf);
    const double cells = std::pow(std::floor(1.0 / leaf) + 1.0, 3.0);
    INFO("leaf " << leaf << ": " << thin.points_B.size());
    CHECK(double(thin.points_B.size()) <= cells);
    CHECK(double(thin.points_B.size()) >= std::pow(1.0 / leaf - 1.0, 3.0));  // a dense cloud fills most cubes
    for (const auto& p : thin.points_B) {
      REQUIRE(p.x() >= 2.0f);
      REQUIRE(p.x() <= 3.0f);
    }
  }
  Cloud none = c;
  pav::avoidance::voxelFilter(none, 0.0);
  CHECK(none.points_B.size() == c.points_B.size());
}

TEST_CASE("voxel grid: one centroid per occupied cube, as a brute-force grid computes them", "[unit]") {
  // Clouds below and above the size at which the grid is cut into slabs thinned in parallel.
  pav::core::Rng rng(11);
  for (const int n : {5000, 60000}) {
    Cloud c;
    for (int i = 0; i < n; ++i) {
      c.points_B.emplace_back(float(rng.uniform(1.0, 9.0)), float(rng.uniform(-3.0, 3.0)),
                              float(rng.uniform(-1.0, 2.0)));
    }
    const float leaf = 0.1f, inverse = 1.0f / leaf;
    std::map<std::array<int, 3>, std::pair<Eigen::Vector3d, int>> cubes;
    for (const auto& p : c.points_B) {
      const std::array<int, 3> key{int(std::floor(p.z() * inverse)), int(std::floor(p.y() * inverse)),
                                   int(std::floor(p.x() * inverse))};
      auto& [sum, count] = cubes[key];
      if (count == 0) sum.setZero();
      sum += p.cast<double>();
      ++count;
    }
    pav::avoidance::voxelFilter(c, leaf);
    INFO(n << " points");
    REQUIRE(c.points_B.size() == cubes.size());
    // Same cubes in the same order (ascending z, then y, then x), centroids to float rounding.
    std::size_t i = 0;
    double worst = 0.0;
    for (const auto& [key, cube] : cubes) {
      const Eigen::Vector3d centroid = cube.first / cube.second;
      worst = std::max(worst, (c.points_B[i++].cast<double>() - centroid).norm());
    }
    CHECK(worst < 1e-5);
  }
}

TEST_CASE("empty cloud, all-invalid disparity and NaN points: no force, no crash", "[unit]") {
  const pav::avoidance::FieldParams field;
  const Eigen::Vector3d v(1.0, 0.0, 0.0);
  SECTION("empty cloud") {
    Cloud c;
    pav::avoidance::voxelFilter(c, 0.1);
    CHECK(c.points_B.empty());
    CHECK(pav::avoidance::cloudField(field, c.points_B, v).force_total_B.isZero(0.0));
  }
  SECTION("all-invalid disparity") {
    StereoRig rig;
    StereoPipeline p(rig, MatcherParams{}, CloudFilterParams{});
    p.setDisparity(std::vector<std::int16_t>(rig.camera.width_px * rig.camera.height_px, -16));
    Cloud c;
    p.reproject(nullptr, c);
    p.voxel(c);
    CHECK(c.points_B.empty());
    CHECK(pav::avoidance::cloudField(field, c.points_B, v).force_total_B.isZero(0.0));
    // Images of the wrong size: no match, an empty cloud.
    std::vector<std::uint8_t> tiny(100, 0);
    p.process({tiny.data(), 10, 10}, {tiny.data(), 10, 10}, nullptr, c);
    CHECK(c.points_B.empty());
  }
  SECTION("NaN points") {
    const float nan = std::numeric_limits<float>::quiet_NaN();
    Cloud c;
    c.points_B = {Eigen::Vector3f(nan, 0, 0), Eigen::Vector3f(1, nan, 0), Eigen::Vector3f(0, 0, nan)};
    const auto raw = pav::avoidance::cloudField(field, c.points_B, v);
    CHECK(raw.force_total_B.isZero(0.0));
    CHECK(raw.n_nonfinite == 3);
    pav::avoidance::voxelFilter(c, 0.1);
    CHECK(c.points_B.empty());
  }
}

TEST_CASE("the plain path (full-image reprojectImageTo3D) agrees with the fast path", "[functional]") {
  StereoRig rig;
  const Pair pair = renderPair(wallAhead(3.0, true, rig), rig);
  StereoPipeline p(rig, MatcherParams{}, CloudFilterParams{});
  REQUIRE(p.match(view(pair.left), view(pair.right)));
  Cloud fast, plain;
  p.reproject(nullptr, fast);
  Cloud fast_all = fast;
  p.voxel(fast);
  p.plainPath(plain);
  CHECK(plain.n_reprojected == fast_all.points_B.size());
  // Same voxels (the grids are aligned to different frames, so counts differ by the boundary cubes only).
  const double ratio = double(plain.points_B.size()) / double(fast.points_B.size());
  CHECK(ratio == Approx(1.0).margin(0.25));
  const auto field = pav::avoidance::FieldParams{};
  const auto a = pav::avoidance::cloudField(field, fast.points_B, Eigen::Vector3d::Zero());
  const auto b = pav::avoidance::cloudField(field, plain.points_B, Eigen::Vector3d::Zero());
  CHECK(a.force_total_B.x() == Approx(b.force_total_B.x()).epsilon(0.02));
}

// A street: textured ground, textured boxes at several depths and one plain facade, so the map has fine
// structure, depth edges, invalid regions and speckles.
RenderScene street() {
  RenderScene scene;
  scene.ground = pav::trainer::GroundStyle::kTextured;
  const double boxes[][4] = {
      {3.0, 0.6, 1.0, 1}, {5.0, -1.5, 1.5, 1}, {8.0, 2.5, 2.0, 0}, {12.0, -4.0, 4.0, 1}};
  std::uint8_t label = 1;
  for (const auto& b : boxes) {
    pav::trainer::RenderBox box;
    box.center_W = Eigen::Vector3d(b[0], b[1], b[2]);
    box.size_m = Eigen::Vector3d(1.0, 1.2, 2.0 * b[2]);
    box.textured = b[3] > 0;
    box.label = label++;
    box.texture_offset = Eigen::Vector2d(0.1 * label, 0.3 * label);
    scene.boxes.push_back(box);
  }
  return scene;
}

Pair renderStreet(const StereoRig& rig, bool with_depth) {
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
  X_WB.translation() = Eigen::Vector3d(0.0, 0.0, 1.2);
  X_WB.linear() = Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  pav::trainer::Renderer r(rig.camera);
  Pair pair;
  const RenderScene scene = street();
  r.render(scene, X_WB * rig.X_BL(), pair.left, with_depth, false);
  r.render(scene, X_WB * rig.X_BR(), pair.right, false, false);
  return pair;
}

TEST_CASE("stereo on a street: depth error against the rendered depth, pixel by pixel", "[functional]") {
  // A regression guard on the whole chain (texture, render, matcher, disparity-to-depth). Measured here:
  // median 0.42 %, p95 2.5 %, 1.6 % of the matches off by more than 5 %. With nearest-texel sampling inside
  // the mip level (a render 20 % faster) the figures were 0.57 %, 3.2 % and 1.9 %, and on the benchmark's
  // ground-heavy street 0.9 %, 5.3 % and 5.6 % against 0.6 %, 2.8 % and 1.3 %: so the renderer keeps
  // bilinear.
  StereoRig rig;
  const Pair pair = renderStreet(rig, true);
  StereoPipeline p(rig, MatcherParams{}, CloudFilterParams{});
  REQUIRE(p.match(view(pair.left), view(pair.right)));
  const auto d = p.disparity();
  std::vector<double> errors;
  std::size_t in_range = 0;
  for (std::size_t i = 0; i < d.size(); ++i) {
    const double z = pair.left.depth_m[i];
    if (!(z > 0.6 && z < 10.0)) continue;
    ++in_range;
    if (d[i] > 0) errors.push_back(std::abs(p.depthOf(d[i]) - z) / z);
  }
  std::sort(errors.begin(), errors.end());
  const double valid = double(errors.size()) / double(in_range), median = errors[errors.size() / 2],
               p95 = errors[errors.size() * 95 / 100];
  const double off =
      double(errors.end() - std::upper_bound(errors.begin(), errors.end(), 0.05)) / double(errors.size());
  INFO("valid " << valid << ", median " << median << ", p95 " << p95 << ", > 5 %: " << off);
  CHECK(valid > 0.7);
  CHECK(median < 0.007);
  CHECK(p95 < 0.035);
  CHECK(off < 0.03);
}

TEST_CASE("banded block matching gives the disparities of one whole-image StereoBM call", "[functional]") {
  // The street has speckles crossing every band edge. Configurations: the default matcher with and without
  // the speckle filter; a small block with a small speckle window (banded speckles up to 7 bands); a large
  // block with a left-right check and a minimum disparity; an odd image height (the other row parity).
  struct Config {
    int height, block, speckle, min_disparity, disp12;
  };
  const Config configs[] = {{480, 15, 100, 0, -1},
                            {480, 15, 0, 0, -1},
                            {480, 5, 20, 0, -1},
                            {480, 21, 100, 4, 1},
                            {479, 15, 20, 0, -1}};
  for (const auto& c : configs) {
    StereoRig rig;
    rig.camera.height_px = c.height;
    const Pair pair = renderStreet(rig, false);
    MatcherParams m;
    m.block_size = c.block;
    m.speckle_window_size = c.speckle;
    m.min_disparity = c.min_disparity;
    m.disp12_max_diff = c.disp12;
    StereoPipeline whole(rig, m, CloudFilterParams{});
    whole.setMatchBands(1);
    REQUIRE(whole.matchBands() == 1);
    REQUIRE(whole.match(view(pair.left), view(pair.right)));
    const std::vector<std::int16_t> expected(whole.disparity().begin(), whole.disparity().end());
    std::size_t valid = 0;
    for (const auto d : expected) valid += d >= c.min_disparity * pav::avoidance::kDisparityScale;
    REQUIRE(valid > expected.size() / 4);
    if (c.min_disparity > 0) {
      // OpenCV marks invalid matches (min_disparity - 1) * 16, a positive number: none of them is a point.
      CloudFilterParams far;
      far.max_depth_m = 1000.0;
      StereoPipeline p(rig, m, far);
      Cloud cloud;
      REQUIRE(p.match(view(pair.left), view(pair.right)));
      p.reproject(nullptr, cloud);
      CHECK(cloud.points_B.size() == valid);
    }
    for (const int bands : {2, 3, 4, 7}) {
      StereoPipeline banded(rig, m, CloudFilterParams{});
      banded.setMatchBands(bands);
      REQUIRE(banded.matchBands() == bands);
      REQUIRE(banded.match(view(pair.left), view(pair.right)));
      std::size_t differ = 0;
      const auto got = banded.disparity();
      for (std::size_t i = 0; i < expected.size(); ++i) differ += got[i] != expected[i];
      INFO("height " << c.height << ", block " << c.block << ", speckle window " << c.speckle
                     << ", min disparity " << c.min_disparity << ", " << bands << " bands: " << differ
                     << " pixels differ");
      CHECK(differ == 0);
    }
  }
  // The speckle filter had speckles to remove.
  StereoRig rig;
  const Pair pair = renderStreet(rig, false);
  const auto validCount = [&](int speckle) {
    MatcherParams m;
    m.speckle_window_size = speckle;
    StereoPipeline p(rig, m, CloudFilterParams{});
    p.match(view(pair.left), view(pair.right));
    std::size_t valid = 0;
    for (const auto d : p.disparity()) valid += d > 0;
    return valid;
  };
  CHECK(validCount(100) < validCount(0));
}

TEST_CASE("a capture that cannot be matched is marked failed, an empty view is not", "[unit]") {
  StereoRig rig;
  StereoPipeline p(rig, MatcherParams{}, CloudFilterParams{});
  const std::vector<std::uint8_t> small(100 * 100, 128), uniform(752u * 480u, 128);
  Cloud cloud;
  p.process({small.data(), 100, 100}, {small.data(), 100, 100}, nullptr, cloud);
  CHECK(cloud.failed);
  CHECK(cloud.points_B.empty());
  // A uniform (sky-only) pair matches fine and finds nothing: empty, but not a failure.
  p.process({uniform.data(), 752, 480}, {uniform.data(), 752, 480}, nullptr, cloud);
  CHECK_FALSE(cloud.failed);
  CHECK(cloud.points_B.empty());
  const std::vector<float> depth(100 * 100, 2.0f);
  pav::avoidance::depthCloud(rig.camera, rig.X_BL(), {depth.data(), 100, 100}, CloudFilterParams{}, nullptr,
                             cloud);
  CHECK(cloud.failed);
}
