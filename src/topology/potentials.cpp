// The place potentials φO, φV, φC and φG (see potentials.hpp).

#include "qaview/topology/potentials.hpp"

#include <cmath>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "qaview/core/error.hpp"
#include "topology/detail/buffers.hpp"

namespace qaview::topology {

namespace {
Validation check(const char* name, double v, bool strictly_positive) {
  if (!std::isfinite(v) || (strictly_positive ? v <= 0 : v < 0))
    return invalid(name, std::string("must be finite and ") + (strictly_positive ? "> 0" : ">= 0") + " (got " +
                             std::to_string(v) + ")");
  return std::nullopt;
}
}  // namespace

Validation PotentialOptions::validate() const {
  for (Validation why :
       {check("robot_radius_m", robot_radius_m, true), check("obstacle_scaling", obstacle_scaling, true),
        check("view_distance_m", view_distance_m, false), check("view_scaling", view_scaling, false),
        check("center_scaling", center_scaling, false)})
    if (why) return why;
  return std::nullopt;
}

double obstacle_potential(double d, const PotentialOptions& o) {
  // Distances are stored as float metres: a cell exactly r away (e.g. 6 cells of 0.05 m, 0.3f) must
  // not become "farther than r" by rounding, so anything within 1 µm of r counts as r (φO = 0).
  if (!(d > o.robot_radius_m + 1e-6)) return 0.0;
  return 1.0 - std::exp(-o.obstacle_scaling * (d - o.robot_radius_m));
}

double view_potential(double d, const PotentialOptions& o) {
  return std::exp(-o.view_scaling * std::abs(d - o.view_distance_m));
}

double center_potential(double d, const PotentialOptions& o) {
  if (std::isinf(d)) return 0.0;
  return std::exp(-o.center_scaling * d);
}

PotentialMaps compute_potentials(const DistanceFields& fields, const PotentialOptions& options) {
  throw_if_invalid(options.validate(), "PotentialOptions");
  const std::size_t n = fields.geometry.size();
  if (fields.obstacle_distance.size() != n || fields.skeleton_distance.size() != n || fields.obstacle.size() != n)
    throw InvalidArgument("fields", "distance fields do not match their geometry");
  PotentialMaps p;
  p.geometry = fields.geometry;
  p.obstacle = detail::make_buffer<float>(n);
  p.view = detail::make_buffer<float>(n);
  p.center = detail::make_buffer<float>(n);
  p.goodness = detail::make_buffer<float>(n);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 1 << 14), [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t i = r.begin(); i < r.end(); ++i) {
      const double d_o = fields.obstacle_distance[i];
      const double po = fields.obstacle[i] ? 0.0 : obstacle_potential(d_o, options);
      const double pv = view_potential(d_o, options);
      const double pc = center_potential(fields.skeleton_distance[i], options);
      p.obstacle[i] = static_cast<float>(po);
      p.view[i] = static_cast<float>(pv);
      p.center[i] = static_cast<float>(pc);
      p.goodness[i] = static_cast<float>(goodness_potential(po, pc, pv));
    }
  });
  return p;
}

}  // namespace qaview::topology
