#include "trainer/safety/encounters.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <string>

#include "core/random.hpp"
#include "core/units.hpp"

namespace pav::safety {
namespace {

using core::degToRad;
using core::kPi;
using recordings::ObstacleSpec;
// The points' spacing on the faces of the static obstacles: a world-fixed lattice of the paper cube's density
// (500 points for its 24 m^2, about 21 per m^2: 0.218 m), of the faces that face the vehicle within its
// range (trainer/world/city.hpp, the city's points sensor). A lattice, not random points: the nearest point
// to any spot of a face is then at most half a cell's diagonal (0.154 m), less than the hull (0.165 m), so
// the hull cannot touch a face between points; random points at that density leave a hull-sized hole in one
// disc in six, and a fixed count on a large building (the former cap of 6000) holes wider than the hull.
constexpr double kFaceSpacing_m = 0.218;

// A static box standing on the ground: one of the scenario's buildings, its faces sampled on the lattice.
void building(recordings::Scenario& sc, int id, const Eigen::Vector3d& center, const Eigen::Vector3d& size) {
  recordings::BuildingSpec b;
  b.id = id;
  b.center_W = center.head<2>();
  b.size_m = size.head<2>();
  b.base_m = center.z() - 0.5 * size.z();
  b.top_m = center.z() + 0.5 * size.z();
  sc.city.buildings.push_back(b);
}

// A moving box: the scenario's obstacle, its surface sampled at the same density (at least 100 points).
ObstacleSpec box(int id, const Eigen::Vector3d& center, const Eigen::Vector3d& size) {
  ObstacleSpec o;
  o.id = id;
  o.center_W = center;
  o.size_m = size;
  o.sampling = ObstacleSpec::Sampling::kSurface;
  const double area = 2.0 * (size.x() * size.y() + size.y() * size.z() + size.x() * size.z());
  o.n_points = std::max(100, static_cast<int>(std::lround(area / (kFaceSpacing_m * kFaceSpacing_m))));
  return o;
}

// The paper's cube: 500 points in its volume.
ObstacleSpec paperCube(int id, const Eigen::Vector3d& center, double side) {
  ObstacleSpec o;
  o.id = id;
  o.center_W = center;
  o.size_m = Eigen::Vector3d::Constant(side);
  o.sampling = ObstacleSpec::Sampling::kVolume;
  o.n_points = 500;
  return o;
}

using Footprint = std::vector<Eigen::Vector2d>;

Eigen::Vector2d rotated(const Eigen::Vector2d& v, double psi) {
  return {std::cos(psi) * v.x() - std::sin(psi) * v.y(), std::sin(psi) * v.x() + std::cos(psi) * v.y()};
}

// A rectangle of length x width, its length along the heading psi.
Footprint rectangle(const Eigen::Vector2d& center, double length, double width, double psi) {
  Footprint f;
  for (const auto& [a, b] : {std::pair{1.0, 1.0}, {-1.0, 1.0}, {-1.0, -1.0}, {1.0, -1.0}})
    f.push_back(center + rotated({0.5 * a * length, 0.5 * b * width}, psi));
  return f;
}

// A random polygon about center: n vertices at sorted random angles, at radius R (convex: on a circle) or
// at radii in [0.35 R, R] (star-shaped, concave in general). Both are simple: the angles increase.
Footprint randomPolygon(core::Rng& rng, const Eigen::Vector2d& center, double R, bool convex) {
  const int n = 5 + static_cast<int>(rng.uniform() * 6.0);  // 5-10
  std::vector<double> angle(static_cast<std::size_t>(n));
  const double phase = rng.uniform(0.0, 2.0 * kPi);
  for (int k = 0; k < n; ++k)  // jittered within its own sector: sorted, never closer than a tenth of one
    angle[static_cast<std::size_t>(k)] = phase + 2.0 * kPi * (k + rng.uniform(0.05, 0.95)) / n;
  Footprint f;
  for (const double a : angle) {
    const double r = convex ? R : rng.uniform(0.35, 1.0) * R;
    f.push_back(center + r * Eigen::Vector2d(std::cos(a), std::sin(a)));
  }
  return f;
}

// A chevron (L at 90 deg, V below it): two arms of length L and thickness w from an apex, opening by
// `opening` about the heading psi (the arms run from the apex toward psi +- opening / 2; the inner corner
// looks along psi).
Footprint chevron(const Eigen::Vector2d& apex, double L, double w, double opening, double psi) {
  const double h = 0.5 * opening;
  const Eigen::Vector2d d1 = rotated({std::cos(h), std::sin(h)}, psi),
                        d2 = rotated({std::cos(h), -std::sin(h)}, psi);
  // The outer faces meet at apex; the inner faces, w inside them, at w / sin(h) along the bisector, and run
  // L - w / tan(h) to the arms' square ends.
  const Eigen::Vector2d inner = apex + (w / std::sin(h)) * rotated({1.0, 0.0}, psi);
  const double li = L - w / std::tan(h);
  return {apex, apex + L * d2, inner + li * d2, inner, inner + li * d1, apex + L * d1};
}

// A static prism over a footprint, from base to top.
void prism(recordings::Scenario& sc, int id, const Footprint& f, double base, double top) {
  recordings::BuildingSpec b;
  b.id = id;
  b.footprint_W = f;
  Eigen::Vector2d lo = f.front(), hi = lo;
  for (const auto& q : f) lo = lo.cwiseMin(q), hi = hi.cwiseMax(q);
  b.center_W = 0.5 * (lo + hi);
  b.size_m = hi - lo;
  b.base_m = base;
  b.top_m = top;
  sc.city.buildings.push_back(b);
}

// Turns a random-geometry encounter, built along +x from the origin, to the heading psi about the start.
void turn(recordings::Scenario& sc, Eigen::Vector3d& start, Eigen::Vector3d& target, double psi) {
  const Eigen::Vector2d o = start.head<2>();
  const auto at = [&](const Eigen::Vector2d& q) -> Eigen::Vector2d { return o + rotated(q - o, psi); };
  for (auto& b : sc.city.buildings) {
    for (auto& q : b.footprint_W) q = at(q);
    Eigen::Vector2d lo = b.footprint_W.front(), hi = lo;
    for (const auto& q : b.footprint_W) lo = lo.cwiseMin(q), hi = hi.cwiseMax(q);
    b.center_W = 0.5 * (lo + hi);
    b.size_m = hi - lo;
  }
  for (auto& ob : sc.obstacles) {
    ob.center_W.head<2>() = at(ob.center_W.head<2>());
    ob.velocity_W.head<2>() = rotated(ob.velocity_W.head<2>(), psi);
  }
  target.head<2>() = at(target.head<2>());
}

// One encounter's geometry as its family draws it: the obstacles into the scenario, the start and the target,
// and the wait its task needs. A family is one member function; each draws from the encounter's engine in
// its own order (the order pins the suite's encounters).
struct Draw {
  core::Rng& rng;
  recordings::Scenario& sc;
  double v;  // the encounter's speed [m/s]
  // The first obstacle's near face stands beyond where its points enter the SOI at this speed (r_soi plus
  // the braking distance) plus 2 m: every approach starts outside the field's reach.
  double reach;
  Eigen::Vector3d start{0.0, 0.0, 1.0}, target{30.0, 0.0, 1.0};
  double extra_s = 0.0;  // time the task needs beyond the straight path (waiting behind a slower vehicle)

