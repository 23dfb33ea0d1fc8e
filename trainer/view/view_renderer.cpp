#include "trainer/view/view_renderer.hpp"

#include <GL/gl.h>
#include <SDL.h>
#include <SDL_ttf.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <optional>
#include <stdexcept>
#include <string>
#include <unordered_map>

#include "recordings/scenario/airspace_geometry.hpp"
#include "trainer/render/render.hpp"
#include "trainer/render/scene.hpp"
#include "vehicle/command.hpp"
#include "vehicle/vehicle.hpp"

namespace pav::trainer {
namespace {

using Rgb = std::array<std::uint8_t, 3>;

constexpr Rgb kHudGreen{80, 255, 120};
constexpr Rgb kHudWhite{240, 240, 240};
constexpr Rgb kHudRed{255, 70, 60};
constexpr Rgb kHudAmber{255, 190, 40};
constexpr Rgb kHudCyan{90, 220, 255};
constexpr Rgb kForce{255, 235, 0};  // the assist force: yellow with a black outline, reads on red obstacles
constexpr double kViewFovDeg = 90.0;
constexpr double kViewFar_m = 400.0;

// Text is queued while the GL part of the HUD is drawn and set over the read-back image afterwards.
struct Text {
  int x = 0, y = 0;
  std::string s;
  Rgb rgb = kHudWhite;
  bool big = false;
  int align = -1;  // -1 left, 0 centre, +1 right
};

const char* kFontPaths[] = {
    "/usr/share/fonts/truetype/dejavu/DejaVuSansMono-Bold.ttf",
    "/usr/share/fonts/truetype/dejavu/DejaVuSans-Bold.ttf",
    "/usr/share/fonts/truetype/dejavu/DejaVuSansMono.ttf",
    "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf",
};

void colour(const Rgb& c, double a = 1.0) {
  glColor4ub(c[0], c[1], c[2], static_cast<GLubyte>(std::clamp(a, 0.0, 1.0) * 255));
}

Rgb buildingColour(std::size_t k) {
  static constexpr Rgb palette[] = {{205, 195, 175}, {185, 190, 200}, {210, 180, 150},
                                    {170, 180, 170}, {215, 210, 200}, {160, 170, 190}};
  return palette[(k * 2654435761u >> 7) % std::size(palette)];
}

std::string fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

}  // namespace

struct ViewRenderer::Impl {
  const recordings::Scenario& sc;
  const World& world;
  avoidance::PinholeCamera camera;
  Renderer renderer;
  bool hud = true;
  std::vector<Text> texts;
  TTF_Font* font = nullptr;
  TTF_Font* font_big = nullptr;
  bool ttf_started = false;
  // Rendered strings (the HUD's strings change a few a frame); cleared when it grows large.
  std::unordered_map<std::string, SDL_Surface*> cache;

  Impl(const recordings::Scenario& s, const World& w, const avoidance::PinholeCamera& cam, RenderOptions o)
      : sc(s), world(w), camera(cam), renderer(cam, o) {}

  ~Impl() {
    for (auto& [k, v] : cache) SDL_FreeSurface(v);
    if (font) TTF_CloseFont(font);
    if (font_big) TTF_CloseFont(font_big);
    if (ttf_started) TTF_Quit();
  }

  void startText() {
    if (TTF_Init() != 0) return;
    ttf_started = true;
    const int small = std::max(10, camera.height_px / 36), big = std::max(14, camera.height_px / 22);
    for (const char* p : kFontPaths) {
      font = TTF_OpenFont(p, small);
      if (!font) continue;
      font_big = TTF_OpenFont(p, big);
      break;
    }
  }

  SDL_Surface* rendered(const Text& t) {
    TTF_Font* f = t.big && font_big ? font_big : font;
    if (!f || t.s.empty()) return nullptr;
    std::string key = t.s;
    key += t.big ? '\1' : '\0';
    key.append(reinterpret_cast<const char*>(t.rgb.data()), 3);
    if (auto it = cache.find(key); it != cache.end()) return it->second;
    SDL_Surface* raw = TTF_RenderUTF8_Blended(f, t.s.c_str(), SDL_Color{t.rgb[0], t.rgb[1], t.rgb[2], 255});
    if (!raw) return nullptr;
    SDL_Surface* s = SDL_ConvertSurfaceFormat(raw, SDL_PIXELFORMAT_RGBA32, 0);
    SDL_FreeSurface(raw);
    if (!s) return nullptr;
    if (cache.size() > 600) {
      for (auto& [k, v] : cache) SDL_FreeSurface(v);
      cache.clear();
    }
    cache.emplace(std::move(key), s);
    return s;
  }

  // Each string over the image, with a dark outline so it reads on sky and facades alike.
  void compositeText(std::vector<std::uint8_t>& rgb) {
    const int W = camera.width_px, H = camera.height_px;
    for (const Text& t : texts) {
      SDL_Surface* s = rendered(t);
      if (!s) continue;
      int x0 = t.x - (t.align == 0 ? s->w / 2 : t.align > 0 ? s->w : 0);
      int y0 = t.y - s->h / 2;
      for (int pass = 0; pass < 2; ++pass) {
        for (int y = 0; y < s->h; ++y) {
          const auto* row = static_cast<const std::uint8_t*>(s->pixels) + y * s->pitch;
          for (int x = 0; x < s->w; ++x) {
            const int a = row[4 * x + 3];
            if (a == 0) continue;
            const auto blend = [&](int px, int py, int r, int g, int b, int alpha) {
              if (px < 0 || py < 0 || px >= W || py >= H) return;
              std::uint8_t* d = rgb.data() + 3 * (static_cast<std::size_t>(py) * W + px);
              d[0] = static_cast<std::uint8_t>((d[0] * (255 - alpha) + r * alpha) / 255);
              d[1] = static_cast<std::uint8_t>((d[1] * (255 - alpha) + g * alpha) / 255);
              d[2] = static_cast<std::uint8_t>((d[2] * (255 - alpha) + b * alpha) / 255);
            };
            if (pass == 0) {
              blend(x0 + x + 1, y0 + y + 1, 0, 0, 0, a * 3 / 4);
            } else {
              blend(x0 + x, y0 + y, row[4 * x], row[4 * x + 1], row[4 * x + 2], a);
            }
          }
        }
      }
    }
  }

