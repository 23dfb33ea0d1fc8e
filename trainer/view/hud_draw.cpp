#include "trainer/view/hud_draw.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "recordings/scenario/airspace_geometry.hpp"
#include "trainer/render/gl/overlay.hpp"
#include "trainer/view/scene_marks.hpp"
#include "vehicle/command.hpp"

namespace pav::trainer {
namespace {

using V2 = Eigen::Vector2d;

// The radar's disc: centre, radius in pixels, range in metres, the heading it turns the world by.
struct RadarDisc {
  double rx = 0.0, ry = 0.0, R = 1.0, range_m = 1.0, yaw = 0.0;
  // A world offset in heading-up radar pixels.
  V2 at(const Eigen::Vector3d& d_W) const {
    const double fwd = std::cos(yaw) * d_W.x() + std::sin(yaw) * d_W.y();
    const double left = -std::sin(yaw) * d_W.x() + std::cos(yaw) * d_W.y();
    return V2(rx - left / range_m * R, ry - fwd / range_m * R);
  }
};

// The lines of the task band: the task (at most three lines), the labelled clock, the status beside the
// clock when it fits there, else on its own lines under it (at most two).
struct TaskLines {
  std::vector<std::string> task, status;
  std::string clock;
  bool beside = true;
  double after = 0.0;  // where the status starts beside the clock
  bool clockRow() const { return !clock.empty() || (!status.empty() && beside); }
  std::size_t rows() const {
    return task.size() + (clockRow() ? 1 : 0) +
           (beside ? (status.empty() ? 0 : status.size() - 1) : status.size());
  }
};

HudRgb markColour(HudTimeline::Kind k) {
  using K = HudTimeline::Kind;
  return k == K::kImpact       ? kHudRed
         : k == K::kGate       ? kHudGreen
         : k == K::kGateMissed ? kHudAmber
         : k == K::kAssist     ? kHudCyan
         : k == K::kReset      ? kHudWhite
         : k == K::kFlightMode ? kForce
                               : HudRgb{150, 150, 255};
}

class HudPainter {
 public:
  HudPainter(const HudView& v, const HudState& st)
      : v_(v), st_(st), f_(st.frame), W(v.camera.width_px), H(v.camera.height_px), u(H / 540.0) {}

  void draw() {
    gl::beginPixels(v_.camera.width_px, v_.camera.height_px);
    gl::lineWidth(std::max(1.0, 1.5 * u));
    headingTape();
    speedAndAltitude();
    stickPanels();
    forceReadout();
    corridorBand();
    radar();
    double y = std::max(statusColumn() + 26 * u, 80 * u);
    y = taskBand(y);
    y = warnings(y);
    timeline();
    horizon(y);
    gl::blend(false);
    gl::depthTest(true);
  }

 private:
  const HudView& v_;
  const HudState& st_;
  const recordings::Frame& f_;
  const double W, H, u;  // u: one HUD unit
  double cx() const { return W / 2; }
  double cy() const { return H / 2; }

  void text(double x, double y, std::string s, const HudRgb& c = kHudWhite, bool big = false,
            int align = -1) {
    v_.text.add(static_cast<int>(x), static_cast<int>(y), std::move(s), c, big, align);
  }

  // Compass: 0 north (+y), 90 east (+x).
  double heading() const {
    const double hdg = 90.0 - f_.rpy_rad.z() * 180.0 / M_PI;
    return std::fmod(std::fmod(hdg, 360.0) + 360.0, 360.0);
  }