  void headOn();
  void oblique();
  void offset();
  void overtake();
  void crossing();
  void low();
  void high();
  void descent();
  void wall();
  void corridor();
  void uTrap();
  void narrowGap();
  void gusts();
  void polygon();
  void innerCorner();
  void slantedWall();
  void slantedGap();
  void poles();
  void slab();
  void blocks();
  void movers();
};

void Draw::headOn() {
  const double s = rng.uniform(1.5, 2.5);
  const double x = reach + 0.5 * s + rng.uniform(0.0, 3.0);
  sc.obstacles.push_back(paperCube(1, {x, 0.0, 0.5 * s}, s));
  start = {0.0, 0.0, rng.uniform(0.3, 0.8) * s};
  target = {x + rng.uniform(10.0, 18.0), rng.uniform(-0.3, 0.3) * s, rng.uniform(0.3, 0.8) * s};
}

void Draw::oblique() {
  const double w = rng.uniform(4.0, 8.0), h = rng.uniform(3.0, 5.0), phi = degToRad(rng.uniform(20.0, 60.0));
  const double side = rng.uniform() < 0.5 ? -1.0 : 1.0;
  const double x = reach + 0.5 + rng.uniform(0.0, 2.0);
  building(sc, 1, {x, 0.0, 0.5 * h}, {1.0, w, h});
  const Eigen::Vector3d aim(x - 0.5, rng.uniform(-0.25, 0.25) * w, rng.uniform(0.3, 0.7) * h);
  const Eigen::Vector3d dir(std::cos(phi), side * std::sin(phi), 0.0);
  start = aim - (x - 0.5) / std::cos(phi) * dir;
  target = aim + rng.uniform(8.0, 14.0) * dir;
}

void Draw::offset() {
  const double s = rng.uniform(1.5, 2.5);
  const double x = reach + 0.5 * s + rng.uniform(0.0, 3.0);
  building(sc, 1, {x, 0.0, 0.5 * s}, Eigen::Vector3d::Constant(s));
  // From half a side minus 0.3 m (the hull hits the corner) to half a side plus 0.4 m (it just misses).
  const double y = (rng.uniform() < 0.5 ? -1.0 : 1.0) * (0.5 * s + rng.uniform(-0.3, 0.4));
  const double z = rng.uniform(0.3, 0.8) * s;
  start = {0.0, y, z};
  target = {x + rng.uniform(10.0, 18.0), y, z};
}

void Draw::overtake() {
  // A PAV-sized box ahead on the same line, flying the same way slower.
  const double u = rng.uniform(0.5, std::max(0.6, std::min(2.0, v - 0.5)));
  const double z = rng.uniform(1.0, 3.0);
  const double x0 = reach + 0.6 + rng.uniform(0.0, 3.0);
  ObstacleSpec o = box(1, {x0, 0.0, z}, {1.2, 1.2, 0.6});
  o.velocity_W = {u, 0.0, 0.0};
  sc.obstacles.push_back(o);
  start = {0.0, 0.0, z};
  target = {x0 + rng.uniform(12.0, 18.0), 0.0, z};
  // Behind it the task waits for the slower vehicle to pass the target.
  extra_s = std::max(0.0, (target.x() + 1.0 - x0) / u - target.x() / v);
}

void Draw::crossing() {
  const bool pedestrian = rng.uniform() < 0.5;
  const double x = reach + rng.uniform(0.0, 3.0);
  const double side = rng.uniform() < 0.5 ? -1.0 : 1.0;
  const double u = pedestrian ? rng.uniform(1.0, 1.5) : rng.uniform(1.0, 3.0);
  const double z = pedestrian ? rng.uniform(0.8, 1.5) : rng.uniform(1.0, 3.0);
  const double t_meet = x / v + rng.uniform(-0.5, 0.5);  // it reaches the path when the vehicle does
  ObstacleSpec o =
      pedestrian ? box(1, {x, 0.0, 0.875}, {0.5, 0.5, 1.75}) : box(1, {x, 0.0, z}, {1.2, 1.2, 0.6});
  if (pedestrian) {
    o.shape = ObstacleSpec::Shape::kFigure;
    o.n_points = 300;
  }
  o.center_W.y() = -side * u * t_meet;
  o.velocity_W = {0.0, side * u, 0.0};
  sc.obstacles.push_back(o);
  start = {0.0, 0.0, z};
  target = {x + rng.uniform(10.0, 16.0), 0.0, z};
}

void Draw::low() {
  // A bench, car or hedge; the vehicle 0.35-0.6 m above the ground.
  const Eigen::Vector3d size(rng.uniform(1.5, 4.0), rng.uniform(2.0, 4.0), rng.uniform(0.4, 1.0));
  const double x = reach + 0.5 * size.x() + rng.uniform(0.0, 3.0);
  building(sc, 1, {x, rng.uniform(-0.5, 0.5), 0.5 * size.z()}, size);
  const double z = rng.uniform(0.35, 0.6);
  start = {0.0, 0.0, z};
  target = {x + 0.5 * size.x() + rng.uniform(6.0, 12.0), 0.0, z};
}

void Draw::high() {
  // A building whose roof edge is at the vehicle's height, 2 m below to 1.5 m above.
  const double z = rng.uniform(8.0, 20.0);
  const double h = z + rng.uniform(-2.0, 1.5);
  const Eigen::Vector3d size(rng.uniform(6.0, 10.0), rng.uniform(6.0, 10.0), h);
  const double x = reach + 0.5 * size.x() + rng.uniform(0.0, 3.0);
  building(sc, 1, {x, rng.uniform(-1.0, 1.0), 0.5 * h}, size);
  start = {0.0, 0.0, z};
  target = {x + 0.5 * size.x() + rng.uniform(6.0, 12.0), 0.0, z};
}

void Draw::descent() {
  // A long block at the target's height: the field lifts the vehicle over its front face, then the pilot
  // steers back down to the target's height, onto a roof the camera no longer sees.
  const Eigen::Vector3d size(rng.uniform(3.0, 8.0), rng.uniform(2.0, 4.0), rng.uniform(1.5, 3.0));
  const double x = reach + 0.5 * size.x() + rng.uniform(0.0, 3.0);
  building(sc, 1, {x, 0.0, 0.5 * size.z()}, size);
  const double z = rng.uniform(0.4, 0.8) * size.z();
  start = {0.0, rng.uniform(-0.3, 0.3), z};
  target = {x + 0.5 * size.x() + rng.uniform(4.0, 10.0), 0.0, z};
}

void Draw::wall() {
  // A wall along the path; the target beyond its end, on its line: the path converges on the face at a
  // few degrees and meets it near the far end.
  const double length = rng.uniform(15.0, 25.0), h = rng.uniform(3.0, 5.0), face = rng.uniform(0.8, 2.0);
  const double side = rng.uniform() < 0.5 ? -1.0 : 1.0;
  const double x0 = 3.0;
  building(sc, 1, {x0 + 0.5 * length, side * (face + 0.25), 0.5 * h}, {length, 0.5, h});
  const double z = rng.uniform(0.3, 0.7) * h;
  start = {0.0, 0.0, z};
  target = {x0 + length + rng.uniform(3.0, 6.0), side * (face + rng.uniform(0.1, 0.5)), z};
}

void Draw::corridor() {
  // A street canyon: two walls 0.5 m thick, 15-25 m long, 4-8 m high, 2.5-5 m apart (face to face); the
  // vehicle enters along the axis up to 0.3 half-widths off it, the target beyond the far end on the
  // other side, 0.5-1.2 half-widths off the axis: the path converges on one wall inside the canyon.
  const double length = rng.uniform(15.0, 25.0), h = rng.uniform(4.0, 8.0),
               half = 0.5 * rng.uniform(2.5, 5.0);
  const double x0 = reach + rng.uniform(0.0, 3.0);
  for (int k = 0; k < 2; ++k) {
    const double y = (k == 0 ? -1.0 : 1.0) * (half + 0.25);
    building(sc, 1 + k, {x0 + 0.5 * length, y, 0.5 * h}, {length, 0.5, h});
  }
  const double side = rng.uniform() < 0.5 ? -1.0 : 1.0;
  const double z = rng.uniform(0.2, 0.5) * h;
  start = {0.0, -side * rng.uniform(0.0, 0.3) * half, z};
  target = {x0 + length + rng.uniform(2.0, 6.0), side * rng.uniform(0.5, 1.2) * half, z};
}

void Draw::uTrap() {
  // A courtyard open toward the vehicle: a back wall and two side walls (0.5 m thick, 3-5 m high), 3-6 m
  // wide inside and 2-4 m deep; the target 6-12 m behind the back wall, up to a quarter of the width off
  // the axis, at the start's height (0.3-0.6 of the walls'). The careless pilot flies straight in.
  const double w = rng.uniform(3.0, 6.0), depth = rng.uniform(2.0, 4.0), h = rng.uniform(3.0, 5.0);
  const double x0 = reach + rng.uniform(0.0, 3.0);  // the opening
  const double back = x0 + depth;                   // the back wall's inner face
  building(sc, 1, {back + 0.25, 0.0, 0.5 * h}, {0.5, w + 1.0, h});
  for (int k = 0; k < 2; ++k) {
    const double y = (k == 0 ? -1.0 : 1.0) * (0.5 * w + 0.25);
    building(sc, 2 + k, {x0 + 0.5 * depth, y, 0.5 * h}, {depth, 0.5, h});
  }
  const double z = rng.uniform(0.3, 0.6) * h;
  const double y = rng.uniform(-0.25, 0.25) * w;
  start = {0.0, y, z};
  target = {back + 0.5 + rng.uniform(6.0, 12.0), y, z};
}

void Draw::narrowGap() {
  // Two buildings (4-8 m wide along the path's normal, 2-5 m deep, 4-10 m high) with a gap of 1.2-3 m
  // between them (the hull is 0.33 m across); the vehicle aims within 0.2 m of the gap's centre.
  const double gap = rng.uniform(1.2, 3.0), depth = rng.uniform(2.0, 5.0);
  const double x = reach + 0.5 * depth + rng.uniform(0.0, 3.0);
  for (int k = 0; k < 2; ++k) {
    const double wk = rng.uniform(4.0, 8.0), hk = rng.uniform(4.0, 10.0);
    const double y = (k == 0 ? -1.0 : 1.0) * (0.5 * gap + 0.5 * wk);
    building(sc, 1 + k, {x, y, 0.5 * hk}, {depth, wk, hk});
  }
  const double y = rng.uniform(-0.2, 0.2), z = rng.uniform(1.0, 3.0);
  start = {0.0, y, z};
  target = {x + 0.5 * depth + rng.uniform(6.0, 12.0), y, z};
}

void Draw::gusts() {
  // A block (2-4 m wide and high, 1-3 m deep) met head on, up to a third of its width off centre, in a
  // mean wind of 0-4 m/s from any horizontal direction with Dryden gusts, w20 5-15 m/s (MIL-F-8785C light
  // 7.7, moderate 15: sigma_w 0.5-1.5 m/s at 10 m).
  const Eigen::Vector3d size(rng.uniform(1.0, 3.0), rng.uniform(2.0, 4.0), rng.uniform(2.0, 4.0));
  const double x = reach + 0.5 * size.x() + rng.uniform(0.0, 3.0);
  building(sc, 1, {x, 0.0, 0.5 * size.z()}, size);
  const double y = rng.uniform(-1.0, 1.0) * size.y() / 3.0, z = rng.uniform(0.3, 0.7) * size.z();
  start = {0.0, y, z};
  target = {x + 0.5 * size.x() + rng.uniform(8.0, 14.0), y, z};
  const double psi = rng.uniform(0.0, 2.0 * kPi), wind = rng.uniform(0.0, 4.0);
  sc.wind.mean_W = {wind * std::cos(psi), wind * std::sin(psi), 0.0};
  sc.wind.gusts = true;
  sc.wind.w20_mps = rng.uniform(5.0, 15.0);
  sc.wind.altitude_m = 10.0;
  // The gusts' stream: the wind spec's seed (0) mixed with the scenario's, which is the encounter's.
}

void Draw::polygon() {
  const double R = rng.uniform(1.5, 4.0), h = rng.uniform(3.0, 8.0);
  const bool convex = rng.uniform() < 0.5;
  const double y = rng.uniform(-0.5, 0.5) * R;
  const Eigen::Vector2d c(reach + R + rng.uniform(0.0, 3.0), 0.0);
  prism(sc, 1, randomPolygon(rng, c, R, convex), 0.0, h);
  const double z = rng.uniform(0.5, std::min(3.0, 0.7 * h));
  start = {0.0, y, z};
  target = {c.x() + R + rng.uniform(8.0, 14.0), y, z};
}

void Draw::innerCorner() {
  // The pocket's inner corner looks back at the vehicle (psi = pi, up to 30 deg off): L (90 deg) or a V
  // of 40-150 deg; arms 3-8 m, walls 0.3-0.6 m thick, 3-6 m high; the vehicle aims at the inner apex.
  const double L = rng.uniform(3.0, 8.0), w = rng.uniform(0.3, 0.6), h = rng.uniform(3.0, 6.0);
  const double opening = degToRad(rng.uniform() < 0.4 ? 90.0 : rng.uniform(40.0, 150.0));
  const double psi = kPi + degToRad(rng.uniform(-30.0, 30.0));
  const double depth = L * std::cos(0.5 * opening);  // how far the arms reach toward the vehicle
  const Eigen::Vector2d apex(reach + depth + rng.uniform(0.0, 3.0), 0.0);
  const Footprint f = chevron(apex, L, w, opening, psi);
  prism(sc, 1, f, 0.0, h);
  const double z = rng.uniform(0.3, 0.7) * h, y = f[3].y() + rng.uniform(-0.3, 0.3);
  start = {0.0, y, z};
  target = {apex.x() + rng.uniform(6.0, 12.0), y, z};
}

void Draw::slantedWall() {
  const double L = rng.uniform(6.0, 15.0), w = rng.uniform(0.3, 1.0), h = rng.uniform(3.0, 6.0);
  const double phi = degToRad(rng.uniform(20.0, 70.0)) * (rng.uniform() < 0.5 ? -1.0 : 1.0);
  const Eigen::Vector2d c(reach + 0.5 * L * std::abs(std::sin(phi)) + rng.uniform(0.0, 3.0),
                          rng.uniform(-2.0, 2.0) * std::abs(std::sin(phi)));
  prism(sc, 1, rectangle(c, L, w, phi), 0.0, h);
  const double z = rng.uniform(0.3, 0.7) * h;
  start = {0.0, 0.0, z};
  target = {c.x() + 0.5 * L + rng.uniform(4.0, 10.0), 0.0, z};
}

void Draw::slantedGap() {
  // Two walls along a line at 20-90 deg to the path, each turned a further +-15 deg, with a gap of
  // 0.8-2 m between their ends on the path.
  const double gap = rng.uniform(0.8, 2.0),
               line = degToRad(rng.uniform(20.0, 90.0)) * (rng.uniform() < 0.5 ? -1.0 : 1.0);
  const Eigen::Vector2d c(reach + 4.0 + rng.uniform(0.0, 3.0), 0.0);
  const Eigen::Vector2d along(std::cos(line), std::sin(line));
  double far = 0.0;
  for (int k = 0; k < 2; ++k) {
    const double sgn = k == 0 ? 1.0 : -1.0;
    const double L = rng.uniform(4.0, 10.0), w = rng.uniform(0.3, 1.0), h = rng.uniform(3.0, 8.0);
    const double tilt = degToRad(rng.uniform(-15.0, 15.0));
    const Eigen::Vector2d dir = rotated(sgn * along, tilt);
    // The end nearest the gap at c + sgn (gap / 2) along; the wall runs away from it along dir.
    const Eigen::Vector2d end = c + sgn * (0.5 * gap) * along;
    prism(sc, 1 + k, rectangle(end + (0.5 * L + 0.5 * w) * dir, L + w, w, std::atan2(dir.y(), dir.x())), 0.0,
          h);
    far = std::max(far, (end + L * dir).x());
  }
  const double y = rng.uniform(-0.2, 0.2), z = rng.uniform(1.0, 2.5);
  start = {0.0, y, z};
  target = {std::max(far, c.x()) + rng.uniform(5.0, 10.0), y, z};
}

void Draw::poles() {
  const int n = 1 + static_cast<int>(rng.uniform() * 4.0);  // 1-4
  const double x0 = reach;
  for (int k = 0; k < n; ++k) {
    const double size = rng.uniform(0.1, 0.4), h = rng.uniform(3.0, 10.0);
    const Eigen::Vector2d c(x0 + rng.uniform(0.0, 10.0), rng.uniform(-1.5, 1.5));
    const Footprint f = rng.uniform() < 0.5 ? rectangle(c, size, size, rng.uniform(0.0, kPi))
                                            : randomPolygon(rng, c, 0.5 * size, true);
    prism(sc, 1 + k, f, 0.0, h);
  }
  // The first pole on the path: the vehicle aims at it.
  const double y = sc.city.buildings.front().center_W.y() + rng.uniform(-0.1, 0.1), z = rng.uniform(0.8, 2.5);
  start = {0.0, y, z};
  target = {x0 + 10.0 + rng.uniform(6.0, 12.0), y, z};
}

void Draw::slab() {
  // A slab 2-6 m deep and 6-12 m wide, 0.3-1 m thick, its underside 1-3 m up, turned up to 40 deg; the
  // vehicle from 0.6 m below its underside to 0.6 m above its top.
  const double depth = rng.uniform(2.0, 6.0), width = rng.uniform(6.0, 12.0), t = rng.uniform(0.3, 1.0);
  const double under = rng.uniform(1.0, 3.0), turn_deg = rng.uniform(-40.0, 40.0);
  const Eigen::Vector2d c(reach + 0.5 * depth + 1.0 + rng.uniform(0.0, 3.0), rng.uniform(-1.0, 1.0));
  prism(sc, 1, rectangle(c, depth, width, degToRad(turn_deg)), under, under + t);
  const double z = rng.uniform(under - 0.6, under + t + 0.6);
  start = {0.0, 0.0, z};
  target = {c.x() + 0.5 * depth + rng.uniform(6.0, 12.0), 0.0, z};
}

void Draw::blocks() {
  // 3-8 blocks in a 15 x 12 m area: rotated boxes 1-5 m a side or random polygons, 2-10 m high.
  const int n = 3 + static_cast<int>(rng.uniform() * 6.0);
  for (int k = 0; k < n; ++k) {
    const Eigen::Vector2d c(reach + 1.0 + rng.uniform(0.0, 15.0), rng.uniform(-6.0, 6.0));
    const double h = rng.uniform(2.0, 10.0);
    const Footprint f =
        rng.uniform() < 0.5
            ? rectangle(c, rng.uniform(1.0, 5.0), rng.uniform(1.0, 5.0), rng.uniform(0.0, kPi))
            : randomPolygon(rng, c, rng.uniform(0.7, 2.5), rng.uniform() < 0.5);
    prism(sc, 1 + k, f, 0.0, h);
  }
  const double y = rng.uniform(-1.0, 1.0), z = rng.uniform(0.8, 3.0);
  start = {0.0, y, z};
  target = {reach + 16.0 + rng.uniform(4.0, 8.0), y, z};
}

void Draw::movers() {
  // 1-3 movers (a PAV-sized box or a pedestrian) at a random heading and 0.5-2.5 m/s, each passing
  // within 1 m of the vehicle's path when the vehicle gets there (+-1 s).
  const int n = 1 + static_cast<int>(rng.uniform() * 3.0);
  const double z = rng.uniform(1.0, 2.5);
  for (int k = 0; k < n; ++k) {
    const bool pedestrian = rng.uniform() < 0.4;
    const double u = rng.uniform(0.5, 2.5), heading = rng.uniform(0.0, 2.0 * kPi);
    const double xm = reach + rng.uniform(0.0, 8.0), t_meet = xm / v + rng.uniform(-1.0, 1.0);
    const Eigen::Vector3d vel(u * std::cos(heading), u * std::sin(heading), 0.0);
    const Eigen::Vector3d meet(xm, rng.uniform(-1.0, 1.0), pedestrian ? 0.875 : z);
    ObstacleSpec o = pedestrian ? box(1 + k, meet, {0.5, 0.5, 1.75}) : box(1 + k, meet, {1.2, 1.2, 0.6});
    if (pedestrian) {
      o.shape = ObstacleSpec::Shape::kFigure;
      o.n_points = 300;
    }
    o.center_W = meet - t_meet * vel;
    o.center_W.z() = meet.z();
    // Outside the field's reach at the start, like every other obstacle (pushed out from the start along
    // the line to it, keeping its heading and speed).
    const Eigen::Vector3d off(o.center_W.x(), o.center_W.y(), 0.0);
    const double out = reach + 0.5 * std::sqrt(o.size_m.x() * o.size_m.x() + o.size_m.y() * o.size_m.y());
    if (off.norm() < out)
      o.center_W.head<2>() =
          (off.norm() > 1e-6 ? Eigen::Vector3d(off / off.norm()) : Eigen::Vector3d::UnitX()).head<2>() * out;
    o.velocity_W = vel;
    sc.obstacles.push_back(o);
  }
  start = {0.0, 0.0, z};
  target = {reach + 8.0 + rng.uniform(8.0, 14.0), 0.0, z};
}

struct FamilyInfo {
  Family family;
  const char* name;
  void (Draw::*draw)();
};

// Every family in the enum's order: its name and its geometry.
constexpr FamilyInfo kFamilies[] = {
    {Family::kHeadOn, "head-on", &Draw::headOn},
    {Family::kOblique, "oblique", &Draw::oblique},
    {Family::kOffset, "offset", &Draw::offset},
    {Family::kOvertake, "overtake", &Draw::overtake},
    {Family::kCrossing, "crossing", &Draw::crossing},
    {Family::kLow, "low", &Draw::low},
    {Family::kHigh, "high", &Draw::high},
    {Family::kDescent, "descent", &Draw::descent},
    {Family::kWall, "wall", &Draw::wall},
    {Family::kCorridor, "corridor", &Draw::corridor},
    {Family::kUTrap, "u-trap", &Draw::uTrap},
    {Family::kNarrowGap, "narrow-gap", &Draw::narrowGap},
    {Family::kGusts, "gusts", &Draw::gusts},
    {Family::kPolygon, "polygon", &Draw::polygon},
    {Family::kInnerCorner, "inner-corner", &Draw::innerCorner},
    {Family::kSlantedWall, "slanted-wall", &Draw::slantedWall},
    {Family::kSlantedGap, "slanted-gap", &Draw::slantedGap},
    {Family::kPoles, "poles", &Draw::poles},
    {Family::kSlab, "slab", &Draw::slab},
    {Family::kBlocks, "blocks", &Draw::blocks},
    {Family::kMovers, "movers", &Draw::movers},
};
static_assert(std::size(kFamilies) == kFamilyCount);
static_assert([] {
  for (int i = 0; i < kFamilyCount; ++i)
    if (static_cast<int>(kFamilies[i].family) != i) return false;
  return true;
}());

// The family's entry; null for a value outside the enum.
const FamilyInfo* familyInfo(Family f) {
  const int i = static_cast<int>(f);
  return i >= 0 && i < kFamilyCount ? &kFamilies[i] : nullptr;
}

}  // namespace

const char* familyName(Family f) {
  const FamilyInfo* info = familyInfo(f);
  return info ? info->name : "movers";
}

double brakingLimit_mps(const avoidance::FieldParams& field) {
  return std::sqrt(2.0 * field.a_max_mps2 * field.r_soi_m);
}

Encounter makeEncounter(std::uint64_t seed, std::size_t index, const input::CarelessParams& base) {
  return makeEncounter(seed, index, base, static_cast<Family>(index % kFamilyCount));
}

Encounter makeEncounter(std::uint64_t seed, std::size_t index, const input::CarelessParams& base,
                        Family family) {
  core::Rng rng(core::mixSeed(seed, index));
  Encounter e;
  e.index = index;
  e.family = family;
  recordings::Scenario& sc = e.scenario;
  sc.name = std::string("safety-") + familyName(e.family) + "-" + std::to_string(index);
  sc.description = "pavtrainer safety encounter (docs/safety.md)";
  sc.seed = core::mixSeed(seed ^ 0x5afe7ull, index);  // the obstacles' sampled points
  sc.sensor.type = recordings::SensorSpec::Type::kPoints;
  sc.assist = true;
  const double v_lim = brakingLimit_mps(sc.field);
  const double v = rng.uniform(1.0, v_lim);
  e.speed_mps = v;
  Draw d{rng, sc, v, sc.field.r_soi_m + v * v / (2.0 * sc.field.a_max_mps2) + 2.0};
  if (const FamilyInfo* info = familyInfo(family)) (d.*info->draw)();
  if (static_cast<int>(e.family) >= kFirstRandom) {
    // The whole encounter at a random heading: nothing is aligned with the world's axes.
    turn(sc, d.start, d.target, rng.uniform(0.0, 2.0 * kPi));
  }
  // The static obstacles' lattice, within the field's reach at the braking limit plus the start's 2 m: the
  // paper cube's density for the tuned families, the city's default for the random ones (what a scenario
  // that does not set it flies).
  sc.city.point_spacing_m =
      static_cast<int>(e.family) >= kFirstRandom ? recordings::CitySpec{}.point_spacing_m : kFaceSpacing_m;
  sc.city.point_range_m = sc.field.r_soi_m + v_lim * v_lim / (2.0 * sc.field.a_max_mps2) + 2.0;
  sc.initial_position_W = d.start;
  Eigen::Vector3d dir = d.target - d.start;
  dir.z() = 0.0;
  dir.normalize();
  sc.initial_velocity_W = v * dir;  // at cruise from the start: the encounter begins at once
  e.pilot = base;
  e.pilot.target_W = d.target;
  e.pilot.speed_mps = v;
  e.nominal_s = (d.target - d.start).norm() / v;
  // Twice the straight path, the wait, and 10 s to get around whatever is in the way.
  sc.duration_s = std::ceil(2.0 * e.nominal_s + d.extra_s + 10.0);
  return e;
}

std::vector<Encounter> makeEncounters(std::uint64_t seed, std::size_t first, std::size_t count,
                                      const input::CarelessParams& base) {
  std::vector<Encounter> out;
  out.reserve(count);
  for (std::size_t i = 0; i < count; ++i) out.push_back(makeEncounter(seed, first + i, base));
  return out;
}

double Task::reachedAt(const std::vector<Eigen::Vector3d>& p_W, const std::vector<double>& t_s) const {
  Eigen::Vector3d along = target_W - start_W;
  along.z() = 0.0;
  along.normalize();
  for (std::size_t i = 0; i < p_W.size(); ++i) {
    const Eigen::Vector3d d = p_W[i] - target_W;
    const Eigen::Vector3d plan(d.x(), d.y(), 0.0);
    if (plan.dot(along) >= 0.0 && (plan - plan.dot(along) * along).norm() <= 2.0 && std::abs(d.z()) <= 2.0)
      return t_s[i];
  }
  return -1.0;
}

}  // namespace pav::safety
