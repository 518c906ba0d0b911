#pragma once
// The one point-in-ring rule shared by geometry.cpp (contains) and rasterize.cpp (scanlines), so
// that a cell is in a location's mask exactly when contains() says its centre is in the area.

#include <cstddef>
#include <optional>
#include <vector>

#include <Eigen/Core>

namespace qaview::world::detail {

/// Where edge ab crosses the horizontal line at `y`, or nullopt. Half-open rule: the edge
/// crosses when exactly one endpoint lies strictly above y (so horizontal edges never cross).
inline std::optional<double> crossing_x(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double y) noexcept {
  if ((a.y() > y) == (b.y() > y)) return std::nullopt;
  return a.x() + (y - a.y()) * (b.x() - a.x()) / (b.y() - a.y());
}

/// True when a ray from `p` towards +x crosses the ring an odd number of times (PNPOLY).
inline bool crosses_odd(const std::vector<Eigen::Vector2d>& ring, const Eigen::Vector2d& p) noexcept {
  bool odd = false;
  const std::size_t n = ring.size();
  for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
    const auto x = crossing_x(ring[j], ring[i], p.y());
    if (x && p.x() < *x) odd = !odd;
  }
  return odd;
}

}  // namespace qaview::world::detail