  // Top centre: ticks every 5 degrees, long ones every 10, names every 30, the heading read out under it.
  void headingTape() {
    const double hdg = heading();
    const double y = 22 * u, half = 180 * u, px_per_deg = half / 45.0;
    gl::rect(cx() - half, y - 14 * u, cx() + half, y + 18 * u, kHudBlack, 0.35);
    gl::colour(kHudGreen);
    for (int d = -50; d <= 50; ++d) {
      const double deg = std::floor(hdg) + d;
      const double x = cx() + (deg - hdg) * px_per_deg;
      if (x < cx() - half || x > cx() + half) continue;
      const int id = (static_cast<int>(deg) % 360 + 360) % 360;
      if (id % 10 == 0) {
        gl::line(x, y + 8 * u, x, y + 18 * u);
        if (id % 30 == 0) {
          static const char* names[] = {"N", "030", "060", "E", "120", "150",
                                        "S", "210", "240", "W", "300", "330"};
          text(x, y, names[id / 30], kHudGreen, false, 0);
        }
      } else if (id % 5 == 0) {
        gl::line(x, y + 13 * u, x, y + 18 * u);
      }
    }
    gl::colour(kHudAmber);
    gl::line(cx(), y + 18 * u, cx(), y + 26 * u);
    text(cx(), y + 38 * u, hudNumber("HDG %03.0f", std::round(hdg)), kHudAmber, false, 0);
  }

  // Speed (left) and altitude (right) boxes, Betaflight-like, the vertical speed and the clearance under
  // them.
  void speedAndAltitude() {
    const double cy = this->cy();
    gl::rect(12 * u, cy - 20 * u, 130 * u, cy + 20 * u, kHudBlack, 0.45);
    gl::frameRect(12 * u, cy - 20 * u, 130 * u, cy + 20 * u, kHudGreen, 0.9);
    text(20 * u, cy, hudNumber("%5.1f m/s", f_.v_WB_W.norm()), kHudGreen, true);
    gl::rect(W - 130 * u, cy - 20 * u, W - 12 * u, cy + 20 * u, kHudBlack, 0.45);
    gl::frameRect(W - 130 * u, cy - 20 * u, W - 12 * u, cy + 20 * u, kHudGreen, 0.9);
    text(W - 20 * u, cy, hudNumber("%5.1f m", f_.p_WB.z()), kHudGreen, true, 1);
    text(20 * u, cy - 32 * u, "SPD", kHudGreen);
    text(W - 20 * u, cy - 32 * u, "ALT", kHudGreen, false, 1);
    const double vs = std::abs(f_.v_WB_W.z()) < 0.05 ? 0.0 : f_.v_WB_W.z();  // no "-0.0"
    text(W - 20 * u, cy + 34 * u, hudNumber("VS %+.1f", vs), kHudGreen, false, 1);
    if (f_.clearance_m) {
      text(20 * u, cy + 34 * u, hudNumber("CLR %.1f m", *f_.clearance_m),
           *f_.clearance_m < 2.0 ? kHudRed : kHudGreen);
    }
  }

  // One command's box: the roll/pitch dot over cross-hairs, a thrust bar beside it, the label above.
  void stickPanel(double x, const vehicle::Command& c, const char* label, const HudRgb& rgb) {
    const auto& lim = v_.sc.vehicle.limits;
    const double s = 70 * u, y1 = H - 14 * u, y0 = y1 - s;
    gl::rect(x, y0, x + s, y1, kHudBlack, 0.45);
    gl::frameRect(x, y0, x + s, y1, rgb, 0.9);
    gl::colour(rgb, 0.4);
    gl::line(x + s / 2, y0, x + s / 2, y1);
    gl::line(x, y0 + s / 2, x + s, y0 + s / 2);
    const double rx = std::clamp(c.roll_rad / lim.max_tilt_rad, -1.0, 1.0);
    const double py = std::clamp(c.pitch_rad / lim.max_tilt_rad, -1.0, 1.0);
    gl::dot(x + s / 2 + rx * s / 2, y0 + s / 2 - py * s / 2, 4 * u, rgb);
    const double th = std::clamp(c.thrust_n / lim.max_thrust_n, 0.0, 1.0);
    gl::rect(x + s + 4 * u, y1 - th * s, x + s + 12 * u, y1, rgb, 0.9);
    gl::frameRect(x + s + 4 * u, y0, x + s + 12 * u, y1, rgb, 0.6);
    text(x, y0 - 10 * u, label, rgb);
  }

