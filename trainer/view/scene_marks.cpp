#include "trainer/view/scene_marks.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "trainer/render/gl/overlay.hpp"
#include "trainer/view/hud_style.hpp"

namespace pav::trainer {
namespace {

using V3 = Eigen::Vector3d;

// A corridor: its four edges along each leg, and its floor as a faint band.
void drawAirway(const recordings::AirwaySpec& w) {
  for (std::size_t i = 0; i + 1 < w.polyline_W.size(); ++i) {
    const Eigen::Vector2d p0 = w.polyline_W[i], p1 = w.polyline_W[i + 1];
    const Eigen::Vector2d d = (p1 - p0).normalized();
    const Eigen::Vector2d n(-d.y(), d.x());
    gl::colour(kHudCyan, 0.55);
    std::vector<V3> edges;
    for (double side : {-1.0, 1.0}) {
      for (double z : {w.floor_m, w.ceiling_m}) {
        const Eigen::Vector2d q0 = p0 + side * w.half_width_m * n, q1 = p1 + side * w.half_width_m * n;
        edges.emplace_back(q0.x(), q0.y(), z);
        edges.emplace_back(q1.x(), q1.y(), z);
      }
    }
    gl::draw(gl::Shape::kLines, edges);
    gl::colour(kHudCyan, 0.12);
    const Eigen::Vector2d a0 = p0 - w.half_width_m * n, a1 = p1 - w.half_width_m * n;
    const Eigen::Vector2d b0 = p0 + w.half_width_m * n, b1 = p1 + w.half_width_m * n;
    gl::draw(gl::Shape::kQuads, {V3(a0.x(), a0.y(), w.floor_m), V3(a1.x(), a1.y(), w.floor_m),
                                 V3(b1.x(), b1.y(), w.floor_m), V3(b0.x(), b0.y(), w.floor_m)});
  }
}

// A gate's frame across its heading: the next one bold green, passed ones grey, the rest amber.
void drawGate(const recordings::GateSpec& g, std::int64_t next_gate) {
  const double h = g.heading_deg * M_PI / 180.0;
  const V3 across(std::cos(h), -std::sin(h), 0.0);  // normal (sin h, cos h) turned right
  const V3 c = g.center_W;
  const double hw = 0.5 * g.size_m.x(), hh = 0.5 * g.size_m.y();
  const bool next = g.order == next_gate, passed = g.order < next_gate;
  gl::lineWidth(next ? 5.0f : 2.5f);
  gl::colour(next ? kHudGreen : passed ? kHudGrey : kHudAmber, next ? 1.0 : 0.8);
  std::vector<V3> frame;
  for (const auto& [u, v] : std::array<std::array<double, 2>, 4>{{{-1, -1}, {1, -1}, {1, 1}, {-1, 1}}})
    frame.push_back(c + u * hw * across + V3(0, 0, v * hh));
  gl::draw(gl::Shape::kLineLoop, frame);
}

// A geofence's walls: its corners' verticals and its outline at the floor (5 cm up) and the top.
void drawGeofence(const recordings::GeofenceSpec& f) {
  const double top = std::min(f.ceiling_m, 150.0);
  gl::colour(kHudRed, 0.8);
  std::vector<V3> lines;
  for (std::size_t i = 0; i < f.polygon_W.size(); ++i) {
    const auto& p = f.polygon_W[i];
    const auto& q = f.polygon_W[(i + 1) % f.polygon_W.size()];
    lines.emplace_back(p.x(), p.y(), f.floor_m);
    lines.emplace_back(p.x(), p.y(), top);
    for (double z : {f.floor_m + 0.05, top}) {
      lines.emplace_back(p.x(), p.y(), z);
      lines.emplace_back(q.x(), q.y(), z);
    }
  }
  gl::draw(gl::Shape::kLines, lines);
}

// A vertiport: a dark pad a few cm above its surface, a white border and an H along its heading.
void drawVertiport(const recordings::VertiportSpec& v, bool destination) {
  const double psi = v.heading_deg * M_PI / 180.0;
  const V3 along(std::sin(psi), std::cos(psi), 0.0), across(along.y(), -along.x(), 0.0);
  const V3 c = v.center_W + V3(0, 0, 0.03);
  const double hl = 0.5 * v.size_m.x(), hw = 0.5 * v.size_m.y();
  const auto at = [&](double u, double w) { return V3(c + u * hl * along + w * hw * across); };
  gl::colour(HudRgb{60, 60, 66}, 0.9);
  gl::draw(gl::Shape::kQuads, {at(-1, -1), at(1, -1), at(1, 1), at(-1, 1)});
  gl::lineWidth(3.0f);
  gl::colour(kHudWhite, 1.0);
  gl::draw(gl::Shape::kLineLoop, {at(-0.9, -0.9), at(0.9, -0.9), at(0.9, 0.9), at(-0.9, 0.9)});
  gl::lineWidth(5.0f);
  gl::colour(destination ? kHudAmber : kHudWhite, 1.0);
  // The H's two bars along the heading, its rung across.
  gl::draw(gl::Shape::kLines,
           {at(-0.5, -0.35), at(0.5, -0.35), at(-0.5, 0.35), at(0.5, 0.35), at(0.0, -0.35), at(0.0, 0.35)});
}

}  // namespace

void drawAirspace(const recordings::AirspaceSpec& a, const HudState& st) {
  gl::cullFaces(false);
  gl::blend(true);
  gl::lineWidth(2.0f);
  for (const auto& w : a.airways) drawAirway(w);
  for (const auto& g : a.gates) drawGate(g, st.next_gate);
  gl::lineWidth(2.0f);
  for (const auto& f : a.geofences) {
    const double t = st.frame.t_s;
    if (t < f.active_from_s || t >= f.active_until_s) continue;
    drawGeofence(f);
  }
  for (const auto& v : a.vertiports) drawVertiport(v, v.name == a.destination);
  gl::blend(false);
  gl::lineWidth(1.0f);
}

void drawVehicle(const recordings::Scenario& sc, const Eigen::Vector3d& p_WB,
                 const Eigen::Quaterniond& q_WB) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = q_WB.normalized().toRotationMatrix();
  X.translation() = p_WB;
  gl::pushTransform(X);
  gl::cullFaces(false);
  const double r = sc.vehicle.arm_radius_m;
  gl::shadedBox({0, 0, 0}, {0.28 * r, 0.22 * r, 0.12 * r}, {40, 40, 48});
  for (int i = 0; i < 4; ++i) {
    const double a = M_PI / 4 + i * M_PI / 2;
    const V3 tip(std::cos(a) * r, std::sin(a) * r, 0.0);
    const bool front = tip.x() > 0;
    gl::shadedBox(0.5 * tip,
                  {std::abs(0.5 * tip.x()) + 0.04 * r, std::abs(0.5 * tip.y()) + 0.04 * r, 0.04 * r},
                  front ? HudRgb{220, 40, 40} : HudRgb{60, 60, 70});
    gl::colour(front ? HudRgb{255, 120, 120} : HudRgb{200, 200, 210});
    gl::disc(V3(tip.x(), tip.y(), 0.08 * r), 0.45 * r, 16);  // the rotor
  }
  gl::popTransform();
}

