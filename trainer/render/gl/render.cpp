#include "trainer/render/gl/render.hpp"

#include <GL/gl.h>
#include <GL/osmesa.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "core/random.hpp"
#include "recordings/scenario/polygon.hpp"

namespace pav::trainer {
namespace {

constexpr int kTextureSize = 1024;

// Multi-octave value noise: fine grain for block matching up close, coarse blobs that survive mipmapping far
// away. Wraps at the edges so the tiling is seamless.
std::vector<std::uint8_t> noiseTexture(std::uint64_t seed) {
  const int n = kTextureSize;
  std::vector<double> acc(static_cast<std::size_t>(n * n), 0.0);
  core::Rng rng(seed);
  const int cells[] = {1, 4, 16, 64};
  const double amps[] = {0.35, 0.3, 0.2, 0.15};
  for (int o = 0; o < 4; ++o) {
    const int c = cells[o], g = n / c;
    std::vector<double> lattice(static_cast<std::size_t>(g * g));
    for (auto& v : lattice) v = rng.uniform(-1.0, 1.0);
    for (int y = 0; y < n; ++y) {
      for (int x = 0; x < n; ++x) {
        const double fx = static_cast<double>(x) / c, fy = static_cast<double>(y) / c;
        const int x0 = static_cast<int>(fx), y0 = static_cast<int>(fy);
        const double ax = fx - x0, ay = fy - y0;
        const auto at = [&](int i, int j) {
          return lattice[static_cast<std::size_t>((j % g) * g + (i % g))];
        };
        const double v = (1 - ay) * ((1 - ax) * at(x0, y0) + ax * at(x0 + 1, y0)) +
                         ay * ((1 - ax) * at(x0, y0 + 1) + ax * at(x0 + 1, y0 + 1));
        acc[static_cast<std::size_t>(y * n + x)] += amps[o] * v;
      }
    }
  }
  std::vector<std::uint8_t> tex(acc.size());
  for (std::size_t i = 0; i < acc.size(); ++i) {
    tex[i] = static_cast<std::uint8_t>(std::clamp(std::lround(128.0 + 110.0 * acc[i]), 0L, 255L));
  }
  return tex;
}

// A facade: the noise (stereo needs texture at every scale) with a grid of darker windows, kFacadeColumns by
// kFacadeFloors per repeat, so a building reads as one and the window edges give block matching strong
// vertical and horizontal gradients. Wraps like the noise.
constexpr int kFacadeColumns = 4, kFacadeFloors = 4;

std::vector<std::uint8_t> facadeTexture(std::uint64_t seed) {
  std::vector<std::uint8_t> tex = noiseTexture(seed ^ 0xfacadeu);
  const int n = kTextureSize, cw = n / kFacadeColumns, fh = n / kFacadeFloors;
  for (int y = 0; y < n; ++y) {
    for (int x = 0; x < n; ++x) {
      // A window: the middle 55 % of a column's width, from 25 % to 85 % of a floor's height.
      const int ix = x % cw, iy = y % fh;
      const bool window = ix > cw * 0.225 && ix < cw * 0.775 && iy > fh * 0.25 && iy < fh * 0.85;
      auto& t = tex[static_cast<std::size_t>(y * n + x)];
      t = window ? static_cast<std::uint8_t>(40 + t / 4) : static_cast<std::uint8_t>(std::min(255, 60 + t));
    }
  }
  return tex;
}

// Mip levels by 2x2 box filter, built here so the result does not depend on the driver's generator.
void uploadMipmapped(const std::vector<std::uint8_t>& base) {
  std::vector<std::uint8_t> level = base;
  int size = kTextureSize;
  for (int lvl = 0;; ++lvl) {
    glTexImage2D(GL_TEXTURE_2D, lvl, GL_LUMINANCE8, size, size, 0, GL_LUMINANCE, GL_UNSIGNED_BYTE,
                 level.data());
    if (size == 1) break;
    const int half = size / 2;
    std::vector<std::uint8_t> next(static_cast<std::size_t>(half * half));
    for (int y = 0; y < half; ++y) {
      for (int x = 0; x < half; ++x) {
        const auto px = [&](int i, int j) {
          return static_cast<int>(level[static_cast<std::size_t>(j * size + i)]);
        };
        next[static_cast<std::size_t>(y * half + x)] = static_cast<std::uint8_t>(
            (px(2 * x, 2 * y) + px(2 * x + 1, 2 * y) + px(2 * x, 2 * y + 1) + px(2 * x + 1, 2 * y + 1) + 2) /
            4);
      }
    }
    level = std::move(next);
    size = half;
  }
}

// A fixed per-face shade (sun from the upper front left): edges between faces stay visible on plain boxes.
double faceShade(const Eigen::Vector3d& n_W) {
  const Eigen::Vector3d sun = Eigen::Vector3d(-0.4, 0.5, 0.77).normalized();
  return 0.6 + 0.4 * std::max(0.0, n_W.dot(sun));
}

std::uint8_t toByte(double v) {
  return static_cast<std::uint8_t>(std::clamp(std::lround(255.0 * v), 0L, 255L));
}

// The object-id pass draws a label as a colour: low byte in red, high byte in green (exact: no texture, no
// lighting, no dithering, no blending).
void labelColour(std::uint16_t label) {
  glColor4ub(static_cast<GLubyte>(label & 0xFF), static_cast<GLubyte>(label >> 8), 0, 255);
}

// With labels, one flat colour (set by the caller) and no texture coordinates; the vertices are the same in
// both passes, so each pixel shows the same face in both.
// textures: the noise and the facade (a facade box's walls get the facade, pinned to the world's height so
// floors start at the ground); none in the label pass.
void faceColour(const RenderBox& b, const Eigen::Vector3d& n, bool labels, bool colour) {
  if (!labels && colour) {
    const double shade = faceShade(n);
    glColor4ub(toByte(b.rgb[0] / 255.0 * shade), toByte(b.rgb[1] / 255.0 * shade),
               toByte(b.rgb[2] / 255.0 * shade), 255);
  } else if (!labels) {
    const std::uint8_t grey = toByte(b.albedo * faceShade(n));
    glColor4ub(grey, grey, grey, 255);
  }
}

// A building over a footprint polygon: a quad per wall (the facade texture along the wall, pinned to the
// world's height), the roof and floor as the footprint's triangles (the noise texture, in x-y).
void drawPrism(const RenderBox& b, double tile_m, bool labels, const GLuint* textures, double facade_tile_m,
               bool colour) {
  const auto& f = *b.footprint;
  const double z0 = b.center_W.z() - 0.5 * b.size_m.z(), z1 = b.center_W.z() + 0.5 * b.size_m.z();
  const bool wall = !labels && b.textured && textures;
  if (wall) glBindTexture(GL_TEXTURE_2D, textures[1]);
  double along = 0.0;  // the facade runs on around the building
  for (std::size_t i = 0; i < f.size(); ++i) {
    const Eigen::Vector2d a = f[i], c = f[(i + 1) % f.size()];
    const Eigen::Vector2d e = c - a;
    const double len = e.norm();
    faceColour(b, Eigen::Vector3d(e.y(), -e.x(), 0.0) / std::max(len, 1e-12), labels, colour);
    glBegin(GL_QUADS);  // counter-clockwise seen from outside (the right of a counter-clockwise edge)
    const std::array<std::array<double, 3>, 4> corners{
        {{a.x(), a.y(), z0}, {c.x(), c.y(), z0}, {c.x(), c.y(), z1}, {a.x(), a.y(), z1}}};
    const double us[4] = {along, along + len, along + len, along};
    for (int k = 0; k < 4; ++k) {
      if (wall) glTexCoord2d(us[k] / facade_tile_m + b.texture_offset.x(), corners[k][2] / facade_tile_m);
      glVertex3d(corners[k][0], corners[k][1], corners[k][2]);
    }
    glEnd();
    along += len;
  }
  if (!labels && textures && b.textured) glBindTexture(GL_TEXTURE_2D, textures[0]);
  const auto triangles = recordings::triangulate(f);
  for (int side = 0; side < 2; ++side) {
    const double z = side == 0 ? z1 : z0;
    faceColour(b, Eigen::Vector3d(0.0, 0.0, side == 0 ? 1.0 : -1.0), labels, colour);
    glBegin(GL_TRIANGLES);
    for (const auto& t : triangles) {
      const int order[2][3] = {{t[0], t[1], t[2]}, {t[0], t[2], t[1]}};  // up: as given; down: reversed
      for (const int k : order[side]) {
        const Eigen::Vector2d q = f[static_cast<std::size_t>(k)];
        if (!labels) {
          glTexCoord2d((q.x() - b.texture_origin_W.x()) / tile_m + b.texture_offset.x(),
                       (q.y() - b.texture_origin_W.y()) / tile_m + b.texture_offset.y());
        }
        glVertex3d(q.x(), q.y(), z);
      }
    }
    glEnd();
  }
}

void drawBox(const RenderBox& b, double tile_m, bool labels, const GLuint* textures = nullptr,
             double facade_tile_m = 12.0, bool colour = false) {
  if (b.footprint) {
    drawPrism(b, tile_m, labels, textures, facade_tile_m, colour);
    return;
  }
  const Eigen::Vector3d h = 0.5 * b.size_m;
  for (int axis = 0; axis < 3; ++axis) {
    const int ua = (axis + 1) % 3, va = (axis + 2) % 3;
    const bool wall = !labels && b.facade && b.textured && textures && axis < 2;
    if (!labels && textures && b.textured) glBindTexture(GL_TEXTURE_2D, textures[wall ? 1 : 0]);
    for (int side = -1; side <= 1; side += 2) {
      Eigen::Vector3d n = Eigen::Vector3d::Zero();
      n[axis] = side;
      faceColour(b, n, labels, colour);
      glBegin(GL_QUADS);
      // Counter-clockwise seen from outside (e_ua x e_va = e_axis), so back faces are culled.
      const double us[4] = {-1, 1, 1, -1}, vs[4] = {-1.0 * side, -1.0 * side, 1.0 * side, 1.0 * side};
      for (int k = 0; k < 4; ++k) {
        Eigen::Vector3d p = b.center_W;
        p[axis] += side * h[axis];
        p[ua] += us[k] * h[ua];
        p[va] += vs[k] * h[va];
        if (wall) {
          const int across = axis == 0 ? 1 : 0;
          glTexCoord2d((p[across] - b.texture_origin_W[across]) / facade_tile_m + b.texture_offset.x(),
                       p.z() / facade_tile_m);
        } else if (!labels) {
          const Eigen::Vector3d local = p - b.texture_origin_W;
          glTexCoord2d(local[ua] / tile_m + b.texture_offset.x(), local[va] / tile_m + b.texture_offset.y());
        }
        glVertex3d(p.x(), p.y(), p.z());
      }
      glEnd();
    }
  }
}

// A square of side 2 far centred under the camera, texture pinned to the world.
void drawGround(const Eigen::Vector3d& eye_W, double far_m, double tile_m, bool labels) {
  const double cxw = std::round(eye_W.x()), cyw = std::round(eye_W.y());
  glBegin(GL_QUADS);
  const double xs[4] = {-far_m, far_m, far_m, -far_m}, ys[4] = {-far_m, -far_m, far_m, far_m};
  for (int k = 0; k < 4; ++k) {
    const double x = cxw + xs[k], y = cyw + ys[k];
    if (!labels) glTexCoord2d(x / tile_m + 0.37, y / tile_m + 0.61);
    glVertex3d(x, y, 0.0);
  }
  glEnd();
}

}  // namespace

Eigen::Isometry3d opticalFrame(const Eigen::Vector3d& x_W, const Eigen::Vector3d& y_W,
                               const Eigen::Vector3d& z_W, const Eigen::Vector3d& origin_W) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear().col(0) = x_W;
  X.linear().col(1) = y_W;
  X.linear().col(2) = z_W;
  X.translation() = origin_W;
  return X;
}

