#pragma once
// Validity of polygon geometry, checked with CGAL's exact predicates (the only place qaview
// includes CGAL for the semantic map). Each function returns the reason a geometry is invalid,
// or an empty string when it is valid. Preconditions: finite coordinates, no two consecutive
// equal vertices, the closing vertex not repeated.

#include <string>

#include "qaview/world/geometry.hpp"

namespace qaview::world::detail {

/// A ring must have at least 3 vertices, a non-zero area and be simple (no edge crosses or
/// touches another except consecutive edges at their shared vertex).
std::string ring_problem(const Ring& ring);

/// A polygon: the outer ring and each hole are valid rings, every hole lies strictly inside the
/// outer ring, and no two rings touch or cross (so holes do not overlap).
std::string polygon_problem(const Polygon& polygon);

/// Every polygon is valid and no two polygons touch or overlap (a polygon may lie inside a hole
/// of another).
std::string multipolygon_problem(const MultiPolygon& polygons);

}  // namespace qaview::world::detail
