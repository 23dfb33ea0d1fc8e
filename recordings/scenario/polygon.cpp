#include "recordings/scenario/polygon.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace pav::recordings {
namespace {

double cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return a.x() * b.y() - a.y() * b.x();
}

// The sign of the turn a -> b -> c (+1 left, -1 right, 0 collinear).
int orientation(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c) {
  const double v = cross(b - a, c - a);
  return v > 0.0 ? 1 : (v < 0.0 ? -1 : 0);
}

bool onSegment(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& p) {
  return std::min(a.x(), b.x()) <= p.x() && p.x() <= std::max(a.x(), b.x()) &&
         std::min(a.y(), b.y()) <= p.y() && p.y() <= std::max(a.y(), b.y());
}

bool segmentsMeet(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c,
                  const Eigen::Vector2d& d) {
  const int o1 = orientation(a, b, c), o2 = orientation(a, b, d), o3 = orientation(c, d, a),
            o4 = orientation(c, d, b);
  if (o1 != o2 && o3 != o4) return true;
  return (o1 == 0 && onSegment(a, b, c)) || (o2 == 0 && onSegment(a, b, d)) ||
         (o3 == 0 && onSegment(c, d, a)) || (o4 == 0 && onSegment(c, d, b));
}

}  // namespace

double signedArea2(const std::vector<Eigen::Vector2d>& p) {
  double a = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) a += cross(p[i], p[(i + 1) % p.size()]);
  return a;
}

std::string polygonProblem(const std::vector<Eigen::Vector2d>& p) {
  if (p.size() < 3) return "needs at least three vertices";
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!p[i].allFinite()) return "vertex " + std::to_string(i) + " is not finite";
  }
  for (std::size_t i = 0; i < p.size(); ++i) {
    for (std::size_t j = i + 1; j < p.size(); ++j) {
      if (p[i] == p[j]) return "vertices " + std::to_string(i) + " and " + std::to_string(j) + " coincide";
    }
  }
  const double area = signedArea2(p);
  if (!(std::abs(area) > 1e-9)) return "has no area";
  const std::size_t n = p.size();
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      const bool neighbours = j == i + 1 || (i == 0 && j == n - 1);
      const Eigen::Vector2d &a = p[i], &b = p[(i + 1) % n], &c = p[j], &d = p[(j + 1) % n];
      if (neighbours) {
        // Neighbours share a vertex; they must not fold back over each other.
        const Eigen::Vector2d& shared = j == i + 1 ? b : a;
        const Eigen::Vector2d& u = j == i + 1 ? a : b;
        const Eigen::Vector2d& w = j == i + 1 ? d : c;
        if (orientation(u, shared, w) == 0 && (u - shared).dot(w - shared) > 0.0)
          return "edges " + std::to_string(i) + " and " + std::to_string(j) + " overlap";
        continue;
      }
      if (segmentsMeet(a, b, c, d))
        return "edges " + std::to_string(i) + " and " + std::to_string(j) + " cross (not a simple polygon)";
    }
  }
  return {};
}

bool insidePolygon(const std::vector<Eigen::Vector2d>& poly, const Eigen::Vector2d& p) {
  bool inside = false;
  for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const Eigen::Vector2d& a = poly[i];
    const Eigen::Vector2d& b = poly[j];
    if ((a.y() > p.y()) != (b.y() > p.y()) &&
        p.x() < (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()) + a.x())
      inside = !inside;
  }
  return inside;
}

double segmentDistance(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double s = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (p - (a + s * ab)).norm();
}

double distanceToBoundary(const std::vector<Eigen::Vector2d>& poly, const Eigen::Vector2d& p) {
  double d = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++)
    d = std::min(d, segmentDistance(p, poly[i], poly[j]));
  return d;
}

std::vector<Eigen::Vector2d> counterClockwise(std::vector<Eigen::Vector2d> poly) {
  if (signedArea2(poly) < 0.0) std::reverse(poly.begin(), poly.end());
  return poly;
}

std::vector<std::array<int, 3>> triangulate(const std::vector<Eigen::Vector2d>& p) {
  std::vector<int> left(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) left[i] = static_cast<int>(i);
  std::vector<std::array<int, 3>> out;
  const auto at = [&](int k) { return p[static_cast<std::size_t>(k)]; };
  // O(n^3) at worst: footprints have a handful of vertices.
  while (left.size() > 3) {
    bool clipped = false;
    const std::size_t m = left.size();
    for (std::size_t i = 0; i < m; ++i) {
      const int a = left[(i + m - 1) % m], b = left[i], c = left[(i + 1) % m];
      if (cross(at(b) - at(a), at(c) - at(b)) <= 0.0) continue;  // reflex or straight: no ear
      bool empty = true;
      for (const int k : left) {
        if (k == a || k == b || k == c) continue;
        const Eigen::Vector2d q = at(k);
        if (cross(at(b) - at(a), q - at(a)) >= 0.0 && cross(at(c) - at(b), q - at(b)) >= 0.0 &&
            cross(at(a) - at(c), q - at(c)) >= 0.0) {
          empty = false;
          break;
        }
      }
      if (!empty) continue;
      out.push_back({a, b, c});
      left.erase(left.begin() + static_cast<std::ptrdiff_t>(i));
      clipped = true;
      break;
    }
    if (!clipped) {  // only collinear runs left (a simple polygon always has an ear): fan the rest
      for (std::size_t i = 1; i + 1 < left.size(); ++i) out.push_back({left[0], left[i], left[i + 1]});
      return out;
    }
  }
  out.push_back({left[0], left[1], left[2]});
  return out;
}

double distanceToPrism(const std::vector<Eigen::Vector2d>& poly, double base, double top,
                       const Eigen::Vector3d& p) {
  const Eigen::Vector2d q = p.head<2>();
  const double dz = std::max({base - p.z(), p.z() - top, 0.0});
  if (insidePolygon(poly, q)) return dz;  // above, below or inside
  const double dxy = distanceToBoundary(poly, q);
  return std::sqrt(dxy * dxy + dz * dz);
}

}  // namespace pav::recordings