struct Renderer::Impl {
  OSMesaContext ctx = nullptr;
  std::vector<std::uint8_t> rgba;   // OSMesa's colour buffer, bottom row first
  std::vector<float> depth_window;  // glReadPixels' depth, bottom row first
  GLuint texture = 0;
  GLuint facade = 0;  // made on the first scene with a facade box
};

Renderer::Renderer(const avoidance::PinholeCamera& camera, const RenderOptions& options)
    : camera_(camera), options_(options), impl_(std::make_unique<Impl>()) {
  if (camera.width_px < 16 || camera.height_px < 16 || camera.width_px > 8192 || camera.height_px > 8192) {
    throw std::invalid_argument("camera size " + std::to_string(camera.width_px) + "x" +
                                std::to_string(camera.height_px) + ": must be in [16, 8192] pixels");
  }
  auto& m = *impl_;
  m.ctx = OSMesaCreateContextExt(OSMESA_RGBA, 24, 0, 0, nullptr);
  if (!m.ctx) throw std::runtime_error("OSMesa: cannot create a context");
  const auto w = static_cast<std::size_t>(camera.width_px), h = static_cast<std::size_t>(camera.height_px);
  m.rgba.assign(w * h * 4, 0);
  m.depth_window.assign(w * h, 1.0f);
  if (!OSMesaMakeCurrent(m.ctx, m.rgba.data(), GL_UNSIGNED_BYTE, camera.width_px, camera.height_px)) {
    OSMesaDestroyContext(m.ctx);
    throw std::runtime_error("OSMesa: cannot make the context current");
  }
  glGenTextures(1, &m.texture);
  glBindTexture(GL_TEXTURE_2D, m.texture);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_REPEAT);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_REPEAT);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTexEnvi(GL_TEXTURE_ENV, GL_TEXTURE_ENV_MODE, GL_MODULATE);  // grey * shade
  uploadMipmapped(noiseTexture(options.texture_seed));
  glDisable(GL_DITHER);
  glDisable(GL_LIGHTING);
  glDisable(GL_BLEND);
  glShadeModel(GL_FLAT);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glEnable(GL_CULL_FACE);  // boxes are closed and the ground is seen from above: no back face is ever visible
  glCullFace(GL_BACK);
  glFrontFace(GL_CCW);
  glViewport(0, 0, camera.width_px, camera.height_px);
}