  // Pilot stick vs assisted command, side by side (bottom left): the assist's share is the difference.
  void stickPanels() {
    const double s = 70 * u, gap = 16 * u, x0 = 14 * u;
    stickPanel(x0, f_.pilot, "PILOT", kHudWhite);
    stickPanel(x0 + s + 12 * u + gap, f_.total, st_.assist_on ? "ASSISTED" : "ASSIST OFF",
               st_.assist_on ? kHudCyan : kHudGrey);
  }

  // The assist force: the 3-D arrow at the vehicle is drawn in the scene (drawForce); here its label at the
  // arrow's tip and a fixed readout with the lift, under the clearance.
  void forceReadout() {
    const Eigen::Vector3d F = f_.F_capped_B;
    if (v_.force_tip)
      text(v_.force_tip->x() + 10 * u, v_.force_tip->y(), hudNumber("F %.1f N", F.norm()), kForce);
    if (!forceShown(v_.sc, st_)) return;
    char b[96];
    std::snprintf(b, sizeof b, "ASSIST F %.1f N  %s %.1f  %s %.1f", F.norm(), F.x() >= 0 ? "fwd" : "back",
                  std::abs(F.x()), F.z() >= 0 ? "lift" : "down", std::abs(F.z()));
    text(14 * u, cy() + 56 * u, b, kForce);
  }

  // The corridor's band where the vehicle is (the layer of the direction flown: two-way airways stack the
  // directions): what a pilot must stay in, and whether it is, under the force readout.
  void corridorBand() {
    const auto& a = v_.sc.airspace;
    if (a.airways.empty() || !f_.p_WB.allFinite() || !f_.v_WB_W.allFinite()) return;
    const auto fix = recordings::airspaceFix(a, f_.p_WB, f_.v_WB_W);
    if (fix.airway < 0) return;
    char b[96];
    std::snprintf(b, sizeof b, "CORRIDOR %.1f-%.1f m%s", fix.fix.floor_m, fix.fix.ceiling_m,
                  fix.fix.deviation_m > 0 ? hudNumber("  OUT %.1f m", fix.fix.deviation_m).c_str() : "");
    text(14 * u, cy() + 78 * u, b, fix.fix.deviation_m > 0 ? kHudAmber : kHudCyan);
  }

  // The radar (bottom right), heading up: its range twice the SOI by default (the SOI ring at half the
  // radius; the zoom keys change it), the points the field counts (inside the SOI), the nearest one ringed,
  // traffic and the next gate (on the rim when out of range), the vehicle at the centre.
  void radar() {
    const auto& field = v_.sc.field;
    RadarDisc r;
    r.R = 80 * u, r.rx = W - r.R - 16 * u, r.ry = H - r.R - 16 * u;
    r.range_m = st_.radar_range_m > 0 ? st_.radar_range_m : 2.0 * field.r_soi_m;
    r.yaw = f_.rpy_rad.z();
    gl::dot(r.rx, r.ry, r.R, kHudBlack);
    gl::colour(kHudGreen, 0.8);
    gl::ring(r.rx, r.ry, r.R, 48);
    gl::colour(kHudCyan, 0.9);
    gl::ring(r.rx, r.ry, std::min(r.R, r.R * field.r_soi_m / r.range_m), 36);
    radarPoints(r);
    const int traffic_near = radarTraffic(r);
    radarGate(r);
    gl::colour(kHudWhite);
    gl::drawPixels(gl::Shape::kTriangles,
                   {V2(r.rx, r.ry - 7 * u), V2(r.rx - 5 * u, r.ry + 5 * u), V2(r.rx + 5 * u, r.ry + 5 * u)});
    text(W - 14 * u, r.ry - r.R - 26 * u,
         "SOI " + std::to_string(f_.n_in_soi) + " pts" +
             (traffic_near ? "  TFC " + std::to_string(traffic_near) : ""),
         kHudCyan, false, 1);
    text(W - 14 * u, r.ry - r.R - 8 * u, hudNumber("radar %.0f m  [-] [+]", r.range_m), kHudWhite, false, 1);
  }

