#pragma once
// Private: WGS84 to a local metric plane with PROJ (transverse Mercator at a centre point, scale
// 1, WGS84 ellipsoid), for the IMDF import. Each object owns its own PROJ context (no shared
// state); not copyable.

#include <memory>

#include <Eigen/Core>

#include "qaview/world/imdf.hpp"

namespace qaview::world::detail {

class LocalProjection {
public:
  /// Throws InvalidArgument naming `centre` when PROJ cannot make the projection.
  explicit LocalProjection(const GeoPoint& centre);
  ~LocalProjection();
  LocalProjection(const LocalProjection&) = delete;
  LocalProjection& operator=(const LocalProjection&) = delete;

  /// Metres east and north of the centre. Throws InvalidArgument naming `where` when PROJ fails.
  Eigen::Vector2d forward(const GeoPoint& p, const char* where = "position") const;

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// map = fit.scale · R(fit.rotation_rad) · e + fit.translation.
inline Eigen::Vector2d apply_fit(const AnchorFit& fit, const Eigen::Vector2d& e) {
  const double c = std::cos(fit.rotation_rad), s = std::sin(fit.rotation_rad);
  return fit.scale * Eigen::Vector2d(c * e.x() - s * e.y(), s * e.x() + c * e.y()) + fit.translation;
}

}  // namespace qaview::world::detail
