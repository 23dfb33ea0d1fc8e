#include "avoidance/field.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <vector>

#include "core/random.hpp"

using Eigen::Vector3d;
using Eigen::Vector3f;
using pav::avoidance::cloudField;
using pav::avoidance::cloudFieldReference;
using pav::avoidance::FieldMode;
using pav::avoidance::FieldParams;
using pav::avoidance::pointField;

namespace {

Vector3d randomVector(pav::core::Rng& rng, double lo, double hi) {
  return {rng.uniform(lo, hi), rng.uniform(lo, hi), rng.uniform(lo, hi)};
}

// The potential as a function of the vehicle's own position and velocity,
// the obstacle point held fixed: the function eq 5 differentiates.
double potentialAt(const FieldParams& params, const Vector3d& p_v, const Vector3d& v_v, const Vector3d& p_o,
                   const Vector3d& v_o) {
  return pointField(params, p_o - p_v, v_v, v_o).potential;
}

}  // namespace

TEST_CASE("force equals -(grad_p U + grad_v U) by central differences", "[unit]") {
  FieldParams params;
  params.fov_h_deg = params.fov_v_deg = 360.0;  // FOV edges are tested separately
  const FieldMode mode = GENERATE(FieldMode::kDynamic, FieldMode::kStatic);
  params.mode = mode;
  pav::core::Rng rng(20260101);
  int checked = 0;
  for (int trial = 0; trial < 4000 && checked < 500; ++trial) {
    const Vector3d p_v = randomVector(rng, -3.0, 3.0);
    const Vector3d p_o = p_v + randomVector(rng, -5.0, 5.0);
    const Vector3d v_v = randomVector(rng, -4.0, 4.0);
    const Vector3d v_o = trial % 2 ? Vector3d(randomVector(rng, -2.0, 2.0)) : Vector3d::Zero();
    const auto pf = pointField(params, p_o - p_v, v_v, v_o);
    // Stay clear of the branch boundaries, where U is not differentiable.
    const double gap =
        pf.r_m - std::max(pf.v_vo_mps, 0.0) * std::max(pf.v_vo_mps, 0.0) / (2.0 * params.a_max_mps2);
    if (!pf.in_set || pf.potential == 0.0 || gap < 0.2 || gap > params.r_soi_m - 0.2) continue;
    if (mode == FieldMode::kDynamic && pf.v_vo_mps < 0.05) continue;
    ++checked;
    // h = 1e-6 balances truncation (h^2 U''' ~ 1e-10) and rounding (eps U / h ~ 1e-9).
    const double h = 1e-6;
    Vector3d grad_p, grad_v;
    for (int k = 0; k < 3; ++k) {
      const Vector3d e = Vector3d::Unit(k) * h;
      grad_p[k] =
          (potentialAt(params, p_v + e, v_v, p_o, v_o) - potentialAt(params, p_v - e, v_v, p_o, v_o)) /
          (2 * h);
      grad_v[k] =
          (potentialAt(params, p_v, v_v + e, p_o, v_o) - potentialAt(params, p_v, v_v - e, p_o, v_o)) /
          (2 * h);
    }
    const Vector3d expected = -(grad_p + grad_v);
    INFO("p_BP_B " << (p_o - p_v).transpose() << " v_rel " << (v_v - v_o).transpose());
    REQUIRE((pf.force_B - expected).norm() <= 1e-5 * std::max(1.0, expected.norm()));
  }
  REQUIRE(checked >= 300);
}

TEST_CASE("Figure 2: r_soi 30, r_m 5, mu 200", "[unit]") {
  FieldParams params;
  params.mu = 200.0;
  params.r_soi_m = 30.0;
  params.a_max_mps2 = 5.0;
  // An approach speed with v^2 / (2 a) = 5 m, straight at a point ahead.
  const Vector3d v(std::sqrt(50.0), 0.0, 0.0);
  auto at = [&](double r) { return pointField(params, Vector3d(r, 0, 0), v); };
  CHECK(at(6.0).potential == Approx(200.0 * (1.0 - 1.0 / 30.0)));
  CHECK(at(10.0).potential == Approx(200.0 * (1.0 / 5.0 - 1.0 / 30.0)));
  CHECK(at(20.0).potential == Approx(200.0 * (1.0 / 15.0 - 1.0 / 30.0)));
  CHECK(at(34.9).potential == Approx(200.0 * (1.0 / 29.9 - 1.0 / 30.0)));
  CHECK(at(35.0).potential == 0.0);  // r - r_m >= r_soi
  CHECK(at(50.0).potential == 0.0);
  CHECK(std::isinf(at(5.0).potential));  // r = r_m: undefined in the figure, infinite in eq 3
  CHECK(std::isinf(at(4.0).potential));
  // Head-on, v - v_vo n = 0: only eq 11 acts, -mu / (r - r_m)^2 (1 + v/a) along n.
  const auto f = at(10.0).force_B;
  CHECK(f.x() == Approx(-200.0 / 25.0 * (1.0 + std::sqrt(50.0) / 5.0)));
  CHECK(f.y() == 0.0);
  CHECK(f.z() == 0.0);
}

