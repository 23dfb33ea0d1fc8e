// GL drawing for what a person's view puts over the rendered scene (Renderer::renderColour's overlay): shapes
// in the world (the airspace, the vehicle's model, the assist's arrow) and the HUD's shapes in pixels. Valid
// only inside that overlay, with the renderer's context current; the renderer restores its own state after
// it. Immediate mode, drawn in the order called. No GL in this header.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <vector>

namespace pav::trainer::gl {

using Rgb = std::array<std::uint8_t, 3>;

/// The colour of what is drawn next; alpha in [0, 1] (clamped).
void colour(const Rgb& c, double alpha = 1.0);
void lineWidth(double px);
void pointSize(double px);
/// Blending (source alpha over what is there), back-face culling and the depth test, on or off.
void blend(bool on);
void cullFaces(bool on);
void depthTest(bool on);

/// From here on pixel coordinates over the image (x right, y down), blended, no depth test, no culling.
void beginPixels(int width_px, int height_px);
/// Nothing is drawn above image row top_px (until clipOff): what is drawn next stays under the text there.
void clipAbove(int width_px, int height_px, int top_px);
void clipOff();

/// The model transform: kept, then X applied (a body's frame); popTransform restores the kept one.
void pushTransform(const Eigen::Isometry3d& X);
/// The same for the pixel plane: moved to (x, y), then turned by angle_deg about the view axis.
void pushTransform(double x, double y, double angle_deg);
void popTransform();

enum class Shape { kLines, kLineLoop, kTriangles, kTriangleFan, kQuads, kPoints };  // GL_LINES, ...
/// One primitive of the shape through the vertices, in order: in the world (metres), in pixels.
void draw(Shape shape, const std::vector<Eigen::Vector3d>& vertices);
void drawPixels(Shape shape, const std::vector<Eigen::Vector2d>& vertices);

// ---- in pixels
/// A filled rectangle, and its outline.
void rect(double x0, double y0, double x1, double y1, const Rgb& c, double alpha);
void frameRect(double x0, double y0, double x1, double y1, const Rgb& c, double alpha);
/// A line in the current colour.
void line(double x0, double y0, double x1, double y1);
/// A filled disc of radius r (12 segments).
void dot(double x, double y, double r, const Rgb& c);
/// A circle's outline of `segments` in the current colour.
void ring(double x, double y, double r, int segments);

// ---- in the world
/// An axis-aligned box about c with half-extents h, its faces rgb shaded by their axis (x 0.8, y 0.7, z 1.0).
void shadedBox(const Eigen::Vector3d& c, const Eigen::Vector3d& h, const Rgb& rgb);
/// A flat disc in the x-y plane about c (a rotor), `segments` round, in the current colour.
void disc(const Eigen::Vector3d& c, double r, int segments);

}  // namespace pav::trainer::gl