bool forceShown(const recordings::Scenario& sc, const HudState& st) {
  const auto& a = st.frame.avoidance;
  const bool acting = a.roll_rad != 0.0 || a.pitch_rad != 0.0 || a.thrust_n != 0.0;
  return acting && st.assist_on && st.frame.F_capped_B.norm() > 0 && sc.converter.f_max.maxCoeff() > 0;
}

std::optional<Eigen::Vector3d> drawForce(const recordings::Scenario& sc, const HudState& st,
                                         const Eigen::Quaterniond& q_WB, int height_px) {
  if (!forceShown(sc, st)) return std::nullopt;
  const auto& f = st.frame;
  const Eigen::Matrix3d R_WB = q_WB.normalized().toRotationMatrix();
  const V3 F_W = R_WB * f.F_capped_B;
  const double fmax = sc.converter.f_max.maxCoeff();
  const double len = std::max(0.4, 3.0 * std::min(1.0, F_W.norm() / fmax));
  const V3 d = F_W.normalized();
  V3 o = f.p_WB;
  if (st.mode == ViewMode::kFirstPerson) o += 1.5 * (R_WB * V3::UnitX()) - 0.3 * V3::UnitZ();
  const V3 tip = o + len * d;
  V3 side = d.cross(V3::UnitZ());
  if (side.norm() < 1e-6) side = d.cross(V3::UnitX());
  side.normalize();
  const V3 up = side.cross(d).normalized();
  const double head = std::min(0.35 * len, 0.5);
  // The shaft and four barbs of the head.
  std::vector<V3> lines = {o, tip};
  for (const V3& n : {side, V3(-side), up, V3(-up)}) {
    lines.push_back(tip);
    lines.push_back(tip - head * d + 0.5 * head * n);
  }
  gl::depthTest(false);
  const double u = height_px / 540.0;
  for (int pass = 0; pass < 2; ++pass) {
    gl::lineWidth((pass == 0 ? 7.0 : 3.5) * std::max(1.0, u));
    gl::colour(pass == 0 ? kHudBlack : kForce);
    gl::draw(gl::Shape::kLines, lines);
  }
  gl::lineWidth(1.0f);
  gl::depthTest(true);
  return tip;
}

}  // namespace pav::trainer