Renderer::~Renderer() {
  if (impl_->ctx) OSMesaDestroyContext(impl_->ctx);
}

void Renderer::drawScene(const RenderScene& scene, const Eigen::Isometry3d& X_WC, bool colour) {
  auto& m = *impl_;
  const int w = camera_.width_px, h = camera_.height_px;
  OSMesaMakeCurrent(m.ctx, m.rgba.data(), GL_UNSIGNED_BYTE, w, h);
  const double n = options_.near_m, f = options_.far_m, fx = camera_.fx();

  // Projection: the pinhole's frustum, pixel centres where OpenCV puts them (cx = (w - 1) / 2).
  glMatrixMode(GL_PROJECTION);
  glLoadIdentity();
  const double l = -n * (camera_.cx() + 0.5) / fx, r = n * (w - camera_.cx() - 0.5) / fx;
  const double t = n * (camera_.cy() + 0.5) / fx, b = -n * (h - camera_.cy() - 0.5) / fx;
  glFrustum(l, r, b, t, n, f);
  // View: GL's eye frame E (x right, y up, z back) is C turned half a turn about x_C.
  Eigen::Isometry3d X_WE = X_WC;
  X_WE.linear() = X_WC.linear() * Eigen::Vector3d(1, -1, -1).asDiagonal();
  const Eigen::Matrix4d view = X_WE.inverse().matrix();
  glMatrixMode(GL_MODELVIEW);
  glLoadMatrixd(view.data());

  if (colour) {
    glClearColor(scene.sky_rgb[0] / 255.0f, scene.sky_rgb[1] / 255.0f, scene.sky_rgb[2] / 255.0f, 1.0f);
  } else {
    const double sky = scene.sky_grey;
    glClearColor(static_cast<GLclampf>(sky), static_cast<GLclampf>(sky), static_cast<GLclampf>(sky), 1.0f);
  }
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);

  const double tile = options_.texture_tile_m;
  const bool facades =
      std::any_of(scene.boxes.begin(), scene.boxes.end(), [](const auto& x) { return x.facade; });
  if (facades && m.facade == 0) {
    glGenTextures(1, &m.facade);
    glBindTexture(GL_TEXTURE_2D, m.facade);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_REPEAT);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_REPEAT);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    uploadMipmapped(facadeTexture(options_.texture_seed));
  }
  const GLuint textures[2] = {m.texture, m.facade};
  for (const auto& box : scene.boxes) {
    if (box.textured)
      glEnable(GL_TEXTURE_2D);
    else
      glDisable(GL_TEXTURE_2D);
    drawBox(box, tile, false, facades ? textures : nullptr, 12.0, colour);
  }
  if (facades) glBindTexture(GL_TEXTURE_2D, m.texture);
  if (scene.ground != GroundStyle::kNone) {
    if (scene.ground == GroundStyle::kTextured)
      glEnable(GL_TEXTURE_2D);
    else
      glDisable(GL_TEXTURE_2D);
    if (colour) {
      glColor4ub(scene.ground_rgb[0], scene.ground_rgb[1], scene.ground_rgb[2], 255);
    } else {
      const std::uint8_t g = toByte(0.55);
      glColor4ub(g, g, g, 255);
    }
    drawGround(X_WC.translation(), f, tile, false);
  }
}