TEST_CASE("no force outside the SOI or when receding", "[unit]") {
  FieldParams params;
  const Vector3d p(3.0, 0.5, -0.2);
  CHECK(pointField(params, p, Vector3d(1.0, 0, 0)).force_B.norm() > 0.0);
  SECTION("receding: v_vo <= 0 is in U but pushes nothing") {
    const auto pf = pointField(params, p, Vector3d(-1.0, 0, 0));
    CHECK(pf.in_set);
    CHECK(pf.potential == 0.0);
    CHECK(pf.force_B.isZero(0.0));
  }
  SECTION("beyond r_soi + r_m") {
    const auto pf = pointField(params, Vector3d(5.3, 0, 0), Vector3d(1.0, 0, 0));  // r_m = 0.1
    CHECK_FALSE(pf.in_set);
    CHECK(pf.force_B.isZero(0.0));
  }
  SECTION("a moving obstacle closing on a hovering vehicle pushes it") {
    const auto pf = pointField(params, Vector3d(3.0, 0, 0), Vector3d::Zero(), Vector3d(-2.0, 0, 0));
    CHECK(pf.v_vo_mps == Approx(2.0));
    CHECK(pf.force_B.x() < 0.0);
  }
}

TEST_CASE("inside the braking distance the force stays finite and points away", "[unit]") {
  FieldParams params;
  const auto pf = pointField(params, Vector3d(1.0, 0.1, 0.0), Vector3d(5.0, 0, 0));  // r_m = 2.5 m > r
  CHECK(pf.beyond_braking);
  CHECK(std::isinf(pf.potential));
  CHECK(pf.force_B.allFinite());
  CHECK(pf.force_B.x() < 0.0);
}

TEST_CASE("FOV masks points outside the frustum (eq 4 as 'and')", "[unit]") {
  FieldParams params;
  params.mode = FieldMode::kStatic;
  params.fov_h_deg = 98.0;
  params.fov_v_deg = 60.0;
  auto bearing = [](double az_deg, double el_deg, double r) {
    // az in the x-y plane, el in the x-z plane, as the frustum test reads them
    const double x = r / std::sqrt(1.0 + std::pow(std::tan(az_deg * M_PI / 180), 2) +
                                   std::pow(std::tan(el_deg * M_PI / 180), 2));
    return Vector3d(x, x * std::tan(az_deg * M_PI / 180), x * std::tan(el_deg * M_PI / 180));
  };
  CHECK(pointField(params, bearing(48.0, 0.0, 2.0), Vector3d::Zero()).in_fov);
  CHECK(pointField(params, bearing(-48.0, 0.0, 2.0), Vector3d::Zero()).in_fov);
  CHECK_FALSE(pointField(params, bearing(50.0, 0.0, 2.0), Vector3d::Zero()).in_fov);
  CHECK(pointField(params, bearing(0.0, 29.0, 2.0), Vector3d::Zero()).in_fov);
  CHECK_FALSE(pointField(params, bearing(0.0, -31.0, 2.0), Vector3d::Zero()).in_fov);
  // Inside the horizontal FOV but not the vertical one: the printed "or" would let it in.
  const auto out = pointField(params, bearing(10.0, 40.0, 2.0), Vector3d::Zero());
  CHECK_FALSE(out.in_fov);
  CHECK(out.force_B.isZero(0.0));
  CHECK_FALSE(pointField(params, Vector3d(-2.0, 0, 0), Vector3d::Zero()).in_fov);  // behind
  params.fov_h_deg = params.fov_v_deg = 360.0;
  CHECK(pointField(params, Vector3d(-2.0, 0, 0), Vector3d::Zero()).in_fov);
}

