#pragma once
/// @file
/// Plain 2D geometry value types in map-frame metres (REP-103: x forward/east, y left/north).
/// Validation and rasterisation live in semantic_map.hpp and rasterize.hpp.
///
/// Point-in-polygon uses the even-odd rule with half-open edges (PNPOLY): a point on a left or
/// bottom edge counts as inside, on a right or top edge as outside, so that the cells of two
/// polygons sharing an edge never overlap. rasterize.hpp uses exactly the same rule.

#include <vector>

#include <Eigen/Core>

namespace qaview::world {

/// A closed ring of vertices; the closing vertex is not repeated.
using Ring = std::vector<Eigen::Vector2d>;

/// A polygon: one outer ring (counter-clockwise) and zero or more holes (clockwise).
struct Polygon {
  Ring outer;
  std::vector<Ring> holes;
  friend bool operator==(const Polygon&, const Polygon&) = default;
};

/// One or more disjoint polygons.
using MultiPolygon = std::vector<Polygon>;

/// An open polyline.
using LineString = std::vector<Eigen::Vector2d>;

/// An axis-aligned box in map-frame metres; empty when min > max on an axis.
struct BoundingBox {
  Eigen::Vector2d min{1.0, 1.0};    ///< lower-left corner
  Eigen::Vector2d max{-1.0, -1.0};  ///< upper-right corner
  /// True when the box holds no point.
  bool empty() const noexcept { return min.x() > max.x() || min.y() > max.y(); }
  /// Grows the box to include `p`.
  void extend(const Eigen::Vector2d& p) noexcept;
  /// True when the two closed boxes share at least one point.
  bool intersects(const BoundingBox& other) const noexcept;
};

/// Signed area of a ring in m² (positive when counter-clockwise).
double signed_area(const Ring& ring) noexcept;

/// Area of a polygon in m² (outer minus holes), whatever the rings' orientation.
double area(const Polygon& polygon) noexcept;

/// Total area of disjoint polygons in m².
double area(const MultiPolygon& polygons) noexcept;

/// Length of the boundary (outer ring and holes) in metres.
double perimeter(const Polygon& polygon) noexcept;

/// Total boundary length of the polygons in metres.
double perimeter(const MultiPolygon& polygons) noexcept;

/// True when `p` lies inside the polygon (inside the outer ring and in no hole; see the file
/// comment for points on the boundary).
bool contains(const Polygon& polygon, const Eigen::Vector2d& p) noexcept;

/// True when `p` lies inside one of the polygons.
bool contains(const MultiPolygon& polygons, const Eigen::Vector2d& p) noexcept;

/// Bounding box of a ring or polyline.
BoundingBox bounding_box(const std::vector<Eigen::Vector2d>& points) noexcept;
/// Bounding box of a polygon (its outer ring).
BoundingBox bounding_box(const Polygon& polygon) noexcept;
/// Bounding box of polygons.
BoundingBox bounding_box(const MultiPolygon& polygons) noexcept;

/// True when the polygon (with its holes) and the closed box share a point of positive area or
/// a boundary point; used to check that an annotation overlaps the map.
bool intersects(const Polygon& polygon, const BoundingBox& box) noexcept;

/// True when some segment of the polyline touches the closed box.
bool intersects(const LineString& line, const BoundingBox& box) noexcept;

/// Makes the outer ring counter-clockwise and every hole clockwise (reverses rings as needed,
/// keeping the first vertex).
void normalize_orientation(Polygon& polygon);

}  // namespace qaview::world