  void text(int x, int y, std::string s, const Rgb& c = kHudWhite, bool big = false, int align = -1) {
    texts.push_back({x, y, std::move(s), c, big, align});
  }

  // The width a string sets at (an estimate without a font).
  int textWidth(const std::string& s, bool big) const {
    TTF_Font* f = big && font_big ? font_big : font;
    int w = 0, h = 0;
    if (f && TTF_SizeUTF8(f, s.c_str(), &w, &h) == 0) return w;
    return static_cast<int>(s.size()) * (big ? 14 : 9) * camera.height_px / 540;
  }
  int lineHeight(bool big) const {
    TTF_Font* f = big && font_big ? font_big : font;
    return f ? TTF_FontLineSkip(f) : (big ? 26 : 16) * camera.height_px / 540;
  }
  // Words onto lines no wider than max_px (a word wider than that on a line of its own, cut at the edge).
  std::vector<std::string> wrap(const std::string& s, double max_px, bool big) const {
    std::vector<std::string> out;
    std::string line, word;
    const auto flush_word = [&] {
      if (word.empty()) return;
      const std::string joined = line.empty() ? word : line + " " + word;
      if (line.empty() || textWidth(joined, big) <= max_px) {
        line = joined;
      } else {
        out.push_back(line);
        line = word;
      }
      word.clear();
    };
    for (char ch : s) {
      if (ch == ' ') {
        flush_word();
      } else {
        word += ch;
      }
    }
    flush_word();
    if (!line.empty()) out.push_back(line);
    return out;
  }

  // ---- the scene
  // -------------------------------------------------------------------------------------------