void Renderer::renderColour(const RenderScene& scene, const Eigen::Isometry3d& X_WC,
                            std::vector<std::uint8_t>& rgb, const std::function<void()>& overlay) {
  drawScene(scene, X_WC, true);
  glDisable(GL_TEXTURE_2D);
  if (overlay) {
    glPushAttrib(GL_ALL_ATTRIB_BITS);
    glMatrixMode(GL_PROJECTION);
    glPushMatrix();
    glMatrixMode(GL_MODELVIEW);
    glPushMatrix();
    overlay();
    glMatrixMode(GL_PROJECTION);
    glPopMatrix();
    glMatrixMode(GL_MODELVIEW);
    glPopMatrix();
    glPopAttrib();
  }
  glFinish();
  const auto W = static_cast<std::size_t>(camera_.width_px), H = static_cast<std::size_t>(camera_.height_px);
  rgb.resize(W * H * 3);
  for (std::size_t y = 0; y < H; ++y) {
    const std::uint8_t* src = impl_->rgba.data() + 4 * W * (H - 1 - y);
    std::uint8_t* dst = rgb.data() + 3 * W * y;
    for (std::size_t x = 0; x < W; ++x) {
      dst[3 * x] = src[4 * x];
      dst[3 * x + 1] = src[4 * x + 1];
      dst[3 * x + 2] = src[4 * x + 2];
    }
  }
}

