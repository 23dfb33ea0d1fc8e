#include "trainer/view/view_renderer.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>

#include "trainer/render/gl/render.hpp"
#include "trainer/render/gl/scene.hpp"
#include "trainer/view/hud_draw.hpp"
#include "trainer/view/hud_style.hpp"
#include "trainer/view/hud_text.hpp"
#include "trainer/view/questionnaire.hpp"
#include "trainer/view/sagat_page.hpp"
#include "trainer/view/scene_marks.hpp"
#include "vehicle/vehicle.hpp"

namespace pav::trainer {
namespace {

constexpr double kViewFovDeg = 90.0;
constexpr double kViewFar_m = 400.0;
// Under the SAGAT probe's page, instead of the scene.
constexpr HudRgb kSagatBlank{16, 20, 28};

HudRgb buildingColour(std::size_t k) {
  static constexpr HudRgb palette[] = {{205, 195, 175}, {185, 190, 200}, {210, 180, 150},
                                       {170, 180, 170}, {215, 210, 200}, {160, 170, 190}};
  return palette[(k * 2654435761u >> 7) % std::size(palette)];
}

// CPU drawing on a read-back frame (the results screen needs no scene, so no world: it is drawn after the
// session, when the world it flew in is gone): a rectangle blended over a W x H image.
void blendRect(std::vector<std::uint8_t>& rgb, int W, int H, double x0, double y0, double x1, double y1,
               const HudRgb& c, double a) {
  const int ax = std::clamp(static_cast<int>(x0), 0, W), bx = std::clamp(static_cast<int>(x1), 0, W);
  const int ay = std::clamp(static_cast<int>(y0), 0, H), by = std::clamp(static_cast<int>(y1), 0, H);
  const int alpha = static_cast<int>(std::clamp(a, 0.0, 1.0) * 255);
  for (int y = ay; y < by; ++y)
    for (int x = ax; x < bx; ++x) {
      std::uint8_t* d = rgb.data() + 3 * (static_cast<std::size_t>(y) * W + x);
      for (int k = 0; k < 3; ++k)
        d[k] = static_cast<std::uint8_t>((d[k] * (255 - alpha) + c[k] * alpha) / 255);
    }
}

HudRgb toneColour(ResultsScreen::Tone tone) {
  using Tone = ResultsScreen::Tone;
  return tone == Tone::kGood      ? kHudGreen
         : tone == Tone::kBad     ? HudRgb{255, 120, 110}
         : tone == Tone::kHeading ? kHudCyan
                                  : kHudWhite;
}

}  // namespace

struct ViewRenderer::Impl {
  const recordings::Scenario& sc;
  const World& world;
  avoidance::PinholeCamera camera;
  Renderer renderer;
  bool hud = true;
  HudText text;

  Impl(const recordings::Scenario& s, const World& w, const avoidance::PinholeCamera& cam, RenderOptions o)
      : sc(s), world(w), camera(cam), renderer(cam, o), text(cam.width_px, cam.height_px) {}

  // The world's boxes at t, coloured by what they are: sceneAt keeps the world's order; the box's label names
  // its object (labels are object index + 1, see World::objects).
  RenderScene scene(double t, const Eigen::Vector3d& eye_W) const {
    RenderScene s = sceneAt(sc, world, t, eye_W, kViewFar_m);
    for (auto& b : s.boxes) {
      const std::size_t k = b.label >= 1 ? static_cast<std::size_t>(b.label - 1) : 0;
      const bool traffic = k >= world.traffic.first && k < world.traffic.first + world.traffic.count;
      if (traffic) {
        b.rgb = kTrafficOrange;
        b.textured = false;
      } else if (b.facade) {
        b.rgb = buildingColour(k);
      } else {
        b.rgb = {220, 80, 70};  // the scenario's obstacles
      }
    }
    s.sky_rgb = {135, 185, 235};
    s.ground_rgb = {185, 190, 170};
    return s;
  }

  // The results screen's panel: the frozen frame dimmed, a dark panel with a border in the verdict's colour
  // (an answer page's: green, the SAGAT probe's cyan). Returns the panel's corners (x0, y0, x1, y1).
  std::array<double, 4> resultsPanel(const HudRgb& edge, std::vector<std::uint8_t>& rgb) const {
    const int Wi = camera.width_px, Hi = camera.height_px;
    const double W = Wi, H = Hi, u = H / 540.0;
    blendRect(rgb, Wi, Hi, 0, 0, W, H, kHudBlack, 0.35);
    const double m = std::max(8.0, 0.05 * W), x0 = m, x1 = W - m, y0 = std::max(8.0, 0.05 * H), y1 = H - y0;
    blendRect(rgb, Wi, Hi, x0, y0, x1, y1, {10, 14, 20}, 0.92);
    const double b = std::max(1.0, std::round(2.0 * u));
    blendRect(rgb, Wi, Hi, x0, y0, x1, y0 + b, edge, 0.9);
    blendRect(rgb, Wi, Hi, x0, y1 - b, x1, y1, edge, 0.9);
    blendRect(rgb, Wi, Hi, x0, y0, x0 + b, y1, edge, 0.9);
    blendRect(rgb, Wi, Hi, x1 - b, y0, x1, y1, edge, 0.9);
    return {x0, y0, x1, y1};
  }