TEST_CASE("a left-right symmetric cloud gives no lateral force", "[unit]") {
  FieldParams params;
  pav::core::Rng rng(7);
  std::vector<Vector3f> cloud;
  for (int i = 0; i < 301; ++i) {
    const Vector3f p(static_cast<float>(rng.uniform(1.0, 4.0)), static_cast<float>(rng.uniform(0.0, 2.0)),
                     static_cast<float>(rng.uniform(-1.0, 1.0)));
    cloud.push_back(p);
    cloud.emplace_back(p.x(), -p.y(), p.z());
  }
  const Vector3d v(1.5, 0.0, 0.3);
  const auto ref = cloudFieldReference(params, cloud, v);
  const auto fast = cloudField(params, cloud, v);
  REQUIRE(ref.n_in_set > 100);
  CHECK(std::abs(ref.force_total_B.y()) <= 1e-12 * ref.force_total_B.norm());
  // Float lanes sum the mirrored pairs in different orders.
  CHECK(std::abs(fast.force_total_B.y()) <= 1e-5 * fast.force_total_B.norm());
  CHECK(ref.force_total_B.x() < 0.0);
}

TEST_CASE("the SIMD cloud path matches the double reference", "[unit]") {
  const FieldMode mode = GENERATE(FieldMode::kDynamic, FieldMode::kStatic);
  const std::size_t n = GENERATE(0u, 1u, 3u, 4u, 5u, 1023u, 1024u, 1025u, 5000u);
  FieldParams params;
  params.mode = mode;
  pav::core::Rng rng(1234 + n);
  std::vector<Vector3f> cloud(n);
  for (auto& p : cloud) p = randomVector(rng, -6.0, 6.0).cast<float>();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  if (n > 10) {
    cloud[3].y() = nan;
    cloud[7].x() = inf;
    cloud[9] = Vector3f::Zero();
  }
  const Vector3d v(2.0, -0.5, 0.4);
  const auto ref = cloudFieldReference(params, cloud, v);
  const auto fast = cloudField(params, cloud, v);
  INFO("n " << n);
  CHECK(fast.n_points == ref.n_points);
  CHECK(fast.n_in_set == ref.n_in_set);
  CHECK(fast.n_nonfinite == ref.n_nonfinite);
  CHECK(fast.n_beyond_braking == ref.n_beyond_braking);
  CHECK(fast.closest_m == Approx(ref.closest_m).epsilon(1e-6));
  // Float arithmetic: relative 1e-4 of the force's size.
  CHECK((fast.force_total_B - ref.force_total_B).norm() <= 1e-4 * std::max(1e-9, ref.force_total_B.norm()));
  CHECK(fast.force_total_B.allFinite());
  if (n > 10) CHECK(fast.n_nonfinite == 3);
}

TEST_CASE("bad data in the cloud degrades to no force", "[unit]") {
  FieldParams params;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  SECTION("empty cloud") {
    const auto c = cloudField(params, std::span<const Vector3f>{}, Vector3d(1, 0, 0));
    CHECK(c.n_in_set == 0);
    CHECK(c.force_total_B.isZero(0.0));
    CHECK(std::isinf(c.closest_m));
  }
  SECTION("only NaN points") {
    std::vector<Vector3f> cloud(9, Vector3f(nan, 1.0f, 0.0f));
    const auto c = cloudField(params, cloud, Vector3d(1, 0, 0));
    CHECK(c.n_nonfinite == 9);
    CHECK(c.force_total_B.isZero(0.0));
  }
  SECTION("NaN vehicle velocity") {
    std::vector<Vector3f> cloud(5, Vector3f(1.0f, 0.0f, 0.0f));
    const auto c = cloudField(params, cloud, Vector3d(nan, 0, 0));
    CHECK(c.n_nonfinite == 5);
    CHECK(c.force_total_B.isZero(0.0));
  }
  SECTION("mismatched point velocities") {
    std::vector<Vector3f> cloud(5, Vector3f(1.0f, 0.0f, 0.0f));
    std::vector<Vector3f> vel(4, Vector3f::Zero());
    // (asserts in a debug build; release degrades)
#ifdef NDEBUG
    const auto c = cloudField(params, cloud, Vector3d(1, 0, 0), vel);
    CHECK(c.force_total_B.isZero(0.0));
#endif
  }
}