  // The sensed points in the SOI (body frame, turned into the world by the attitude), the nearest ringed.
  void radarPoints(const RadarDisc& r) {
    gl::pointSize(std::max(2.0, 3.0 * u));
    gl::colour(kHudRed);
    const Eigen::Matrix3d R_WB = frameAttitude(f_);
    const Eigen::Vector3d* nearest = nullptr;
    std::vector<V2> inside;
    for (const auto& p : st_.soi_B) {
      if (!nearest || p.squaredNorm() < nearest->squaredNorm()) nearest = &p;
      const V2 q = r.at(R_WB * p);
      if ((q - V2(r.rx, r.ry)).norm() <= r.R) inside.push_back(q);
    }
    gl::drawPixels(gl::Shape::kPoints, inside);
    if (!nearest) return;
    const V2 q = r.at(R_WB * *nearest);
    gl::colour(kHudAmber);
    gl::ring(q.x(), q.y(), 5 * u, 16);
  }

  // Traffic within the radar's range as orange triangles; returns how many.
  int radarTraffic(const RadarDisc& r) {
    const auto& traffic = v_.world.traffic;
    int near = 0;
    for (std::size_t k = traffic.first; k < traffic.first + traffic.count; ++k) {
      const Eigen::Vector3d d = poseAt(v_.world, k, f_.t_s).p_W - f_.p_WB;
      if (d.head<2>().norm() > r.range_m) continue;
      ++near;
      const V2 q = r.at(d);
      gl::colour(kTrafficOrange);
      gl::drawPixels(gl::Shape::kTriangles, {V2(q.x(), q.y() - 6 * u), V2(q.x() - 5 * u, q.y() + 4 * u),
                                             V2(q.x() + 5 * u, q.y() + 4 * u)});
    }
    return near;
  }

  // The next gate as a green dot (on the rim when out of range), its number and distance above the radar.
  void radarGate(const RadarDisc& r) {
    const auto& gates = v_.sc.airspace.gates;
    std::string gate_line;
    for (const auto& g : gates) {
      if (g.order != st_.next_gate) continue;
      const Eigen::Vector3d d = g.center_W - f_.p_WB;
      V2 q = r.at(d);
      const V2 c(r.rx, r.ry);
      if ((q - c).norm() > r.R) q = c + (q - c).normalized() * r.R;
      gl::dot(q.x(), q.y(), 5 * u, kHudGreen);
      gate_line = "NEXT GATE " + std::to_string(g.order) + " of " + std::to_string(gates.size()) +
                  hudNumber("  %.0f m", d.norm());
    }
    if (!gate_line.empty()) text(W - 14 * u, r.ry - r.R - 44 * u, gate_line, kHudGreen, false, 1);
  }

  // Top left: time, view, assist, flight mode and haptics. Returns the last line's y.
  double statusColumn() {
    const double x = static_cast<int>(14 * u), step = 18 * u;
    double y = 16 * u;
    text(x, y, hudNumber("T %.1f s", f_.t_s), kHudWhite);
    text(x, y += step, std::string("VIEW ") + viewName(st_.mode), kHudWhite);
    text(x, y += step, st_.assist_on ? "ASSIST ON" : "ASSIST OFF", st_.assist_on ? kHudCyan : kHudAmber);
    if (!st_.flight_mode.empty()) {
      std::string mode = st_.flight_mode;
      for (auto& ch : mode) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
      text(x, y += step, "MODE " + mode + " [M]", kHudWhite);
    }
    if (st_.haptics_available) text(x, y += step, st_.haptics_on ? "HAPTICS ON" : "HAPTICS OFF", kHudWhite);
    return y;
  }