  // The results screen: the frozen last frame dimmed under a panel with the verdict, the lines wrapped to the
  // panel (as many as fit: the terminal has every line), and the keys at its foot.
  void composeResults(const ResultsScreen& r, std::vector<std::uint8_t>& rgb) {
    const double u = camera.height_px / 540.0;
    text.clear();
    const auto [x0, y0, x1, y1] = resultsPanel(r.good ? kHudGreen : kHudRed, rgb);
    const double lh = text.lineHeight(false), bh = text.lineHeight(true), pad = 14 * u;
    const auto at = [&](double x, double y, const std::string& s, const HudRgb& c, bool big = false,
                        int align = -1) {
      text.add(static_cast<int>(x), static_cast<int>(y), s, c, big, align);
    };
    double y = y0 + pad + 0.5 * lh;
    at(x0 + pad, y, r.title, kHudWhite);
    y += 0.5 * lh + 0.6 * bh;
    for (const auto& l : text.wrap(r.verdict, x1 - x0 - 2 * pad, true)) {
      at(x0 + pad, y, l, r.good ? kHudGreen : kHudRed, true);
      y += bh;
    }
    y += 0.3 * lh;
    const double foot = r.keys.empty() ? y1 - pad : y1 - pad - 1.2 * lh;
    for (const auto& l : r.lines) {
      if (l.tone == ResultsScreen::Tone::kHeading) y += 0.4 * lh;
      bool first = true;  // continuation lines indented
      for (const auto& w : text.wrap(l.text, x1 - x0 - 2 * pad - 20 * u, false)) {
        if (y > foot) break;
        at(x0 + pad + (first ? 0 : 20 * u), y, w, toneColour(l.tone));
        y += lh;
        first = false;
      }
    }
    if (!r.keys.empty()) at(0.5 * (x0 + x1), y1 - pad - 0.3 * lh, r.keys, kHudAmber, false, 0);
    text.composite(rgb);
  }

  // An answer page (the TLX, the SAGAT probe) in the panel over rgb, the image under it.
  template <class Page>
  void composePage(const Page& page, const HudRgb& edge, std::vector<std::uint8_t>& rgb) {
    const int W = camera.width_px, H = camera.height_px;
    rgb.resize(static_cast<std::size_t>(W) * H * 3);
    text.clear();
    page.draw(resultsPanel(edge, rgb), H / 540.0, text,
              [&](double x0, double y0, double x1, double y1, const HudRgb& c, double a) {
                blendRect(rgb, W, H, x0, y0, x1, y1, c, a);
              });
    text.composite(rgb);
  }
};

ViewRenderer::ViewRenderer(const recordings::Scenario& sc, const World& world, int width, int height,
                           bool hud) {
  if (width < 64 || height < 64 || width > 4096 || height > 4096) {
    throw std::invalid_argument("view size " + std::to_string(width) + "x" + std::to_string(height) +
                                ": must be in [64, 4096] pixels each");
  }
  avoidance::PinholeCamera cam;
  cam.width_px = width;
  cam.height_px = height;
  cam.fov_h_deg = kViewFovDeg;
  RenderOptions o = renderOptions(sc);
  o.near_m = 0.05;
  o.far_m = kViewFar_m;
  impl_ = std::make_unique<Impl>(sc, world, cam, o);
  impl_->hud = hud;
}

ViewRenderer::~ViewRenderer() = default;

int ViewRenderer::width() const {
  return impl_->camera.width_px;
}
int ViewRenderer::height() const {
  return impl_->camera.height_px;
}
void ViewRenderer::setHud(bool on) {
  impl_->hud = on;
}
bool ViewRenderer::hasText() const {
  return impl_->text.hasFont();
}

namespace {
// The optical frame looking from eye toward target (x right, y down, z forward); up is world +z.
Eigen::Isometry3d lookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target) {
  const Eigen::Vector3d z = (target - eye).normalized();
  Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ());
  if (x.norm() < 1e-6) x = Eigen::Vector3d::UnitY().cross(z);
  x.normalize();
  return opticalFrame(x, z.cross(x), z, eye);
}
}  // namespace

