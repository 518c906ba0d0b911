#include "qaview/world/geometry.hpp"

#include <algorithm>
#include <cmath>

#include "world/detail/ring_crossing.hpp"

namespace qaview::world {

void BoundingBox::extend(const Eigen::Vector2d& p) noexcept {
  if (empty()) {
    min = p;
    max = p;
    return;
  }
  min = min.cwiseMin(p);
  max = max.cwiseMax(p);
}

bool BoundingBox::intersects(const BoundingBox& other) const noexcept {
  if (empty() || other.empty()) return false;
  return min.x() <= other.max.x() && other.min.x() <= max.x() && min.y() <= other.max.y() && other.min.y() <= max.y();
}

double signed_area(const Ring& ring) noexcept {
  const std::size_t n = ring.size();
  if (n < 3) return 0.0;
  // Shoelace relative to the first vertex, which keeps precision for rings far from the origin.
  const Eigen::Vector2d o = ring[0];
  double twice = 0.0;
  for (std::size_t i = 1; i + 1 < n; ++i) {
    const Eigen::Vector2d a = ring[i] - o;
    const Eigen::Vector2d b = ring[i + 1] - o;
    twice += a.x() * b.y() - a.y() * b.x();
  }
  return 0.5 * twice;
}

double area(const Polygon& polygon) noexcept {
  double a = std::abs(signed_area(polygon.outer));
  for (const Ring& hole : polygon.holes) a -= std::abs(signed_area(hole));
  return a;
}

double area(const MultiPolygon& polygons) noexcept {
  double a = 0.0;
  for (const Polygon& p : polygons) a += area(p);
  return a;
}

namespace {

double ring_length(const Ring& ring) noexcept {
  double length = 0.0;
  for (std::size_t i = 0; i < ring.size(); ++i) length += (ring[(i + 1) % ring.size()] - ring[i]).norm();
  return length;
}

/// Liang–Barsky: true when segment ab touches the closed box.
bool segment_touches_box(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const BoundingBox& box) noexcept {
  double t0 = 0.0;
  double t1 = 1.0;
  const Eigen::Vector2d d = b - a;
  for (int axis = 0; axis < 2; ++axis) {
    const double lo = box.min[axis];
    const double hi = box.max[axis];
    if (d[axis] == 0.0) {
      if (a[axis] < lo || a[axis] > hi) return false;
      continue;
    }
    double ta = (lo - a[axis]) / d[axis];
    double tb = (hi - a[axis]) / d[axis];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return false;
  }
  return true;
}

bool ring_touches_box(const Ring& ring, const BoundingBox& box) noexcept {
  for (std::size_t i = 0; i < ring.size(); ++i) {
    if (segment_touches_box(ring[i], ring[(i + 1) % ring.size()], box)) return true;
  }
  return false;
}

void orient(Ring& ring, bool counter_clockwise) {
  if ((signed_area(ring) > 0.0) != counter_clockwise && ring.size() > 2) std::reverse(ring.begin() + 1, ring.end());
}

}  // namespace

double perimeter(const Polygon& polygon) noexcept {
  double length = ring_length(polygon.outer);
  for (const Ring& hole : polygon.holes) length += ring_length(hole);
  return length;
}

double perimeter(const MultiPolygon& polygons) noexcept {
  double length = 0.0;
  for (const Polygon& p : polygons) length += perimeter(p);
  return length;
}

bool contains(const Polygon& polygon, const Eigen::Vector2d& p) noexcept {
  bool inside = detail::crosses_odd(polygon.outer, p);
  for (const Ring& hole : polygon.holes) inside ^= detail::crosses_odd(hole, p);
  return inside;
}

bool contains(const MultiPolygon& polygons, const Eigen::Vector2d& p) noexcept {
  return std::any_of(polygons.begin(), polygons.end(), [&](const Polygon& poly) { return contains(poly, p); });
}

BoundingBox bounding_box(const std::vector<Eigen::Vector2d>& points) noexcept {
  BoundingBox box;
  for (const Eigen::Vector2d& p : points) box.extend(p);
  return box;
}

BoundingBox bounding_box(const Polygon& polygon) noexcept {
  return bounding_box(polygon.outer);
}

BoundingBox bounding_box(const MultiPolygon& polygons) noexcept {
  BoundingBox box;
  for (const Polygon& p : polygons) {
    const BoundingBox b = bounding_box(p);
    if (b.empty()) continue;
    box.extend(b.min);
    box.extend(b.max);
  }
  return box;
}

bool intersects(const Polygon& polygon, const BoundingBox& box) noexcept {
  if (box.empty() || !bounding_box(polygon).intersects(box)) return false;
  if (ring_touches_box(polygon.outer, box)) return true;
  for (const Ring& hole : polygon.holes) {
    if (ring_touches_box(hole, box)) return true;
  }
  // No boundary in the box: the box is either wholly inside the polygon or wholly outside.
  return contains(polygon, box.min);
}

bool intersects(const LineString& line, const BoundingBox& box) noexcept {
  if (box.empty()) return false;
  if (line.size() == 1) return segment_touches_box(line[0], line[0], box);
  for (std::size_t i = 0; i + 1 < line.size(); ++i) {
    if (segment_touches_box(line[i], line[i + 1], box)) return true;
  }
  return false;
}

void normalize_orientation(Polygon& polygon) {
  orient(polygon.outer, true);
  for (Ring& hole : polygon.holes) orient(hole, false);
}

}  // namespace qaview::world