void Renderer::render(const RenderScene& scene, const Eigen::Isometry3d& X_WC, EyeImage& out, bool with_depth,
                      bool with_labels) {
  auto& m = *impl_;
  const int w = camera_.width_px, h = camera_.height_px;
  const double n = options_.near_m, f = options_.far_m;
  const double tile = options_.texture_tile_m;
  drawScene(scene, X_WC, false);
  glFinish();

  const auto W = static_cast<std::size_t>(w), H = static_cast<std::size_t>(h);
  out.width = w;
  out.height = h;
  out.grey.resize(W * H);
  // OSMesa's buffer is bottom row first; ours top row first.
  for (std::size_t y = 0; y < H; ++y) {
    const std::uint8_t* src = m.rgba.data() + 4 * W * (H - 1 - y);
    std::uint8_t* grey = out.grey.data() + W * y;
    for (std::size_t x = 0; x < W; ++x) grey[x] = src[4 * x];  // grey: R = G = B
  }
  if (with_depth) {
    glReadPixels(0, 0, w, h, GL_DEPTH_COMPONENT, GL_FLOAT, m.depth_window.data());
    out.depth_m.resize(W * H);
    const double a = (f + n), c = (f - n), e = 2.0 * f * n;
    for (std::size_t y = 0; y < H; ++y) {
      const float* src = m.depth_window.data() + W * (H - 1 - y);
      float* dst = out.depth_m.data() + W * y;
      for (std::size_t x = 0; x < W; ++x) {
        const double d = src[x];
        // Window depth back to eye distance: z_ndc = 2 d - 1, z = 2 f n / ((f + n) - z_ndc (f - n)).
        dst[x] = d >= 1.0 ? std::numeric_limits<float>::infinity()
                          : static_cast<float>(e / (a - (2.0 * d - 1.0) * c));
      }
    }
  }
  if (with_labels) {
    // The object-id pass: the same boxes in the same order with the same depth test, so the nearest face wins
    // each pixel as it did above (ties too: the first drawn), drawn in its label's colour.
    glDisable(GL_TEXTURE_2D);
    glClearColor(0.0f, 0.0f, 0.0f, 1.0f);  // kSkyLabel
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    for (const auto& box : scene.boxes) {
      labelColour(box.label);
      drawBox(box, tile, true);
    }
    if (scene.ground != GroundStyle::kNone) {
      labelColour(kGroundLabel);
      drawGround(X_WC.translation(), f, tile, true);
    }
    glFinish();
    out.labels.resize(W * H);
    for (std::size_t y = 0; y < H; ++y) {
      const std::uint8_t* src = m.rgba.data() + 4 * W * (H - 1 - y);
      std::uint16_t* lab = out.labels.data() + W * y;
      for (std::size_t x = 0; x < W; ++x) {
        lab[x] = static_cast<std::uint16_t>(src[4 * x] | (src[4 * x + 1] << 8));
      }
    }
  }
}

}  // namespace pav::trainer
