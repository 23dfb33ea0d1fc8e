#include "trainer/render/gl/overlay.hpp"

#include <GL/gl.h>

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace pav::trainer::gl {
namespace {

// GL's primitive for each Shape, in the enum's order.
GLenum mode(Shape s) {
  static constexpr GLenum kModes[] = {GL_LINES,        GL_LINE_LOOP, GL_TRIANGLES,
                                      GL_TRIANGLE_FAN, GL_QUADS,     GL_POINTS};
  return kModes[static_cast<std::size_t>(s)];
}

void enable(GLenum cap, bool on) {
  if (on) {
    glEnable(cap);
  } else {
    glDisable(cap);
  }
}

void corners(Shape s, double x0, double y0, double x1, double y1) {
  glBegin(mode(s));
  glVertex2d(x0, y0);
  glVertex2d(x1, y0);
  glVertex2d(x1, y1);
  glVertex2d(x0, y1);
  glEnd();
}

}  // namespace

void colour(const Rgb& c, double a) {
  glColor4ub(c[0], c[1], c[2], static_cast<GLubyte>(std::clamp(a, 0.0, 1.0) * 255));
}

void lineWidth(double px) {
  glLineWidth(static_cast<GLfloat>(px));
}

void pointSize(double px) {
  glPointSize(static_cast<GLfloat>(px));
}

void blend(bool on) {
  enable(GL_BLEND, on);
  if (on) glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
}

void cullFaces(bool on) {
  enable(GL_CULL_FACE, on);
}

void depthTest(bool on) {
  enable(GL_DEPTH_TEST, on);
}

void beginPixels(int width_px, int height_px) {
  glMatrixMode(GL_PROJECTION);
  glLoadIdentity();
  glOrtho(0, width_px, height_px, 0, -1, 1);
  glMatrixMode(GL_MODELVIEW);
  glLoadIdentity();
  depthTest(false);
  cullFaces(false);
  blend(true);
}

void clipAbove(int width_px, int height_px, int top_px) {
  glEnable(GL_SCISSOR_TEST);
  glScissor(0, 0, static_cast<GLsizei>(width_px), static_cast<GLsizei>(height_px) - top_px);
}

void clipOff() {
  glDisable(GL_SCISSOR_TEST);
}

void pushTransform(const Eigen::Isometry3d& X) {
  glMatrixMode(GL_MODELVIEW);
  glPushMatrix();
  glMultMatrixd(X.matrix().data());
}

void pushTransform(double x, double y, double angle_deg) {
  glPushMatrix();
  glTranslated(x, y, 0);
  glRotated(angle_deg, 0, 0, 1);
}

void popTransform() {
  glPopMatrix();
}

void draw(Shape shape, const std::vector<Eigen::Vector3d>& vertices) {
  glBegin(mode(shape));
  for (const auto& p : vertices) glVertex3d(p.x(), p.y(), p.z());
  glEnd();
}

void drawPixels(Shape shape, const std::vector<Eigen::Vector2d>& vertices) {
  glBegin(mode(shape));
  for (const auto& p : vertices) glVertex2d(p.x(), p.y());
  glEnd();
}

void rect(double x0, double y0, double x1, double y1, const Rgb& c, double a) {
  colour(c, a);
  corners(Shape::kQuads, x0, y0, x1, y1);
}

void frameRect(double x0, double y0, double x1, double y1, const Rgb& c, double a) {
  colour(c, a);
  corners(Shape::kLineLoop, x0, y0, x1, y1);
}

void line(double x0, double y0, double x1, double y1) {
  glBegin(GL_LINES);
  glVertex2d(x0, y0);
  glVertex2d(x1, y1);
  glEnd();
}

void dot(double x, double y, double r, const Rgb& c) {
  colour(c);
  glBegin(GL_TRIANGLE_FAN);
  glVertex2d(x, y);
  for (int k = 0; k <= 12; ++k)
    glVertex2d(x + r * std::cos(2 * M_PI * k / 12), y + r * std::sin(2 * M_PI * k / 12));
  glEnd();
}

void ring(double x, double y, double r, int segments) {
  glBegin(GL_LINE_LOOP);
  for (int k = 0; k < segments; ++k)
    glVertex2d(x + r * std::cos(2 * M_PI * k / segments), y + r * std::sin(2 * M_PI * k / segments));
  glEnd();
}

void shadedBox(const Eigen::Vector3d& c, const Eigen::Vector3d& h, const Rgb& rgb) {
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

void disc(const Eigen::Vector3d& c, double r, int segments) {
  glBegin(GL_TRIANGLE_FAN);
  glVertex3d(c.x(), c.y(), c.z());
  for (int k = 0; k <= segments; ++k) {
    const double b = 2 * M_PI * k / segments;
    glVertex3d(c.x() + r * std::cos(b), c.y() + r * std::sin(b), c.z());
  }
  glEnd();
}

}  // namespace pav::trainer::gl
