#include "recordings/scenario/traffic_path.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "core/check.hpp"
#include "core/units.hpp"

namespace pav::recordings {
namespace {

using core::kPi;
using core::rejectField;
constexpr double kDeg = core::kRadPerDeg;
// A fly-over's intercept: back toward the next leg at this angle (45 deg, less when the turn is small).
constexpr double kInterceptRad = 45.0 * kDeg;
// Below this turn angle a turn is none (the legs are in line); a fly-by of at least kMaxFlyBy is refused.
constexpr double kMinTurnRad = 1e-9;
constexpr double kMaxFlyByRad = 179.0 * kDeg;

Eigen::Vector2d left(const Eigen::Vector2d& d) {
  return {-d.y(), d.x()};
}

Eigen::Vector2d rotated(const Eigen::Vector2d& v, double a) {
  const double c = std::cos(a), s = std::sin(a);
  return {c * v.x() - s * v.y(), s * v.x() + c * v.y()};
}

double cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return a.x() * b.y() - a.y() * b.x();
}

// Hermite basis: altitude and its derivative in u in [0, 1] over a piece of plan length L.
double hermite(const PathPiece& q, double u) {
  const double u2 = u * u, u3 = u2 * u;
  return (2 * u3 - 3 * u2 + 1) * q.z0 + (u3 - 2 * u2 + u) * q.length * q.m0 + (-2 * u3 + 3 * u2) * q.z1 +
         (u3 - u2) * q.length * q.m1;
}
double hermiteSlope(const PathPiece& q, double u) {  // dz/ds
  const double u2 = u * u;
  return ((6 * u2 - 6 * u) * q.z0 + (3 * u2 - 4 * u + 1) * q.length * q.m0 + (-6 * u2 + 6 * u) * q.z1 +
          (3 * u2 - 2 * u) * q.length * q.m1) /
         q.length;
}

// The interior u in (0, 1) where a piece's altitude has an extremum (roots of dz/du): at most two.
std::vector<double> hermiteExtrema(const PathPiece& q) {
  // dz/du = A u^2 + B u + C
  const double A = 6 * q.z0 + 3 * q.length * q.m0 - 6 * q.z1 + 3 * q.length * q.m1;
  const double B = -6 * q.z0 - 4 * q.length * q.m0 + 6 * q.z1 - 2 * q.length * q.m1;
  const double C = q.length * q.m0;
  std::vector<double> out;
  if (std::abs(A) < 1e-15) {
    if (std::abs(B) > 1e-15) out.push_back(-C / B);
  } else {
    const double disc = B * B - 4 * A * C;
    if (disc >= 0) {
      out.push_back((-B + std::sqrt(disc)) / (2 * A));
      out.push_back((-B - std::sqrt(disc)) / (2 * A));
    }
  }
  out.erase(std::remove_if(out.begin(), out.end(), [](double u) { return !(u > 0.0 && u < 1.0); }),
            out.end());
  return out;
}

// Distance along a piece after tau seconds on it, and the speed then.
void advance(const PathPiece& q, double tau, double& s, double& v) {
  tau = std::clamp(tau, 0.0, q.duration_s);
  const double a = (q.v1 * q.v1 - q.v0 * q.v0) / (2.0 * q.length);
  s = std::min(q.length, q.v0 * tau + 0.5 * a * tau * tau);
  v = q.v0 + a * tau;
}

PathSample sampleAt(const PathPiece& q, double tau) {
  double s = 0, v = 0;
  advance(q, tau, s, v);
  PathSample out;
  if (!q.arc) {
    const Eigen::Vector3d d = (q.b_W - q.a_W) / q.length;
    out.p_W = q.a_W + s * d;
    out.v_W = v * d;
    return out;
  }
  const double sign = q.dth >= 0 ? 1.0 : -1.0;
  const double th = q.th0 + sign * s / q.r;
  const Eigen::Vector2d radial(std::cos(th), std::sin(th));
  const Eigen::Vector2d p = q.centre_W + q.r * radial;
  const Eigen::Vector2d tangent = sign * left(radial);
  const double u = s / q.length;
  out.p_W = Eigen::Vector3d(p.x(), p.y(), hermite(q, u));
  out.v_W = Eigen::Vector3d(v * tangent.x(), v * tangent.y(), v * hermiteSlope(q, u));
  return out;
}

std::string number(double v) {
  std::ostringstream o;
  o.precision(4);
  o << v;
  return o.str();
}

const char* turnName(Turn t) {
  return t == Turn::kFlyBy ? "\"fly-by\"" : t == Turn::kFlyOver ? "\"fly-over\"" : "\"sharp\"";
}

// A turn at an inner point, in plan: where its legs are left and rejoined, and its pieces (without times).
struct TurnPlan {
  Eigen::Vector2d leave, join;  // the incoming leg ends at leave, the outgoing one starts at join
  double leave_back = 0.0;      // distances used on the incoming leg (before the point) and
  double join_ahead = 0.0;      // on the outgoing leg (signed: a fly-over may rejoin behind the point)
  std::vector<PathPiece> pieces;
};

PathPiece arcPiece(const Eigen::Vector2d& start, const Eigen::Vector2d& heading, double sign, double sweep,
                   double r) {
  PathPiece q;
  q.arc = true;
  q.r = r;
  q.centre_W = start + sign * r * left(heading);
  const Eigen::Vector2d radial = (start - q.centre_W) / r;
  q.th0 = std::atan2(radial.y(), radial.x());
  q.dth = sign * sweep;
  q.length = r * sweep;
  return q;
}

Eigen::Vector2d arcEnd(const PathPiece& q) {
  const double th = q.th0 + q.dth;
  return q.centre_W + q.r * Eigen::Vector2d(std::cos(th), std::sin(th));
}

}  // namespace