TEST_CASE("per-point velocities: a static world equals the shared-velocity path", "[unit]") {
  FieldParams params;
  pav::core::Rng rng(99);
  std::vector<Vector3f> cloud(200);
  for (auto& p : cloud) p = randomVector(rng, 0.5, 4.0).cast<float>();
  std::vector<Vector3f> still(cloud.size(), Vector3f::Zero());
  const Vector3d v(1.0, 0.2, 0.0);
  const auto a = cloudField(params, cloud, v, still);
  const auto b = cloudFieldReference(params, cloud, v);
  CHECK(a.force_total_B.isApprox(b.force_total_B, 1e-12));
  CHECK(a.n_in_set == b.n_in_set);
}

TEST_CASE("parameters are validated with the field's name", "[unit]") {
  FieldParams params;
  params.r_soi_m = -1.0;
  REQUIRE_THROWS_WITH(pav::avoidance::validate(params), Catch::Contains("r_soi") && Catch::Contains("-1"));
  params = FieldParams{};
  params.mu = std::numeric_limits<double>::quiet_NaN();
  REQUIRE_THROWS_WITH(pav::avoidance::validate(params), Catch::Contains("mu"));
}

TEST_CASE("field parameters have physical ranges: a braking deceleration, a sensing range", "[unit]") {
  FieldParams params;
  for (const double a : {1e-300, 0.09, 101.0, 1e300}) {
    params.a_max_mps2 = a;
    INFO("a_max " << a);
    CHECK_THROWS_WITH(pav::avoidance::validate(params),
                      Catch::Contains("field.a_max") && Catch::Contains("must be in [0.1, 100]"));
  }
  for (const double a : {0.1, 5.0, 100.0}) {
    params.a_max_mps2 = a;
    CHECK_NOTHROW(pav::avoidance::validate(params));
  }
  params = FieldParams{};
  params.r_soi_m = 1e6;
  CHECK_THROWS_WITH(pav::avoidance::validate(params),
                    Catch::Contains("field.r_soi") && Catch::Contains("500"));
  params.r_soi_m = 500.0;
  CHECK_NOTHROW(pav::avoidance::validate(params));
}

TEST_CASE(
    "min_gap has a floor from float limits, and at it a point on its braking distance keeps a finite force",
    "[unit]") {
  using pav::avoidance::minGapFloor_m;
  const double mu = GENERATE(20.0, 200.0, 1e6);
  FieldParams params;
  params.mu = mu;
  params.a_max_mps2 = 4.0;  // with v = 2 m/s: r_m = 0.5 m, exact in float and double
  params.fov_h_deg = params.fov_v_deg = 360.0;
  const double floor = minGapFloor_m(mu);
  // The clamped weight mu / floor^2 is sqrt(FLT_MAX), independent of mu.
  CHECK(mu / (floor * floor) == Approx(std::sqrt(double(std::numeric_limits<float>::max()))).epsilon(1e-12));
  params.min_gap_m = floor;
  CHECK_NOTHROW(pav::avoidance::validate(params));
  params.min_gap_m = std::nextafter(floor, 0.0);
  CHECK_THROWS_WITH(pav::avoidance::validate(params),
                    Catch::Contains("min_gap") && Catch::Contains("at least"));
  params.min_gap_m = floor;

  const Vector3d v(2.0, 0.0, 0.0);
  // 2048 points on their braking distance (r - r_m = 0 exactly): 256 clamped forces summed in every float
  // lane.
  std::vector<Vector3f> cloud(2048, Vector3f(0.5f, 0.0f, 0.0f));
  const auto fast = cloudField(params, cloud, v);
  const auto ref = cloudFieldReference(params, cloud, v);
  INFO("mu " << mu << ", floor " << floor);
  CHECK(fast.n_beyond_braking == 2048);
  CHECK(ref.n_beyond_braking == 2048);
  REQUIRE(fast.force_total_B.allFinite());
  // Straight ahead, approaching: all of eq 11 along -n, eq 12 zero. w (1 + v/a) per point, n = |U| divides.
  const double expected = -mu / (floor * floor) * (1.0 + 2.0 / 4.0);
  CHECK(ref.force_total_B.x() == Approx(expected).epsilon(1e-12));
  CHECK(fast.force_total_B.x() == Approx(expected).epsilon(1e-5));
  CHECK(fast.force_total_B.y() == 0.0);
  CHECK(fast.force_total_B.z() == 0.0);

  SECTION("two mirrored points inside it: the lateral parts cancel instead of giving inf - inf") {
    const Vector3d fast_v(4.0, 0.0, 0.0);  // r_m = 2 m, both points well inside
    const std::vector<Vector3f> pair{Vector3f(0.3f, 0.3f, 0.0f), Vector3f(0.3f, -0.3f, 0.0f)};
    const auto c = cloudField(params, pair, fast_v);
    const auto c_ref = cloudFieldReference(params, pair, fast_v);
    CHECK(c.n_beyond_braking == 2);
    REQUIRE(c.force_total_B.allFinite());
    CHECK(std::abs(c.force_total_B.y()) <= 1e-6 * c.force_total_B.norm());
    CHECK(c.force_total_B.normalized().dot(c_ref.force_total_B.normalized()) == Approx(1.0).epsilon(1e-9));
    // What the floor prevents: with mu = 20 and min_gap = 1e-20 (validate refuses it) the weight overflows.
    FieldParams below = params;
    below.mu = 20.0;
    below.min_gap_m = 1e-20;
    CHECK_THROWS_WITH(pav::avoidance::validate(below), Catch::Contains("min_gap = 1e-20"));
    CHECK_FALSE(cloudField(below, pair, fast_v).force_total_B.allFinite());
  }
}