  TaskLines taskLines(double x0, double x1) const {
    const HudTask& task = st_.task;
    TaskLines t;
    if (task.text) {
      t.task = v_.text.wrap(*task.text, x1 - x0 - 12 * u, false);
      if (t.task.size() > 3) {
        t.task.resize(3);
        t.task.back() += " ...";
      }
    }
    if (task.time_s) {
      const double s = std::max(0.0, *task.time_s);
      char b[64];
      std::snprintf(b, sizeof b, "%s %d:%04.1f", task.time_label.c_str(), static_cast<int>(s / 60),
                    std::fmod(s, 60.0));
      t.clock = b;
    }
    t.after = x0 + 6 * u + (t.clock.empty() ? 0 : v_.text.width(t.clock, false) + 24 * u);
    if (!task.status.empty()) {
      t.status = v_.text.wrap(task.status, x1 - t.after - 6 * u, false);
      if (t.status.size() > 1 && !t.clock.empty()) {
        t.beside = false;
        t.status = v_.text.wrap(task.status, x1 - x0 - 12 * u, false);
      }
      if (t.status.size() > 2) t.status.resize(2);
    }
    return t;
  }

  // The task band: under the heading tape and the left column, the window's width less its margins, the task
  // wrapped, then the labelled clock and the status. Warnings stack under it, so nothing is drawn over the
  // task. Returns the y under it.
  double taskBand(double y) {
    const double x0 = 14 * u, x1 = W - 14 * u, lh = v_.text.lineHeight(false);
    const TaskLines t = taskLines(x0, x1);
    const std::size_t n = t.rows();
    if (n == 0) return y;
    const double top = y - 0.6 * lh, bottom = top + static_cast<double>(n) * lh + 0.3 * lh;
    gl::rect(x0, top, x1, bottom, kHudBlack, 0.35);
    for (const auto& l : t.task) {
      text(x0 + 6 * u, y, l, kHudWhite);
      y += lh;
    }
    const HudRgb status_rgb = st_.task.failing ? kHudAmber : kHudGreen;
    if (t.clockRow()) {
      text(x0 + 6 * u, y, t.clock, kHudWhite);
      if (t.beside && !t.status.empty()) text(t.after, y, t.status.front(), status_rgb);
      y += lh;
    }
    for (std::size_t k = t.beside ? 1 : 0; k < t.status.size(); ++k) {
      text(t.beside ? t.after : x0 + 6 * u, y, t.status[k], status_rgb);
      y += lh;
    }
    return bottom + 0.9 * v_.text.lineHeight(true);
  }

  // Warnings, stacked in their own place under the task band. Returns the y under them.
  double warnings(double y) {
    std::vector<std::pair<std::string, HudRgb>> w;
    if (st_.paused) w.push_back({"PAUSED", kHudWhite});
    if (f_.t_s < st_.collision_until_s) {
      w.push_back({"COLLISION", kHudRed});
    } else if (f_.in_contact) {
      w.push_back({"IN CONTACT", kHudAmber});  // resting on the ground or against a wall
    }
    if (st_.in_geofence) w.push_back({"GEOFENCE", kHudRed});
    if (st_.in_los) w.push_back({"LOSS OF SEPARATION", kHudRed});
    if (st_.sensor_stale || !f_.sensor_valid) w.push_back({"SENSOR STALE", kHudAmber});
    if (st_.pad_unplugged) w.push_back({"PAD UNPLUGGED - HOLDING HOVER", kHudAmber});
    if (!st_.notice.empty() && f_.t_s < st_.notice_until_s) w.push_back({st_.notice, kHudWhite});
    for (const auto& [s, c] : w) {
      text(cx(), y, s, c, true, 0);
      y += v_.text.lineHeight(true);
    }
    return y;
  }