double turnRadius(double v, double max_bank_deg, double max_turn_rate_deg_s, double g) {
  return std::max(v * v / (g * std::tan(max_bank_deg * kDeg)), v / (max_turn_rate_deg_s * kDeg));
}

bool hasTurns(const TrafficPavSpec& p) {
  for (std::size_t k = 1; k + 1 < p.route.size(); ++k)
    if (p.route[k].turn != Turn::kSharp) return true;
  return false;
}

namespace {

// Legs k = 1 .. n-1 from route[k-1] to route[k]: plan direction, plan length, slope (index 0 unused).
struct Legs {
  std::vector<Eigen::Vector2d> dir;
  std::vector<double> plan, slope;
};

Legs legsOf(const TrafficPavSpec& p) {
  const std::size_t n = p.route.size();
  Legs l{std::vector<Eigen::Vector2d>(n, Eigen::Vector2d::Zero()), std::vector<double>(n, 0.0),
         std::vector<double>(n, 0.0)};
  for (std::size_t k = 1; k < n; ++k) {
    const Eigen::Vector3d d = p.route[k].p_W - p.route[k - 1].p_W;
    l.plan[k] = d.head<2>().norm();
    if (l.plan[k] > 0) {
      l.dir[k] = d.head<2>() / l.plan[k];
      l.slope[k] = d.z() / l.plan[k];
    }
  }
  return l;
}

// The plan speed of a 3-D speed v on slope m.
double planSpeed(double v, double m) {
  return v / std::sqrt(1.0 + m * m);
}

// A turn at inner point k: what the speeds, radius and sense of the turn are.
struct TurnGeometry {
  std::size_t k = 0;
  double theta = 0.0, sign = 1.0, v_in = 0.0, v_out = 0.0, r = 0.0;
  Eigen::Vector2d P = Eigen::Vector2d::Zero();
};

// Fly-by: one arc tangent to both legs, leaving and joining them d = r tan(theta / 2) from the point.
void planFlyBy(const TrafficPavSpec& p, const Legs& l, const TurnGeometry& g, const std::string& f,
               TurnPlan& t) {
  const std::size_t k = g.k;
  const RoutePoint& w = p.route[k];
  if (g.theta >= kMaxFlyByRad)
    rejectField(
        f, turnName(w.turn),
        "turns " + number(g.theta / kDeg) + " deg: a fly-by cannot reverse (at most 179 deg; fly-over can)");
  const double d = g.r * std::tan(0.5 * g.theta);
  t.leave = g.P - d * l.dir[k];
  t.join = g.P + d * l.dir[k + 1];
  t.leave_back = t.join_ahead = d;
  PathPiece q = arcPiece(t.leave, l.dir[k], g.sign, g.theta, g.r);
  q.z0 = w.p_W.z() - d * l.slope[k];
  q.z1 = w.p_W.z() + d * l.slope[k + 1];
  q.m0 = l.slope[k];
  q.m1 = l.slope[k + 1];
  q.v0 = planSpeed(g.v_in, l.slope[k]);
  q.v1 = planSpeed(g.v_out, l.slope[k + 1]);
  t.pieces.push_back(q);
}

// Fly-over: over the point on the incoming heading, an arc of theta + phi (past the next leg's heading by
// the intercept phi), a straight intercept, an arc of phi back onto the leg. phi <= acos(cos^2(theta/2))
// keeps the intercept's length >= 0 (at the bound the two arcs meet: an S-turn).
void planFlyOver(const TrafficPavSpec& p, const Legs& l, const TurnGeometry& g, TurnPlan& t) {
  const std::size_t k = g.k;
  const RoutePoint& w = p.route[k];
  const double sign = g.sign, r = g.r, v_in = g.v_in, v_out = g.v_out;
  const double half = std::cos(0.5 * g.theta);
  const double phi = std::min(kInterceptRad, std::acos(std::clamp(half * half, -1.0, 1.0)));
  PathPiece a1 = arcPiece(g.P, l.dir[k], sign, g.theta + phi, r);
  const Eigen::Vector2d e1 = arcEnd(a1);
  const Eigen::Vector2d h = rotated(l.dir[k + 1], sign * phi);
  PathPiece a2 = arcPiece(e1, h, -sign, phi, r);  // placed at e1 to measure its cross-track change
  const Eigen::Vector2d n_leg = left(l.dir[k + 1]);
  const double ct1 = n_leg.dot(e1 - g.P), dct2 = n_leg.dot(arcEnd(a2) - e1), rate = n_leg.dot(h);
  const double L = std::abs(rate) > 1e-12 ? std::max(0.0, -(ct1 + dct2) / rate) : 0.0;
  const Eigen::Vector2d e2 = e1 + L * h;
  a2 = arcPiece(e2, h, -sign, phi, r);
  t.join = arcEnd(a2);
  t.join_ahead = l.dir[k + 1].dot(t.join - g.P);
  const double total = a1.length + L + a2.length;
  const double z_w = w.p_W.z(), z_join = z_w + t.join_ahead * l.slope[k + 1];
  const double mean = (z_join - z_w) / total;
  a1.z0 = z_w;
  a1.z1 = z_w + mean * a1.length;
  a1.m0 = l.slope[k];
  a1.m1 = mean;
  a1.v0 = planSpeed(v_in, l.slope[k]);
  a1.v1 = planSpeed(v_out, mean);
  t.pieces.push_back(a1);
  PathPiece s;
  s.a_W = Eigen::Vector3d(e1.x(), e1.y(), a1.z1);
  s.b_W = Eigen::Vector3d(e2.x(), e2.y(), a1.z1 + mean * L);
  s.length = (s.b_W - s.a_W).norm();
  s.v0 = s.v1 = v_out;
  t.pieces.push_back(s);
  a2.z0 = a1.z1 + mean * L;
  a2.z1 = z_join;
  a2.m0 = mean;
  a2.m1 = l.slope[k + 1];
  a2.v0 = planSpeed(v_out, mean);
  a2.v1 = planSpeed(v_out, l.slope[k + 1]);
  t.pieces.push_back(a2);
}

// The turn at inner point k in plan (none for a sharp turn or legs in line).
TurnPlan planTurn(const TrafficPavSpec& p, const Legs& l, std::size_t k, const std::string& field, double g) {
  const RoutePoint& w = p.route[k];
  TurnPlan t;
  t.leave = t.join = w.p_W.head<2>();
  if (w.turn == Turn::kSharp) return t;
  const std::string f = field + ".route[" + std::to_string(k) + "].turn";
  if (l.plan[k] <= 0 || l.plan[k + 1] <= 0)
    rejectField(f, turnName(w.turn),
                "a turn needs legs with a horizontal run on both sides (one is vertical)");
  const double c = std::clamp(l.dir[k].dot(l.dir[k + 1]), -1.0, 1.0);
  TurnGeometry geo;
  geo.k = k;
  geo.theta = std::acos(c);
  if (geo.theta < kMinTurnRad) return t;  // in line: nothing to turn
  geo.sign = cross(l.dir[k], l.dir[k + 1]) >= 0 ? 1.0 : -1.0;
  geo.v_in = p.route[k].speed_mps;
  geo.v_out = p.route[k + 1].speed_mps;
  geo.r = turnRadius(std::max(geo.v_in, geo.v_out), p.max_bank_deg, p.max_turn_rate_deg_s, g);
  geo.P = w.p_W.head<2>();
  if (w.turn == Turn::kFlyBy)
    planFlyBy(p, l, geo, f, t);
  else
    planFlyOver(p, l, geo, t);
  return t;
}

// The steepest slope along a piece: at its ends, at the altitude's extrema and where d2z/du2 = 0.
double steepestSlope(const PathPiece& q) {
  double steep = std::max(std::abs(q.m0), std::abs(q.m1));
  for (const double u : hermiteExtrema(q)) steep = std::max(steep, std::abs(hermiteSlope(q, u)));
  // the slope's own extremes lie at u in {0, 1} or where d2z/du2 = 0 (one point of a cubic)
  const double A = 6 * q.z0 + 3 * q.length * q.m0 - 6 * q.z1 + 3 * q.length * q.m1;
  const double B = -6 * q.z0 - 4 * q.length * q.m0 + 6 * q.z1 - 2 * q.length * q.m1;
  if (std::abs(A) > 1e-15) {
    const double u = std::clamp(-B / (2 * A), 0.0, 1.0);
    steep = std::max(steep, std::abs(hermiteSlope(q, u)));
  }
  return steep;
}

// A piece timed from the path's end and appended, the path's top speed raised to it.
void appendPiece(TrafficPath& path, double& t, PathPiece q) {
  if (!(q.length > 1e-9)) return;  // nothing to fly (an intercept of a turn of almost nothing)
  q.t0_s = t;
  q.duration_s = 2.0 * q.length / (q.v0 + q.v1);
  t += q.duration_s;
  if (q.arc) {
    const double steep = steepestSlope(q);
    path.max_speed_mps = std::max(path.max_speed_mps, std::max(q.v0, q.v1) * std::sqrt(1.0 + steep * steep));
  } else {
    path.max_speed_mps = std::max(path.max_speed_mps, std::max(q.v0, q.v1));
  }
  path.pieces.push_back(q);
}

// The straight part of leg k between the turns at its ends, refused when they leave it no room.
PathPiece straightLeg(const TrafficPavSpec& p, const Legs& l, const std::vector<TurnPlan>& turns,
                      std::size_t k, const std::string& field) {
  const std::size_t n = p.route.size();
  const RoutePoint& a = p.route[k - 1];
  const RoutePoint& b = p.route[k];
  const double back = k + 1 < n ? turns[k].leave_back : 0.0;
  const double ahead = k >= 2 ? turns[k - 1].join_ahead : 0.0;
  if (ahead + back > l.plan[k] + 1e-9) {
    const std::size_t at = back > 0 ? k : k - 1;
    rejectField(field + ".route[" + std::to_string(at) + "].turn", turnName(p.route[at].turn),
                "leg " + std::to_string(k - 1) + "-" + std::to_string(k) + " (" + number(l.plan[k]) +
                    " m in plan) is too short for the turns at its ends (" + number(ahead) + " m + " +
                    number(back) + " m at their radius, from speed, max_bank and max_turn_rate)");
  }
  PathPiece s;
  const Eigen::Vector2d from = k >= 2 ? turns[k - 1].join : a.p_W.head<2>();
  const Eigen::Vector2d to = k + 1 < n ? turns[k].leave : b.p_W.head<2>();
  const double z_from = a.p_W.z() + ahead * l.slope[k], z_to = b.p_W.z() - back * l.slope[k];
  s.a_W = l.plan[k] > 0 ? Eigen::Vector3d(from.x(), from.y(), z_from) : a.p_W;
  s.b_W = l.plan[k] > 0 ? Eigen::Vector3d(to.x(), to.y(), z_to) : b.p_W;
  s.length = (s.b_W - s.a_W).norm();
  s.v0 = s.v1 = b.speed_mps;
  return s;
}

}  // namespace