TEST_CASE("points inside their braking distance are counted alike by the float kernel and the reference",
          "[unit]") {
  FieldParams params;
  params.fov_h_deg = params.fov_v_deg = 360.0;
  pav::core::Rng rng(77);
  std::vector<Vector3f> cloud(3001);
  for (auto& p : cloud) p = randomVector(rng, -1.5, 1.5).cast<float>();
  const Vector3d v(4.0, 1.0, -0.5);  // r_m up to 1.7 m: many points inside
  const auto ref = cloudFieldReference(params, cloud, v);
  const auto fast = cloudField(params, cloud, v);
  CHECK(ref.n_beyond_braking > 100);
  CHECK(fast.n_beyond_braking == ref.n_beyond_braking);
  std::size_t expected = 0;  // the definition, point by point in double
  for (const auto& p : cloud) expected += pointField(params, p.cast<double>(), v).beyond_braking ? 1 : 0;
  CHECK(ref.n_beyond_braking == expected);
  params.mode = FieldMode::kStatic;  // no braking distance without relative velocity
  CHECK(cloudField(params, cloud, v).n_beyond_braking == 0);
  CHECK(cloudFieldReference(params, cloud, v).n_beyond_braking == 0);
}

#if defined(__x86_64__)
#include "avoidance/field_kernel.hpp"

TEST_CASE("the SSE2 and AVX2 kernels give identical bits", "[unit]") {
  if (!pav::avoidance::detail::cpuHasAvx2()) SUCCEED("no AVX2 on this CPU: nothing to compare");
  pav::core::Rng rng(555);
  std::vector<float> xyz(3 * 4099);
  // Spread out, and close in (many points inside their braking distance, the min_gap clamp acting).
  const double near = GENERATE(0.0, 1.0);
  for (auto& f : xyz) f = static_cast<float>(near > 0.0 ? rng.uniform(-0.15, 0.3) : rng.uniform(-5.0, 7.0));
  xyz[30] = std::numeric_limits<float>::quiet_NaN();
  const bool dynamic = GENERATE(true, false);
  const pav::avoidance::detail::KernelParams k{1.5f,  -0.3f,  0.2f,   20.0f,  0.2f, 0.1f, 5.0f,
                                               1e-3f, 1e-12f, 0.656f, 0.755f, 0.8f, 0.6f, dynamic};
  pav::avoidance::detail::KernelSums a, b;
  a.closest = b.closest = std::numeric_limits<double>::infinity();
  pav::avoidance::detail::cloudKernelSse2(k, xyz.data(), 4099, a);
  if (pav::avoidance::detail::cpuHasAvx2()) {
    pav::avoidance::detail::cloudKernelAvx2(k, xyz.data(), 4099, b);
    CHECK(a.sx == b.sx);
    CHECK(a.sy == b.sy);
    CHECK(a.sz == b.sz);
    CHECK(a.sv == b.sv);
    CHECK(a.closest == b.closest);
    CHECK(a.n_set == b.n_set);
    CHECK(a.n_beyond == b.n_beyond);
    CHECK(a.n_bad == b.n_bad);
    CHECK(a.n_set > 100);
    if (near > 0.0 && dynamic) CHECK(a.n_beyond > 50);
  }
}
#endif
