#include <algorithm>
#include <cmath>

#include "trainer/world/world.hpp"

namespace pav::trainer {
namespace {

// At most this many buckets: a long span gets longer buckets (larger swept boxes, the same answers).
constexpr double kMaxBuckets = 20000.0;
// The scenario's moving obstacles are in every bucket: at most about this many swept boxes in all.
constexpr double kMaxSweptBoxes = 4e6;

// The centre of a waypoint path at t, clamped to its ends (the interpolation poseAt uses).
Eigen::Vector3d pathAt(const std::vector<recordings::Waypoint>& w, double t) {
  if (t <= w.front().t_s) return w.front().center_W;
  if (t >= w.back().t_s) return w.back().center_W;
  const auto next =
      std::upper_bound(w.begin(), w.end(), t, [](double v, const auto& p) { return v < p.t_s; });
  const auto prev = next - 1;
  const double a = (t - prev->t_s) / (next->t_s - prev->t_s);
  return prev->center_W + a * (next->center_W - prev->center_W);
}

// The box of a motion's centre over [a, z]: a path with turns, its pieces' exact boxes (arcs' extremes
// included); waypoints, their ends and every waypoint between (straight legs between them), all of them when
// the path loops; a constant velocity, its two ends (c + v t is monotone in t, in floating point too).
void centreBox(const MotionScript& m, double a, double z, Eigen::Vector3d& c_lo, Eigen::Vector3d& c_hi) {
  if (m.path) {
    recordings::pathBox(*m.path, a, z, c_lo, c_hi);
    return;
  }
  const auto& w = m.waypoints;
  if (w.empty()) {
    const Eigen::Vector3d p = m.center_W + m.velocity_W * a, q = m.center_W + m.velocity_W * z;
    c_lo = p.cwiseMin(q);
    c_hi = p.cwiseMax(q);
    return;
  }
  c_lo = c_hi = pathAt(w, a);
  const Eigen::Vector3d end = pathAt(w, z);
  c_lo = c_lo.cwiseMin(end);
  c_hi = c_hi.cwiseMax(end);
  for (const auto& p : w) {
    if (!m.loop && (p.t_s <= a || p.t_s >= z)) continue;
    c_lo = c_lo.cwiseMin(p.center_W);
    c_hi = c_hi.cwiseMax(p.center_W);
  }
}

}  // namespace

TrafficIndex::TrafficIndex(const std::vector<WorldObject>& objects, Span traffic, double bucket_s) {
  if (traffic.count == 0) return;
  double from = std::numeric_limits<double>::infinity(), until = -from;
  std::vector<std::uint32_t> members;
  for (std::size_t k = traffic.first; k < traffic.first + traffic.count; ++k) {
    const MotionScript& m = objects[k].motion;
    from = std::min(from, m.active_from_s);
    until = std::max(until, m.active_until_s);
    if (m.path) max_speed_ = std::max(max_speed_, m.path->max_speed_mps);
    const auto& w = m.waypoints;
    for (std::size_t i = 1; i < w.size(); ++i) {
      max_speed_ =
          std::max(max_speed_, (w[i].center_W - w[i - 1].center_W).norm() / (w[i].t_s - w[i - 1].t_s));
    }
    if ((!m.waypoints.empty() || m.path) && m.active_until_s > m.active_from_s)
      members.push_back(static_cast<std::uint32_t>(k));
  }
  build(objects, members, from, until, bucket_s, false);
}

TrafficIndex::TrafficIndex(const std::vector<WorldObject>& objects, const std::vector<std::uint32_t>& members,
                           double from_s, double until_s, double bucket_s) {
  build(objects, members, from_s, until_s, bucket_s, true);
}

void TrafficIndex::build(const std::vector<WorldObject>& objects, const std::vector<std::uint32_t>& members,
                         double from, double until, double bucket_s, bool with_size) {
  if (members.empty() || !(until > from) || !std::isfinite(from) || !std::isfinite(until)) return;
  t0_s_ = from;
  bucket_s_ = std::max(bucket_s, (until - from) / kMaxBuckets);
  if (with_size) {
    bucket_s_ = std::max(bucket_s_, (until - from) * static_cast<double>(members.size()) / kMaxSweptBoxes);
  }
  const auto n = static_cast<std::size_t>(std::ceil((until - from) / bucket_s_));
  std::vector<std::vector<Aabb>> boxes(n);
  std::vector<std::vector<std::uint32_t>> ids(n);
  for (const std::uint32_t k : members) {
    const WorldObject& obj = objects[k];
    const MotionScript& m = obj.motion;
    // The parts' box about the centre (and the size box, which holds the points).
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
    if (with_size) lo = -0.5 * obj.size_m, hi = 0.5 * obj.size_m;
    for (const Part& p : obj.parts) {
      lo = lo.cwiseMin(p.offset_m - 0.5 * p.size_m);
      hi = hi.cwiseMax(p.offset_m + 0.5 * p.size_m);
    }
    const auto first =
        static_cast<std::size_t>(std::max(0.0, std::floor((m.active_from_s - t0_s_) / bucket_s_)));
    for (std::size_t b = first; b < n; ++b) {
      const double s = t0_s_ + static_cast<double>(b) * bucket_s_, e = s + bucket_s_;
      if (s >= m.active_until_s) break;
      const double a = std::max(s, m.active_from_s), z = std::min(e, m.active_until_s);
      Eigen::Vector3d c_lo, c_hi;
      centreBox(m, a, z, c_lo, c_hi);
      // A millimetre more than rounding: the interpolated centre may fall an ulp outside its leg's box.
      const Eigen::Vector3d pad = Eigen::Vector3d::Constant(1e-3);
      boxes[b].push_back({c_lo + lo - pad, c_hi + hi + pad});
      ids[b].push_back(static_cast<std::uint32_t>(k));
    }
  }
  buckets_.reserve(n);
  for (std::size_t b = 0; b < n; ++b) buckets_.emplace_back(std::move(boxes[b]), std::move(ids[b]));
}

std::int64_t TrafficIndex::bucket(double t_s) const {
  if (buckets_.empty() || !(t_s >= t0_s_)) return -1;
  const double b = std::floor((t_s - t0_s_) / bucket_s_);
  if (!(b < static_cast<double>(buckets_.size()))) return -1;
  return static_cast<std::int64_t>(b);
}

void TrafficIndex::within(double t_s, const Eigen::Vector3d& p_W, double r_m,
                          std::vector<std::uint32_t>& out) const {
  out.clear();
  const std::int64_t b = bucket(t_s);
  if (b >= 0) buckets_[static_cast<std::size_t>(b)].within(p_W, r_m, out);
}

}  // namespace pav::trainer