Eigen::Isometry3d ViewRenderer::cameraPose(ViewMode mode, const Eigen::Vector3d& p,
                                           const Eigen::Quaterniond& q) const {
  const Eigen::Vector3d rpy = vehicle::eulerRpy(q);
  const Eigen::Vector3d h(std::cos(rpy.z()), std::sin(rpy.z()), 0.0);
  const double r = impl_->sc.vehicle.arm_radius_m;
  switch (mode) {
    case ViewMode::kChase: {
      // AirSim's "fly with me": behind and above, heading-locked, level.
      const double back = std::max(2.5, 14.0 * r), up = std::max(0.9, 5.0 * r);
      return lookAt(p - back * h + Eigen::Vector3d(0, 0, up), p + 6.0 * h);
    }
    case ViewMode::kFirstPerson: {
      Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
      X_WB.linear() = q.normalized().toRotationMatrix();
      X_WB.translation() = p;
      return X_WB * impl_->sc.sensor.rig.X_BL();
    }
    case ViewMode::kTopDown: {
      const Eigen::Vector3d y = -h, z(0, 0, -1);
      return opticalFrame(y.cross(z), y, z, p + Eigen::Vector3d(0, 0, 40.0));
    }
  }
  return Eigen::Isometry3d::Identity();
}

std::optional<Eigen::Vector2d> ViewRenderer::project(const Eigen::Isometry3d& X_WC,
                                                     const Eigen::Vector3d& p_W) const {
  const Eigen::Vector3d c = X_WC.inverse() * p_W;
  if (c.z() <= 1e-6) return std::nullopt;
  const auto& cam = impl_->camera;
  return Eigen::Vector2d(cam.cx() + cam.fx() * c.x() / c.z(), cam.cy() + cam.fx() * c.y() / c.z());
}

void ViewRenderer::renderQuestionnaire(const std::vector<std::uint8_t>& frame, const TlxQuestionnaire& q,
                                       std::vector<std::uint8_t>& rgb) {
  rgb = frame;
  impl_->composePage(q, kHudGreen, rgb);
}

void ViewRenderer::renderSagat(const SagatPage& page, std::vector<std::uint8_t>& rgb) {
  // No frame under it: the scene is hidden while the pilot answers from memory.
  rgb.clear();
  for (std::size_t i = 0, n = static_cast<std::size_t>(width()) * height(); i < n; ++i)
    rgb.insert(rgb.end(), kSagatBlank.begin(), kSagatBlank.end());
  impl_->composePage(page, kHudCyan, rgb);
}

void ViewRenderer::renderResults(const std::vector<std::uint8_t>& frame, const ResultsScreen& results,
                                 std::vector<std::uint8_t>& rgb) {
  rgb = frame;
  rgb.resize(static_cast<std::size_t>(width()) * height() * 3, 0);
  impl_->composeResults(results, rgb);
}

void ViewRenderer::render(const HudState& st, std::vector<std::uint8_t>& rgb) {
  auto& m = *impl_;
  const auto& f = st.frame;
  const Eigen::Quaterniond q = Eigen::AngleAxisd(f.rpy_rad.z(), Eigen::Vector3d::UnitZ()) *
                               Eigen::AngleAxisd(f.rpy_rad.y(), Eigen::Vector3d::UnitY()) *
                               Eigen::AngleAxisd(f.rpy_rad.x(), Eigen::Vector3d::UnitX());
  const Eigen::Isometry3d X_WC = cameraPose(st.mode, f.p_WB, q);
  const RenderScene scene = m.scene(f.t_s, X_WC.translation());
  m.text.clear();
  // The horizon: a level point far along the heading, at the eye's height.
  const Eigen::Vector3d ahead(std::cos(f.rpy_rad.z()), std::sin(f.rpy_rad.z()), 0.0);
  const auto hz = project(X_WC, X_WC.translation() + 1e4 * ahead);
  HudView hud{m.sc,
              m.world,
              m.camera,
              m.text,
              hz && st.mode != ViewMode::kTopDown ? hz->y() : 0.5 * m.camera.height_px,
              std::nullopt};
  m.renderer.renderColour(scene, X_WC, rgb, [&] {
    drawAirspace(m.sc.airspace, st);
    if (st.mode != ViewMode::kFirstPerson && st.draw_vehicle) drawVehicle(m.sc, f.p_WB, q);
    if (m.hud) {
      if (const auto tip = drawForce(m.sc, st, q, m.camera.height_px)) hud.force_tip = project(X_WC, *tip);
      drawHud(hud, st);
    }
  });
  if (m.hud) m.text.composite(rgb);
}

}  // namespace pav::trainer
