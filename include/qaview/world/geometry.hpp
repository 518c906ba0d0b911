#pragma once
/// @file
/// Plain 2D geometry value types in map-frame metres (REP-103: x forward/east, y left/north).
/// Validation and rasterisation live in semantic_map.hpp and rasterize.hpp.

#include <vector>

#include <Eigen/Core>

namespace qaview::world {

/// A closed ring of vertices; the closing vertex is not repeated.
using Ring = std::vector<Eigen::Vector2d>;

/// A polygon: one outer ring (counter-clockwise) and zero or more holes (clockwise).
struct Polygon {
  Ring outer;
  std::vector<Ring> holes;
};

/// One or more disjoint polygons.
using MultiPolygon = std::vector<Polygon>;

/// An open polyline.
using LineString = std::vector<Eigen::Vector2d>;

/// Signed area of a ring in m² (positive when counter-clockwise).
double signed_area(const Ring& ring) noexcept;

/// Area of a polygon in m² (outer minus holes), whatever the rings' orientation.
double area(const Polygon& polygon) noexcept;

/// True when `p` lies inside the polygon (inside the outer ring and in no hole).
bool contains(const Polygon& polygon, const Eigen::Vector2d& p) noexcept;

}  // namespace qaview::world