  // The instructor's timeline (a played-back session): a bar along the foot between the stick panels and the
  // radar, the events as coloured ticks, the playback's place as a white cursor, the keys above it.
  void timeline() {
    if (!st_.timeline || !(st_.timeline->t1_s > st_.timeline->t0_s)) return;
    const auto& tl = *st_.timeline;
    const double x0 = 14 * u + 2 * (70 * u + 12 * u) + 30 * u, x1 = W - 2 * 80 * u - 40 * u;
    const double yb = H - 30 * u;
    if (!(x1 - x0 > 60 * u)) return;
    gl::rect(x0, yb - 8 * u, x1, yb + 8 * u, kHudBlack, 0.55);
    gl::frameRect(x0, yb - 8 * u, x1, yb + 8 * u, kHudWhite, 0.7);
    const auto at = [&](double t) { return x0 + (x1 - x0) * (t - tl.t0_s) / (tl.t1_s - tl.t0_s); };
    gl::lineWidth(std::max(1.0, 2.0 * u));
    for (const auto& mk : tl.marks) {
      gl::colour(markColour(mk.kind));
      const double x = at(mk.t_s);
      gl::line(x, yb - 8 * u, x, yb + 8 * u);
    }
    gl::colour(kHudWhite);
    gl::lineWidth(std::max(1.0, 3.0 * u));
    const double xn = at(std::clamp(tl.now_s, tl.t0_s, tl.t1_s));
    gl::line(xn, yb - 13 * u, xn, yb + 13 * u);
    gl::lineWidth(std::max(1.0, 1.5 * u));
    // The keys above the bar, wrapped upward (the last line nearest it).
    const auto lines = v_.text.wrap(tl.label, x1 - x0, false);
    double yl = yb - 24 * u -
                (lines.empty() ? 0.0 : static_cast<double>(lines.size() - 1) * v_.text.lineHeight(false));
    for (const auto& l : lines) {
      text(0.5 * (x0 + x1), yl, l, kHudWhite, false, 0);
      yl += v_.text.lineHeight(false);
    }
  }

  // The artificial horizon last, clipped to below the task band and the warnings (y): the ladder never runs
  // through the text above it. The horizon line and a pitch ladder rolled with the vehicle (FlightGear
  // style), centred where the camera draws the horizon (the chase camera looks down a little: above the
  // centre); the aircraft symbol fixed.
  void horizon(double y) {
    gl::clipAbove(v_.camera.width_px, v_.camera.height_px, static_cast<int>(std::min(y, 0.5 * H)));
    const double hy = std::clamp(v_.horizon_y, 0.25 * H, 0.75 * H);
    const double px_per_rad = v_.camera.fx();  // the horizon where the view would put it (chase: about)
    const double roll = f_.rpy_rad.x(), pitch = f_.rpy_rad.y();
    gl::colour(kHudGreen, 0.9);
    gl::pushTransform(cx(), hy, roll * 180.0 / M_PI);
    const double off = -pitch * px_per_rad * 0.5;  // +pitch is nose down: the horizon rises
    gl::line(-160 * u, off, -40 * u, off);
    gl::line(40 * u, off, 160 * u, off);
    for (int deg = -30; deg <= 30; deg += 10) {
      if (deg == 0) continue;
      const double ly = off - deg * M_PI / 180.0 * px_per_rad * 0.5;
      if (std::abs(ly) > 0.35 * H) continue;
      gl::line(-60 * u, ly, -25 * u, ly);
      gl::line(25 * u, ly, 60 * u, ly);
    }
    gl::popTransform();
    gl::colour(kHudAmber);
    gl::line(cx() - 30 * u, hy, cx() - 10 * u, hy);
    gl::line(cx() + 10 * u, hy, cx() + 30 * u, hy);
    gl::line(cx() - 10 * u, hy, cx(), hy + 8 * u);
    gl::line(cx(), hy + 8 * u, cx() + 10 * u, hy);
    gl::clipOff();
  }
};

}  // namespace

void drawHud(const HudView& view, const HudState& st) {
  HudPainter(view, st).draw();
}

}  // namespace pav::trainer