TrafficPath trafficPath(const TrafficPavSpec& p, const std::string& field, double g) {
  const std::size_t n = p.route.size();
  const Legs legs = legsOf(p);
  std::vector<TurnPlan> turns(n);
  for (std::size_t k = 1; k + 1 < n; ++k) turns[k] = planTurn(p, legs, k, field, g);
  // The legs between the turns, checked for room.
  TrafficPath path;
  path.t_begin_s = p.spawn_t_s;
  double t = p.spawn_t_s;
  for (std::size_t k = 1; k < n; ++k) {
    appendPiece(path, t, straightLeg(p, legs, turns, k, field));
    if (k + 1 < n)
      for (const PathPiece& q : turns[k].pieces) appendPiece(path, t, q);
  }
  path.t_end_s = t;
  return path;
}

PathSample pathAt(const TrafficPath& path, double t) {
  if (path.pieces.empty()) return {};
  if (t < path.t_begin_s) return {sampleAt(path.pieces.front(), 0.0).p_W, Eigen::Vector3d::Zero()};
  if (t >= path.t_end_s) {
    const PathPiece& q = path.pieces.back();
    return {sampleAt(q, q.duration_s).p_W, Eigen::Vector3d::Zero()};
  }
  const auto next = std::upper_bound(path.pieces.begin(), path.pieces.end(), t,
                                     [](double v, const PathPiece& q) { return v < q.t0_s; });
  const PathPiece& q = *(next - 1);
  return sampleAt(q, t - q.t0_s);
}