  RenderScene scene(double t, const Eigen::Vector3d& eye_W) const {
    RenderScene s = sceneAt(sc, world, t, eye_W, kViewFar_m);
    // sceneAt keeps the world's order; the box's label names its object (labels are object index + 1, see
    // World::objects): colour by what it is.
    for (auto& b : s.boxes) {
      const std::size_t k = b.label >= 1 ? static_cast<std::size_t>(b.label - 1) : 0;
      const bool traffic = k >= world.traffic.first && k < world.traffic.first + world.traffic.count;
      if (traffic) {
        b.rgb = {255, 140, 30};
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

  // ---- in the world: the airspace and the vehicle
  // ----------------------------------------------------------

  void drawAirspace(const HudState& st) const {
    const auto& a = sc.airspace;
    glDisable(GL_CULL_FACE);
    glEnable(GL_BLEND);
    glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    glLineWidth(2.0f);
    for (const auto& w : a.airways) {
      for (std::size_t i = 0; i + 1 < w.polyline_W.size(); ++i) {
        const Eigen::Vector2d p0 = w.polyline_W[i], p1 = w.polyline_W[i + 1];
        const Eigen::Vector2d d = (p1 - p0).normalized();
        const Eigen::Vector2d n(-d.y(), d.x());
        colour(kHudCyan, 0.55);
        glBegin(GL_LINES);
        for (double side : {-1.0, 1.0}) {
          for (double z : {w.floor_m, w.ceiling_m}) {
            const Eigen::Vector2d q0 = p0 + side * w.half_width_m * n, q1 = p1 + side * w.half_width_m * n;
            glVertex3d(q0.x(), q0.y(), z);
            glVertex3d(q1.x(), q1.y(), z);
          }
        }
        glEnd();
        // The corridor's floor as a faint band.
        colour(kHudCyan, 0.12);
        glBegin(GL_QUADS);
        const Eigen::Vector2d a0 = p0 - w.half_width_m * n, a1 = p1 - w.half_width_m * n;
        const Eigen::Vector2d b0 = p0 + w.half_width_m * n, b1 = p1 + w.half_width_m * n;
        glVertex3d(a0.x(), a0.y(), w.floor_m);
        glVertex3d(a1.x(), a1.y(), w.floor_m);
        glVertex3d(b1.x(), b1.y(), w.floor_m);
        glVertex3d(b0.x(), b0.y(), w.floor_m);
        glEnd();
      }
    }
    for (const auto& g : a.gates) {
      const double h = g.heading_deg * M_PI / 180.0;
      const Eigen::Vector3d across(std::cos(h), -std::sin(h), 0.0);  // normal (sin h, cos h) turned right
      const Eigen::Vector3d c = g.center_W;
      const double hw = 0.5 * g.size_m.x(), hh = 0.5 * g.size_m.y();
      const bool next = g.order == st.next_gate, passed = g.order < st.next_gate;
      glLineWidth(next ? 5.0f : 2.5f);
      colour(next ? kHudGreen : passed ? Rgb{150, 150, 150} : kHudAmber, next ? 1.0 : 0.8);
      glBegin(GL_LINE_LOOP);
      for (const auto& [u, v] : std::array<std::array<double, 2>, 4>{{{-1, -1}, {1, -1}, {1, 1}, {-1, 1}}}) {
        const Eigen::Vector3d p = c + u * hw * across + Eigen::Vector3d(0, 0, v * hh);
        glVertex3d(p.x(), p.y(), p.z());
      }
      glEnd();
    }
    glLineWidth(2.0f);
    for (const auto& f : a.geofences) {
      const double t = st.frame.t_s;
      if (t < f.active_from_s || t >= f.active_until_s) continue;
      const double top = std::min(f.ceiling_m, 150.0);
      colour(kHudRed, 0.8);
      glBegin(GL_LINES);
      for (std::size_t i = 0; i < f.polygon_W.size(); ++i) {
        const auto& p = f.polygon_W[i];
        const auto& q = f.polygon_W[(i + 1) % f.polygon_W.size()];
        glVertex3d(p.x(), p.y(), f.floor_m);
        glVertex3d(p.x(), p.y(), top);
        for (double z : {f.floor_m + 0.05, top}) {
          glVertex3d(p.x(), p.y(), z);
          glVertex3d(q.x(), q.y(), z);
        }
      }
      glEnd();
    }
    // Vertiports: a dark pad a few cm above its surface, a white border and an H along its heading; the
    // destination's H amber.
    for (const auto& v : a.vertiports) {
      const double psi = v.heading_deg * M_PI / 180.0;
      const Eigen::Vector3d along(std::sin(psi), std::cos(psi), 0.0), across(along.y(), -along.x(), 0.0);
      const Eigen::Vector3d c = v.center_W + Eigen::Vector3d(0, 0, 0.03);
      const double hl = 0.5 * v.size_m.x(), hw = 0.5 * v.size_m.y();
      const auto at = [&](double u, double w) {
        const Eigen::Vector3d p = c + u * hl * along + w * hw * across;
        glVertex3d(p.x(), p.y(), p.z());
      };
      colour(Rgb{60, 60, 66}, 0.9);
      glBegin(GL_QUADS);
      at(-1, -1), at(1, -1), at(1, 1), at(-1, 1);
      glEnd();
      glLineWidth(3.0f);
      colour(Rgb{240, 240, 240}, 1.0);
      glBegin(GL_LINE_LOOP);
      at(-0.9, -0.9), at(0.9, -0.9), at(0.9, 0.9), at(-0.9, 0.9);
      glEnd();
      glLineWidth(5.0f);
      colour(v.name == a.destination ? kHudAmber : Rgb{240, 240, 240}, 1.0);
      glBegin(GL_LINES);
      at(-0.5, -0.35), at(0.5, -0.35);  // the H's two bars along the heading, its rung across
      at(-0.5, 0.35), at(0.5, 0.35);
      at(0.0, -0.35), at(0.0, 0.35);
      glEnd();
    }
    glDisable(GL_BLEND);
    glLineWidth(1.0f);
  }

  static void box(const Eigen::Vector3d& c, const Eigen::Vector3d& h, const Rgb& rgb) {
    const double shade[3] = {0.8, 0.7, 1.0};
    glBegin(GL_QUADS);
    for (int axis = 0; axis < 3; ++axis) {
      const int ua = (axis + 1) % 3, va = (axis + 2) % 3;
      for (int side = -1; side <= 1; side += 2) {
        glColor4ub(static_cast<GLubyte>(rgb[0] * shade[axis]), static_cast<GLubyte>(rgb[1] * shade[axis]),
                   static_cast<GLubyte>(rgb[2] * shade[axis]), 255);
        const double us[4] = {-1, 1, 1, -1}, vs[4] = {-1.0 * side, -1.0 * side, 1.0 * side, 1.0 * side};
        for (int k = 0; k < 4; ++k) {
          Eigen::Vector3d p = c;
          p[axis] += side * h[axis];
          p[ua] += us[k] * h[ua];
          p[va] += vs[k] * h[va];
          glVertex3d(p.x(), p.y(), p.z());
        }
      }
    }
    glEnd();
  }

  // A quad-X: body, two arms, four rotors, the front arms red (FLU body frame).
  void drawVehicle(const Eigen::Vector3d& p_WB, const Eigen::Quaterniond& q_WB) const {
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.linear() = q_WB.normalized().toRotationMatrix();
    X.translation() = p_WB;
    glMatrixMode(GL_MODELVIEW);
    glPushMatrix();
    glMultMatrixd(X.matrix().data());
    glDisable(GL_CULL_FACE);
    const double r = sc.vehicle.arm_radius_m;
    box({0, 0, 0}, {0.28 * r, 0.22 * r, 0.12 * r}, {40, 40, 48});
    for (int i = 0; i < 4; ++i) {
      const double a = M_PI / 4 + i * M_PI / 2;
      const Eigen::Vector3d tip(std::cos(a) * r, std::sin(a) * r, 0.0);
      const bool front = tip.x() > 0;
      box(0.5 * tip, {std::abs(0.5 * tip.x()) + 0.04 * r, std::abs(0.5 * tip.y()) + 0.04 * r, 0.04 * r},
          front ? Rgb{220, 40, 40} : Rgb{60, 60, 70});
      // The rotor: a flat disc.
      glColor4ub(front ? 255 : 200, front ? 120 : 200, front ? 120 : 210, 255);
      glBegin(GL_TRIANGLE_FAN);
      glVertex3d(tip.x(), tip.y(), 0.08 * r);
      for (int k = 0; k <= 16; ++k) {
        const double b = 2 * M_PI * k / 16;
        glVertex3d(tip.x() + 0.45 * r * std::cos(b), tip.y() + 0.45 * r * std::sin(b), 0.08 * r);
      }
      glEnd();
    }
    glPopMatrix();
  }

  // ---- the HUD, in pixels (x right, y down)
  // ----------------------------------------------------------------

  void rect(double x0, double y0, double x1, double y1, const Rgb& c, double a) const {
    colour(c, a);
    glBegin(GL_QUADS);
    glVertex2d(x0, y0);
    glVertex2d(x1, y0);
    glVertex2d(x1, y1);
    glVertex2d(x0, y1);
    glEnd();
  }
  void frameRect(double x0, double y0, double x1, double y1, const Rgb& c, double a) const {
    colour(c, a);
    glBegin(GL_LINE_LOOP);
    glVertex2d(x0, y0);
    glVertex2d(x1, y0);
    glVertex2d(x1, y1);
    glVertex2d(x0, y1);
    glEnd();
  }
  void line(double x0, double y0, double x1, double y1) const {
    glBegin(GL_LINES);
    glVertex2d(x0, y0);
    glVertex2d(x1, y1);
    glEnd();
  }
  void dot(double x, double y, double r, const Rgb& c) const {
    colour(c);
    glBegin(GL_TRIANGLE_FAN);
    glVertex2d(x, y);
    for (int k = 0; k <= 12; ++k)
      glVertex2d(x + r * std::cos(2 * M_PI * k / 12), y + r * std::sin(2 * M_PI * k / 12));
    glEnd();
  }

  // Where this frame's camera draws the horizon (image y), and the assist force arrow's tip (none: hidden).
  double horizon_y = 0.0;
  std::optional<Eigen::Vector2d> force_tip;

  // The arrow shows while the converter's output is non-zero (above its dead-band) and the assist is on.
  bool forceShown(const HudState& st) const {
    const auto& a = st.frame.avoidance;
    const bool acting = a.roll_rad != 0.0 || a.pitch_rad != 0.0 || a.thrust_n != 0.0;
    return acting && st.assist_on && st.frame.F_capped_B.norm() > 0 && sc.converter.f_max.maxCoeff() > 0;
  }

  // The assist force as a 3-D arrow at the vehicle (in first person 1.5 m ahead of the eye), in the world
  // with its lift: 3 m at F_max, drawn over everything, yellow on a black outline. Returns its tip.
  std::optional<Eigen::Vector3d> drawForce(const HudState& st, const Eigen::Quaterniond& q_WB) const {
    if (!forceShown(st)) return std::nullopt;
    const auto& f = st.frame;
    const Eigen::Matrix3d R_WB = q_WB.normalized().toRotationMatrix();
    const Eigen::Vector3d F_W = R_WB * f.F_capped_B;
    const double fmax = sc.converter.f_max.maxCoeff();
    const double len = std::max(0.4, 3.0 * std::min(1.0, F_W.norm() / fmax));
    const Eigen::Vector3d d = F_W.normalized();
    Eigen::Vector3d o = f.p_WB;
    if (st.mode == ViewMode::kFirstPerson)
      o += 1.5 * (R_WB * Eigen::Vector3d::UnitX()) - 0.3 * Eigen::Vector3d::UnitZ();
    const Eigen::Vector3d tip = o + len * d;
    Eigen::Vector3d side = d.cross(Eigen::Vector3d::UnitZ());
    if (side.norm() < 1e-6) side = d.cross(Eigen::Vector3d::UnitX());
    side.normalize();
    const Eigen::Vector3d up = side.cross(d).normalized();
    const double head = std::min(0.35 * len, 0.5);
    glDisable(GL_DEPTH_TEST);
    const double u = camera.height_px / 540.0;
    for (int pass = 0; pass < 2; ++pass) {
      glLineWidth(static_cast<GLfloat>((pass == 0 ? 7.0 : 3.5) * std::max(1.0, u)));
      colour(pass == 0 ? Rgb{0, 0, 0} : kForce);
      glBegin(GL_LINES);
      glVertex3d(o.x(), o.y(), o.z());
      glVertex3d(tip.x(), tip.y(), tip.z());
      for (const Eigen::Vector3d& n : {side, Eigen::Vector3d(-side), up, Eigen::Vector3d(-up)}) {
        const Eigen::Vector3d b = tip - head * d + 0.5 * head * n;
        glVertex3d(tip.x(), tip.y(), tip.z());
        glVertex3d(b.x(), b.y(), b.z());
      }
      glEnd();
    }
    glLineWidth(1.0f);
    glEnable(GL_DEPTH_TEST);
    return tip;
  }

  // Pixel coordinates (x right, y down) over the scene, blended, no depth: the HUD and the results screen.
  void beginOverlay() const {
    glMatrixMode(GL_PROJECTION);
    glLoadIdentity();
    glOrtho(0, camera.width_px, camera.height_px, 0, -1, 1);
    glMatrixMode(GL_MODELVIEW);
    glLoadIdentity();
    glDisable(GL_DEPTH_TEST);
    glDisable(GL_CULL_FACE);
    glEnable(GL_BLEND);
    glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
  }

  // CPU drawing on a read-back frame (the results screen needs no scene, so no world: it is drawn after the
  // session, when the world it flew in is gone).
  void cpuRect(std::vector<std::uint8_t>& rgb, double x0, double y0, double x1, double y1, const Rgb& c,
               double a) const {
    const int W = camera.width_px, H = camera.height_px;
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

  // The results screen: the frozen last frame dimmed under a panel with the verdict, the lines wrapped to the
  // panel, and the keys at its foot.
  void composeResults(const ResultsScreen& r, std::vector<std::uint8_t>& rgb) {
    const double W = camera.width_px, H = camera.height_px, u = H / 540.0;
    texts.clear();
    cpuRect(rgb, 0, 0, W, H, {0, 0, 0}, 0.35);
    const double m = std::max(8.0, 0.05 * W), x0 = m, x1 = W - m, y0 = std::max(8.0, 0.05 * H), y1 = H - y0;
    cpuRect(rgb, x0, y0, x1, y1, {10, 14, 20}, 0.92);
    const double b = std::max(1.0, std::round(2.0 * u));
    const Rgb edge = r.good ? kHudGreen : kHudRed;
    cpuRect(rgb, x0, y0, x1, y0 + b, edge, 0.9);
    cpuRect(rgb, x0, y1 - b, x1, y1, edge, 0.9);
    cpuRect(rgb, x0, y0, x0 + b, y1, edge, 0.9);
    cpuRect(rgb, x1 - b, y0, x1, y1, edge, 0.9);
    const double lh = lineHeight(false), bh = lineHeight(true), pad = 14 * u;
    double y = y0 + pad + 0.5 * lh;
    text(static_cast<int>(x0 + pad), static_cast<int>(y), r.title, kHudWhite);
    y += 0.5 * lh + 0.6 * bh;
    for (const auto& l : wrap(r.verdict, x1 - x0 - 2 * pad, true)) {
      text(static_cast<int>(x0 + pad), static_cast<int>(y), l, r.good ? kHudGreen : kHudRed, true);
      y += bh;
    }
    y += 0.3 * lh;
    const double foot = r.keys.empty() ? y1 - pad : y1 - pad - 1.2 * lh;
    for (const auto& l : r.lines) {
      const Rgb c = l.tone == ResultsScreen::Tone::kGood      ? kHudGreen
                    : l.tone == ResultsScreen::Tone::kBad     ? Rgb{255, 120, 110}
                    : l.tone == ResultsScreen::Tone::kHeading ? kHudCyan
                                                              : kHudWhite;
      if (l.tone == ResultsScreen::Tone::kHeading) y += 0.4 * lh;
      bool first = true;  // continuation lines indented
      for (const auto& w : wrap(l.text, x1 - x0 - 2 * pad - 20 * u, false)) {
        if (y > foot) break;  // no room left: the terminal has every line
        text(static_cast<int>(x0 + pad + (first ? 0 : 20 * u)), static_cast<int>(y), w, c);
        y += lh;
        first = false;
      }
    }
    if (!r.keys.empty())
      text(static_cast<int>(0.5 * (x0 + x1)), static_cast<int>(y1 - pad - 0.3 * lh), r.keys, kHudAmber, false,
           0);
    compositeText(rgb);
  }

  void drawHud(const HudState& st) {
    const auto& f = st.frame;
    const double W = camera.width_px, H = camera.height_px, u = H / 540.0;  // u: one HUD unit
    beginOverlay();
    glLineWidth(static_cast<GLfloat>(std::max(1.0, 1.5 * u)));

    const Eigen::Vector3d rpy = f.rpy_rad;
    const double speed = f.v_WB_W.norm(), alt = f.p_WB.z();
    double hdg = 90.0 - rpy.z() * 180.0 / M_PI;  // compass: 0 north (+y), 90 east (+x)
    hdg = std::fmod(std::fmod(hdg, 360.0) + 360.0, 360.0);
    const double cx = W / 2, cy = H / 2;

    // Heading tape, top centre.
    {
      const double y = 22 * u, half = 180 * u, px_per_deg = half / 45.0;
      rect(cx - half, y - 14 * u, cx + half, y + 18 * u, {0, 0, 0}, 0.35);
      colour(kHudGreen);
      for (int d = -50; d <= 50; ++d) {
        const double deg = std::floor(hdg) + d;
        const double x = cx + (deg - hdg) * px_per_deg;
        if (x < cx - half || x > cx + half) continue;
        const int id = (static_cast<int>(deg) % 360 + 360) % 360;
        if (id % 10 == 0) {
          line(x, y + 8 * u, x, y + 18 * u);
          if (id % 30 == 0) {
            static const char* names[] = {"N", "030", "060", "E", "120", "150",
                                          "S", "210", "240", "W", "300", "330"};
            text(static_cast<int>(x), static_cast<int>(y), names[id / 30], kHudGreen, false, 0);
          }
        } else if (id % 5 == 0) {
          line(x, y + 13 * u, x, y + 18 * u);
        }
      }
      colour(kHudAmber);
      line(cx, y + 18 * u, cx, y + 26 * u);
      text(static_cast<int>(cx), static_cast<int>(y + 38 * u), fmt("HDG %03.0f", std::round(hdg)), kHudAmber,
           false, 0);
    }

    // Speed (left) and altitude (right) boxes, Betaflight-like.
    {
      rect(12 * u, cy - 20 * u, 130 * u, cy + 20 * u, {0, 0, 0}, 0.45);
      frameRect(12 * u, cy - 20 * u, 130 * u, cy + 20 * u, kHudGreen, 0.9);
      text(static_cast<int>(20 * u), static_cast<int>(cy), fmt("%5.1f m/s", speed), kHudGreen, true);
      rect(W - 130 * u, cy - 20 * u, W - 12 * u, cy + 20 * u, {0, 0, 0}, 0.45);
      frameRect(W - 130 * u, cy - 20 * u, W - 12 * u, cy + 20 * u, kHudGreen, 0.9);
      text(static_cast<int>(W - 20 * u), static_cast<int>(cy), fmt("%5.1f m", alt), kHudGreen, true, 1);
      text(static_cast<int>(20 * u), static_cast<int>(cy - 32 * u), "SPD", kHudGreen);
      text(static_cast<int>(W - 20 * u), static_cast<int>(cy - 32 * u), "ALT", kHudGreen, false, 1);
      const double vs = std::abs(f.v_WB_W.z()) < 0.05 ? 0.0 : f.v_WB_W.z();  // no "-0.0"
      text(static_cast<int>(W - 20 * u), static_cast<int>(cy + 34 * u), fmt("VS %+.1f", vs), kHudGreen, false,
           1);
      if (f.clearance_m) {
        text(static_cast<int>(20 * u), static_cast<int>(cy + 34 * u), fmt("CLR %.1f m", *f.clearance_m),
             *f.clearance_m < 2.0 ? kHudRed : kHudGreen);
      }
    }

    // Pilot stick vs assisted command, side by side (bottom left): a box each with the roll/pitch dot and a
    // thrust bar; the assist's share is the difference.
    {
      const auto& lim = sc.vehicle.limits;
      const double s = 70 * u, gap = 16 * u, x0 = 14 * u, y1 = H - 14 * u, y0 = y1 - s;
      const auto panel = [&](double x, const vehicle::Command& c, const char* label, const Rgb& rgb) {
        rect(x, y0, x + s, y1, {0, 0, 0}, 0.45);
        frameRect(x, y0, x + s, y1, rgb, 0.9);
        colour(rgb, 0.4);
        line(x + s / 2, y0, x + s / 2, y1);
        line(x, y0 + s / 2, x + s, y0 + s / 2);
        const double rx = std::clamp(c.roll_rad / lim.max_tilt_rad, -1.0, 1.0);
        const double py = std::clamp(c.pitch_rad / lim.max_tilt_rad, -1.0, 1.0);
        dot(x + s / 2 + rx * s / 2, y0 + s / 2 - py * s / 2, 4 * u, rgb);
        const double th = std::clamp(c.thrust_n / lim.max_thrust_n, 0.0, 1.0);
        rect(x + s + 4 * u, y1 - th * s, x + s + 12 * u, y1, rgb, 0.9);
        frameRect(x + s + 4 * u, y0, x + s + 12 * u, y1, rgb, 0.6);
        text(static_cast<int>(x), static_cast<int>(y0 - 10 * u), label, rgb);
      };
      panel(x0, f.pilot, "PILOT", kHudWhite);
      panel(x0 + s + 12 * u + gap, f.total, st.assist_on ? "ASSISTED" : "ASSIST OFF",
            st.assist_on ? kHudCyan : Rgb{150, 150, 150});
    }

    // The assist force: the 3-D arrow at the vehicle is drawn in the scene (drawForce); here its label at
    // the arrow's tip and a fixed readout with the lift, under the clearance.
    if (force_tip) {
      const Eigen::Vector3d F = f.F_capped_B;
      text(static_cast<int>(force_tip->x() + 10 * u), static_cast<int>(force_tip->y()),
           fmt("F %.1f N", F.norm()), kForce);
    }
    if (forceShown(st)) {
      const Eigen::Vector3d F = f.F_capped_B;
      char b[96];
      std::snprintf(b, sizeof b, "ASSIST F %.1f N  %s %.1f  %s %.1f", F.norm(), F.x() >= 0 ? "fwd" : "back",
                    std::abs(F.x()), F.z() >= 0 ? "lift" : "down", std::abs(F.z()));
      text(static_cast<int>(14 * u), static_cast<int>(cy + 56 * u), b, kForce);
    }

    // The corridor's band where the vehicle is (the layer of the direction flown: two-way airways stack the
    // directions): what a pilot must stay in, and whether it is, under the force readout.
    if (!sc.airspace.airways.empty() && f.p_WB.allFinite() && f.v_WB_W.allFinite()) {
      const auto fix = recordings::airspaceFix(sc.airspace, f.p_WB, f.v_WB_W);
      if (fix.airway >= 0) {
        char b[96];
        std::snprintf(b, sizeof b, "CORRIDOR %.1f-%.1f m%s", fix.fix.floor_m, fix.fix.ceiling_m,
                      fix.fix.deviation_m > 0 ? fmt("  OUT %.1f m", fix.fix.deviation_m).c_str() : "");
        text(static_cast<int>(14 * u), static_cast<int>(cy + 78 * u), b,
             fix.fix.deviation_m > 0 ? kHudAmber : kHudCyan);
      }
    }

    // The radar (bottom right), heading up: its range twice the SOI by default (the SOI ring at half the
    // radius; the zoom keys change it), the points the field counts (inside the SOI), the nearest one
    // ringed, traffic and the next gate (on the rim when out of range).
    {
      const double R = 80 * u, rx = W - R - 16 * u, ry = H - R - 16 * u;
      const double range_m = st.radar_range_m > 0 ? st.radar_range_m : 2.0 * sc.field.r_soi_m;
      dot(rx, ry, R, {0, 0, 0});
      colour(kHudGreen, 0.8);
      glBegin(GL_LINE_LOOP);
      for (int k = 0; k < 48; ++k)
        glVertex2d(rx + R * std::cos(2 * M_PI * k / 48), ry + R * std::sin(2 * M_PI * k / 48));
      glEnd();
      const double soi = std::min(R, R * sc.field.r_soi_m / range_m);
      colour(kHudCyan, 0.9);
      glBegin(GL_LINE_LOOP);
      for (int k = 0; k < 36; ++k)
        glVertex2d(rx + soi * std::cos(2 * M_PI * k / 36), ry + soi * std::sin(2 * M_PI * k / 36));
      glEnd();
      const double yaw = rpy.z();
      const auto toRadar = [&](const Eigen::Vector3d& d_W) {  // world offset -> heading-up radar pixels
        const double fwd = std::cos(yaw) * d_W.x() + std::sin(yaw) * d_W.y();
        const double left = -std::sin(yaw) * d_W.x() + std::cos(yaw) * d_W.y();
        return Eigen::Vector2d(rx - left / range_m * R, ry - fwd / range_m * R);
      };
      glPointSize(static_cast<GLfloat>(std::max(2.0, 3.0 * u)));
      colour(kHudRed);
      glBegin(GL_POINTS);
      const Eigen::Matrix3d R_WB = f.rpy_rad.allFinite()
                                       ? (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                                          Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
                                          Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
                                             .toRotationMatrix()
                                       : Eigen::Matrix3d::Identity();
      const Eigen::Vector3d* nearest = nullptr;
      for (const auto& p : st.soi_B) {
        if (!nearest || p.squaredNorm() < nearest->squaredNorm()) nearest = &p;
        const Eigen::Vector2d q = toRadar(R_WB * p);
        if ((q - Eigen::Vector2d(rx, ry)).norm() <= R) glVertex2d(q.x(), q.y());
      }
      glEnd();
      if (nearest) {
        const Eigen::Vector2d q = toRadar(R_WB * *nearest);
        colour(kHudAmber);
        glBegin(GL_LINE_LOOP);
        for (int k = 0; k < 16; ++k)
          glVertex2d(q.x() + 5 * u * std::cos(2 * M_PI * k / 16),
                     q.y() + 5 * u * std::sin(2 * M_PI * k / 16));
        glEnd();
      }
      int traffic_near = 0;
      for (std::size_t k = world.traffic.first; k < world.traffic.first + world.traffic.count; ++k) {
        const Eigen::Vector3d d = poseAt(world, k, f.t_s).p_W - f.p_WB;
        if (d.head<2>().norm() > range_m) continue;
        ++traffic_near;
        const Eigen::Vector2d q = toRadar(d);
        colour({255, 140, 30});
        glBegin(GL_TRIANGLES);
        glVertex2d(q.x(), q.y() - 6 * u);
        glVertex2d(q.x() - 5 * u, q.y() + 4 * u);
        glVertex2d(q.x() + 5 * u, q.y() + 4 * u);
        glEnd();
      }
      std::string gate_line;
      for (const auto& g : sc.airspace.gates) {
        if (g.order != st.next_gate) continue;
        const Eigen::Vector3d d = g.center_W - f.p_WB;
        Eigen::Vector2d q = toRadar(d);
        const Eigen::Vector2d c(rx, ry);
        if ((q - c).norm() > R) q = c + (q - c).normalized() * R;
        dot(q.x(), q.y(), 5 * u, kHudGreen);
        gate_line = "NEXT GATE " + std::to_string(g.order) + " of " +
                    std::to_string(sc.airspace.gates.size()) + fmt("  %.0f m", d.norm());
      }
      if (!gate_line.empty())
        text(static_cast<int>(W - 14 * u), static_cast<int>(ry - R - 44 * u), gate_line, kHudGreen, false, 1);
      // the vehicle at the centre
      colour(kHudWhite);
      glBegin(GL_TRIANGLES);
      glVertex2d(rx, ry - 7 * u);
      glVertex2d(rx - 5 * u, ry + 5 * u);
      glVertex2d(rx + 5 * u, ry + 5 * u);
      glEnd();
      text(static_cast<int>(W - 14 * u), static_cast<int>(ry - R - 26 * u),
           "SOI " + std::to_string(f.n_in_soi) + " pts" +
               (traffic_near ? "  TFC " + std::to_string(traffic_near) : ""),
           kHudCyan, false, 1);
      text(static_cast<int>(W - 14 * u), static_cast<int>(ry - R - 8 * u),
           fmt("radar %.0f m  [-] [+]", range_m), kHudWhite, false, 1);
    }

    // Top-left: time, view, assist, flight mode and haptics.
    double y_left = 16 * u;
    {
      const int x = static_cast<int>(14 * u);
      const double step = 18 * u;
      text(x, static_cast<int>(y_left), fmt("T %.1f s", f.t_s), kHudWhite);
      text(x, static_cast<int>(y_left += step), std::string("VIEW ") + viewName(st.mode), kHudWhite);
      text(x, static_cast<int>(y_left += step), st.assist_on ? "ASSIST ON" : "ASSIST OFF",
           st.assist_on ? kHudCyan : kHudAmber);
      if (!st.flight_mode.empty()) {
        std::string mode = st.flight_mode;
        for (auto& ch : mode) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
        text(x, static_cast<int>(y_left += step), "MODE " + mode + " [M]", kHudWhite);
      }
      if (st.haptics_available)
        text(x, static_cast<int>(y_left += step), st.haptics_on ? "HAPTICS ON" : "HAPTICS OFF", kHudWhite);
    }

    // The task band: under the heading tape and the left column, the window's width less its margins, the
    // task wrapped onto at most three lines, then the labelled clock and the status. Warnings stack under it,
    // so nothing is drawn over the task.
    double y = std::max(y_left + 26 * u, 80 * u);
    {
      const double x0 = 14 * u, x1 = W - 14 * u, lh = lineHeight(false);
      std::vector<std::string> lines;
      if (st.task.text) {
        lines = wrap(*st.task.text, x1 - x0 - 12 * u, false);
        if (lines.size() > 3) {
          lines.resize(3);
          lines.back() += " ...";
        }
      }
      std::string clock;
      if (st.task.time_s) {
        const double t = std::max(0.0, *st.task.time_s);
        char b[64];
        std::snprintf(b, sizeof b, "%s %d:%04.1f", st.task.time_label.c_str(), static_cast<int>(t / 60),
                      std::fmod(t, 60.0));
        clock = b;
      }
      // The status beside the clock when it fits there, else on its own lines under it (at most two).
      const double after = x0 + 6 * u + (clock.empty() ? 0 : textWidth(clock, false) + 24 * u);
      std::vector<std::string> status;
      bool beside = true;
      if (!st.task.status.empty()) {
        status = wrap(st.task.status, x1 - after - 6 * u, false);
        if (status.size() > 1 && !clock.empty()) {
          beside = false;
          status = wrap(st.task.status, x1 - x0 - 12 * u, false);
        }
        if (status.size() > 2) status.resize(2);
      }
      const bool clock_row = !clock.empty() || (!status.empty() && beside);
      const std::size_t n = lines.size() + (clock_row ? 1 : 0) +
                            (beside ? (status.empty() ? 0 : status.size() - 1) : status.size());
      if (n > 0) {
        const double top = y - 0.6 * lh, bottom = top + static_cast<double>(n) * lh + 0.3 * lh;
        rect(x0, top, x1, bottom, {0, 0, 0}, 0.35);
        for (const auto& l : lines) {
          text(static_cast<int>(x0 + 6 * u), static_cast<int>(y), l, kHudWhite);
          y += lh;
        }
        const Rgb sc_rgb = st.task.failing ? kHudAmber : kHudGreen;
        if (clock_row) {
          text(static_cast<int>(x0 + 6 * u), static_cast<int>(y), clock, kHudWhite);
          if (beside && !status.empty())
            text(static_cast<int>(after), static_cast<int>(y), status.front(), sc_rgb);
          y += lh;
        }
        for (std::size_t k = beside ? 1 : 0; k < status.size(); ++k) {
          text(static_cast<int>(beside ? after : x0 + 6 * u), static_cast<int>(y), status[k], sc_rgb);
          y += lh;
        }
        y = bottom + 0.9 * lineHeight(true);
      }
    }

    // Warnings, stacked in their own place under the task band.
    {
      std::vector<std::pair<std::string, Rgb>> w;
      if (st.paused) w.push_back({"PAUSED", kHudWhite});
      if (f.t_s < st.collision_until_s) {
        w.push_back({"COLLISION", kHudRed});
      } else if (f.in_contact) {
        w.push_back({"IN CONTACT", kHudAmber});  // resting on the ground or against a wall
      }
      if (st.in_geofence) w.push_back({"GEOFENCE", kHudRed});
      if (st.in_los) w.push_back({"LOSS OF SEPARATION", kHudRed});
      if (st.sensor_stale || !f.sensor_valid) w.push_back({"SENSOR STALE", kHudAmber});
      if (st.pad_unplugged) w.push_back({"PAD UNPLUGGED - HOLDING HOVER", kHudAmber});
      if (!st.notice.empty() && f.t_s < st.notice_until_s) w.push_back({st.notice, kHudWhite});
      for (const auto& [s, c] : w) {
        text(static_cast<int>(cx), static_cast<int>(y), s, c, true, 0);
        y += lineHeight(true);
      }
    }
    // The instructor's timeline (a played-back session): a bar along the foot between the stick panels and
    // the radar, the events as coloured ticks, the playback's place as a white cursor, the keys above it.
    if (st.timeline && st.timeline->t1_s > st.timeline->t0_s) {
      const auto& tl = *st.timeline;
      const double x0 = 14 * u + 2 * (70 * u + 12 * u) + 30 * u, x1 = W - 2 * 80 * u - 40 * u;
      const double yb = H - 30 * u;
      if (x1 - x0 > 60 * u) {
        rect(x0, yb - 8 * u, x1, yb + 8 * u, {0, 0, 0}, 0.55);
        frameRect(x0, yb - 8 * u, x1, yb + 8 * u, kHudWhite, 0.7);
        const auto at = [&](double t) { return x0 + (x1 - x0) * (t - tl.t0_s) / (tl.t1_s - tl.t0_s); };
        glLineWidth(static_cast<GLfloat>(std::max(1.0, 2.0 * u)));
        for (const auto& mk : tl.marks) {
          using K = HudTimeline::Kind;
          const Rgb c = mk.kind == K::kImpact       ? kHudRed
                        : mk.kind == K::kGate       ? kHudGreen
                        : mk.kind == K::kGateMissed ? kHudAmber
                        : mk.kind == K::kAssist     ? kHudCyan
                        : mk.kind == K::kReset      ? kHudWhite
                                                    : Rgb{150, 150, 255};
          colour(c);
          const double x = at(mk.t_s);
          line(x, yb - 8 * u, x, yb + 8 * u);
        }
        colour(kHudWhite);
        glLineWidth(static_cast<GLfloat>(std::max(1.0, 3.0 * u)));
        const double xn = at(std::clamp(tl.now_s, tl.t0_s, tl.t1_s));
        line(xn, yb - 13 * u, xn, yb + 13 * u);
        glLineWidth(static_cast<GLfloat>(std::max(1.0, 1.5 * u)));
        // The keys above the bar, wrapped upward (the last line nearest it).
        const auto lines = wrap(tl.label, x1 - x0, false);
        double yl =
            yb - 24 * u - (lines.empty() ? 0.0 : static_cast<double>(lines.size() - 1) * lineHeight(false));
        for (const auto& l : lines) {
          text(static_cast<int>(0.5 * (x0 + x1)), static_cast<int>(yl), l, kHudWhite, false, 0);
          yl += lineHeight(false);
        }
      }
    }

    // The horizon and its ladder last, clipped to below the task band and the warnings: the ladder never
    // runs through the text above it.
    {
      const int clear_top = static_cast<int>(std::min(y, 0.5 * H));
      glEnable(GL_SCISSOR_TEST);
      glScissor(0, 0, static_cast<GLsizei>(W), static_cast<GLsizei>(H) - clear_top);
      // Artificial horizon: the horizon line and a pitch ladder, rolled with the vehicle (FlightGear style),
      // centred where the camera draws the horizon (the chase camera looks down a little: above the centre).
      {
        const double hy = std::clamp(horizon_y, 0.25 * H, 0.75 * H);
        const double px_per_rad = camera.fx();  // the horizon where the view would put it (chase: about)
        const double roll = rpy.x(), pitch = rpy.y();
        colour(kHudGreen, 0.9);
        glPushMatrix();
        glTranslated(cx, hy, 0);
        glRotated(roll * 180.0 / M_PI, 0, 0, 1);
        const double off = -pitch * px_per_rad * 0.5;  // +pitch is nose down: the horizon rises
        line(-160 * u, off, -40 * u, off);
        line(40 * u, off, 160 * u, off);
        for (int deg = -30; deg <= 30; deg += 10) {
          if (deg == 0) continue;
          const double ly = off - deg * M_PI / 180.0 * px_per_rad * 0.5;
          if (std::abs(ly) > 0.35 * H) continue;
          line(-60 * u, ly, -25 * u, ly);
          line(25 * u, ly, 60 * u, ly);
        }
        glPopMatrix();
        // The aircraft symbol, fixed.
        colour(kHudAmber);
        line(cx - 30 * u, hy, cx - 10 * u, hy);
        line(cx + 10 * u, hy, cx + 30 * u, hy);
        line(cx - 10 * u, hy, cx, hy + 8 * u);
        line(cx, hy + 8 * u, cx + 10 * u, hy);
      }
      glDisable(GL_SCISSOR_TEST);
    }
    glDisable(GL_BLEND);
    glEnable(GL_DEPTH_TEST);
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
  impl_->startText();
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
  return impl_->font != nullptr;
}

namespace {
// The optical frame looking from eye toward target (x right, y down, z forward); up is world +z.
Eigen::Isometry3d lookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target) {
  const Eigen::Vector3d z = (target - eye).normalized();
  Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ());
  if (x.norm() < 1e-6) x = Eigen::Vector3d::UnitY().cross(z);
  x.normalize();
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear().col(0) = x;
  X.linear().col(1) = y;
  X.linear().col(2) = z;
  X.translation() = eye;
  return X;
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
      Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
      const Eigen::Vector3d y = -h, z(0, 0, -1);
      X.linear().col(0) = y.cross(z);
      X.linear().col(1) = y;
      X.linear().col(2) = z;
      X.translation() = p + Eigen::Vector3d(0, 0, 40.0);
      return X;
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
  m.texts.clear();
  // The horizon: a level point far along the heading, at the eye's height.
  const Eigen::Vector3d ahead(std::cos(f.rpy_rad.z()), std::sin(f.rpy_rad.z()), 0.0);
  const auto hz = project(X_WC, X_WC.translation() + 1e4 * ahead);
  m.horizon_y = hz && st.mode != ViewMode::kTopDown ? hz->y() : 0.5 * m.camera.height_px;
  m.force_tip.reset();
  m.renderer.renderColour(scene, X_WC, rgb, [&] {
    m.drawAirspace(st);
    if (st.mode != ViewMode::kFirstPerson && st.draw_vehicle) m.drawVehicle(f.p_WB, q);
    if (m.hud) {
      if (const auto tip = m.drawForce(st, q)) m.force_tip = project(X_WC, *tip);
      m.drawHud(st);
    }
  });
  if (m.hud) m.compositeText(rgb);
}

}  // namespace pav::trainer
