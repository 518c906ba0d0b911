#include "world/detail/polygon_validation.hpp"

#include <algorithm>
#include <exception>
#include <optional>
#include <utility>
#include <vector>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_2.h>
#include <CGAL/Polygon_2_algorithms.h>
#include <CGAL/Segment_2.h>

namespace qaview::world::detail {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_2;
using Segment = Kernel::Segment_2;

std::vector<Point> to_cgal(const Ring& ring) {
  std::vector<Point> points;
  points.reserve(ring.size());
  for (const Eigen::Vector2d& p : ring) points.emplace_back(p.x(), p.y());
  return points;
}

/// One edge of one of the rings being compared, for the sweep along x.
struct Edge {
  Segment segment;
  double xmin, xmax, ymin, ymax;
  std::size_t ring;
};

/// The first pair of distinct rings (by index into `rings`) that touch or cross, or nullopt.
/// Sweeps edges in order of their minimum x and tests only edges whose boxes overlap, with
/// CGAL's exact segment-intersection predicate.
std::optional<std::pair<std::size_t, std::size_t>> first_contact(const std::vector<const Ring*>& rings) {
  std::vector<Edge> edges;
  for (std::size_t r = 0; r < rings.size(); ++r) {
    const Ring& ring = *rings[r];
    for (std::size_t i = 0; i < ring.size(); ++i) {
      const Eigen::Vector2d& a = ring[i];
      const Eigen::Vector2d& b = ring[(i + 1) % ring.size()];
      edges.push_back({Segment(Point(a.x(), a.y()), Point(b.x(), b.y())), std::min(a.x(), b.x()),
                       std::max(a.x(), b.x()), std::min(a.y(), b.y()), std::max(a.y(), b.y()), r});
    }
  }
  std::sort(edges.begin(), edges.end(), [](const Edge& l, const Edge& r) { return l.xmin < r.xmin; });
  std::vector<const Edge*> active;
  for (const Edge& e : edges) {
    std::erase_if(active, [&](const Edge* a) { return a->xmax < e.xmin; });
    for (const Edge* a : active) {
      if (a->ring == e.ring || a->ymax < e.ymin || e.ymax < a->ymin) continue;
      if (CGAL::do_intersect(a->segment, e.segment))
        return std::make_pair(std::min(a->ring, e.ring), std::max(a->ring, e.ring));
    }
    active.push_back(&e);
  }
  return std::nullopt;
}

/// Strictly inside the ring (callers ensure the point is not on its boundary).
bool inside_ring(const Ring& ring, const Eigen::Vector2d& p) {
  const std::vector<Point> points = to_cgal(ring);
  return CGAL::bounded_side_2(points.begin(), points.end(), Point(p.x(), p.y()), Kernel()) == CGAL::ON_BOUNDED_SIDE;
}

/// Inside the polygon's outer ring and in none of its holes.
bool inside_polygon(const Polygon& polygon, const Eigen::Vector2d& p) {
  if (!inside_ring(polygon.outer, p)) return false;
  return std::none_of(polygon.holes.begin(), polygon.holes.end(), [&](const Ring& h) { return inside_ring(h, p); });
}

std::string ring_name(std::size_t ring) {
  return ring == 0 ? "the outer ring" : "hole " + std::to_string(ring - 1);
}

std::string checked(const auto& check) {
  try {
    return check();
  } catch (const std::exception& e) {  // CGAL precondition failures: report, never escape
    return std::string("geometry check failed: ") + e.what();
  }
}

}  // namespace

std::string ring_problem(const Ring& ring) {
  return checked([&]() -> std::string {
    if (ring.size() < 3) return "a ring needs at least 3 distinct vertices (got " + std::to_string(ring.size()) + ")";
    const std::vector<Point> points = to_cgal(ring);
    if (CGAL::is_simple_2(points.begin(), points.end(), Kernel())) return {};
    const bool collinear = std::all_of(points.begin() + 2, points.end(),
                                       [&](const Point& p) { return CGAL::collinear(points[0], points[1], p); });
    if (collinear) return "the ring has zero area (all vertices collinear)";
    return "the ring is not simple (it self-intersects)";
  });
}

std::string polygon_problem(const Polygon& polygon) {
  return checked([&]() -> std::string {
    if (std::string why = ring_problem(polygon.outer); !why.empty()) return "outer ring: " + why;
    for (std::size_t h = 0; h < polygon.holes.size(); ++h) {
      if (std::string why = ring_problem(polygon.holes[h]); !why.empty())
        return "hole " + std::to_string(h) + ": " + why;
    }
    if (polygon.holes.empty()) return {};
    std::vector<const Ring*> rings{&polygon.outer};
    for (const Ring& h : polygon.holes) rings.push_back(&h);
    if (const auto contact = first_contact(rings)) {
      return ring_name(contact->second) + " touches or crosses " + ring_name(contact->first) +
             " (holes must lie strictly inside the outer ring and be disjoint)";
    }
    for (std::size_t h = 0; h < polygon.holes.size(); ++h) {
      if (!inside_ring(polygon.outer, polygon.holes[h][0]))
        return "hole " + std::to_string(h) + " lies outside the outer ring";
      for (std::size_t k = 0; k < polygon.holes.size(); ++k) {
        if (k != h && inside_ring(polygon.holes[k], polygon.holes[h][0])) {
          return "hole " + std::to_string(h) + " lies inside hole " + std::to_string(k) + " (holes must not overlap)";
        }
      }
    }
    return {};
  });
}

std::string multipolygon_problem(const MultiPolygon& polygons) {
  return checked([&]() -> std::string {
    if (polygons.empty()) return "a MultiPolygon needs at least one polygon";
    for (std::size_t i = 0; i < polygons.size(); ++i) {
      if (std::string why = polygon_problem(polygons[i]); !why.empty())
        return "polygon " + std::to_string(i) + ": " + why;
    }
    if (polygons.size() == 1) return {};
    std::vector<const Ring*> rings;
    std::vector<std::size_t> owner;
    for (std::size_t i = 0; i < polygons.size(); ++i) {
      rings.push_back(&polygons[i].outer);
      owner.push_back(i);
      for (const Ring& h : polygons[i].holes) {
        rings.push_back(&h);
        owner.push_back(i);
      }
    }
    // Rings of one polygon were checked above; a contact found here within one polygon cannot
    // happen, so any contact is between two polygons.
    if (const auto contact = first_contact(rings)) {
      return "polygons " + std::to_string(owner[contact->first]) + " and " + std::to_string(owner[contact->second]) +
             " touch or overlap";
    }
    for (std::size_t i = 0; i < polygons.size(); ++i) {
      const BoundingBox bi = bounding_box(polygons[i]);
      for (std::size_t k = 0; k < polygons.size(); ++k) {
        if (k == i || !bi.intersects(bounding_box(polygons[k]))) continue;
        if (inside_polygon(polygons[k], polygons[i].outer[0])) {
          return "polygons " + std::to_string(std::min(i, k)) + " and " + std::to_string(std::max(i, k)) + " overlap";
        }
      }
    }
    return {};
  });
}

}  // namespace qaview::world::detail