void pathBox(const TrafficPath& path, double from, double until, Eigen::Vector3d& lo, Eigen::Vector3d& hi) {
  lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  hi = -lo;
  const auto take = [&](const Eigen::Vector3d& p) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  };
  from = std::max(from, path.t_begin_s);
  until = std::min(until, path.t_end_s);
  for (const PathPiece& q : path.pieces) {
    const double a = std::max(from, q.t0_s) - q.t0_s, z = std::min(until, q.t0_s + q.duration_s) - q.t0_s;
    if (z < a) continue;
    take(sampleAt(q, a).p_W);
    take(sampleAt(q, z).p_W);
    if (!q.arc) continue;
    double sa = 0, sz = 0, v = 0;
    advance(q, a, sa, v);
    advance(q, z, sz, v);
    // The plan circle's extremes (radius along +-x, +-y) swept between, and the altitude's extrema between.
    const double sign = q.dth >= 0 ? 1.0 : -1.0;
    const double tha = q.th0 + sign * sa / q.r, thz = q.th0 + sign * sz / q.r;
    const double low = std::min(tha, thz), high = std::max(tha, thz);
    for (double k = std::ceil(low / (0.5 * kPi)); k * 0.5 * kPi <= high; k += 1.0) {
      const double th = k * 0.5 * kPi;
      const Eigen::Vector2d c = q.centre_W + q.r * Eigen::Vector2d(std::cos(th), std::sin(th));
      lo.head<2>() = lo.head<2>().cwiseMin(c);
      hi.head<2>() = hi.head<2>().cwiseMax(c);
    }
    for (const double u : hermiteExtrema(q)) {
      if (u * q.length <= sa || u * q.length >= sz) continue;
      const double zz = hermite(q, u);
      lo.z() = std::min(lo.z(), zz);
      hi.z() = std::max(hi.z(), zz);
    }
  }
}

}  // namespace pav::recordings
