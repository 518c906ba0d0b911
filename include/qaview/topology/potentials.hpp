#pragma once
/// @file
/// The place potentials of the paper's model, per map cell:
/// - φO(d_O) = 0 if d_O ≤ r (within 1 µm), else 1 − exp(−α (d_O − r))  (clearance; see below);
/// - φV(d_O) = exp(−β |d_O − d_V|)                       (good viewing distance from obstacles);
/// - φC(d_C) = exp(−γ d_C)                                (central: near the Voronoi skeleton);
/// - φG = φO · (φC + φV − φC φV)                          (goodness of a place at the cell).
///
/// φO is the complement of the nav2 inflation cost that the paper writes, so that α is nav2's
/// `cost_scaling_factor` (why: docs/design/topology.md).

#include <string>
#include <vector>
#include "qaview/core/validation.hpp"

#include "qaview/topology/distance_fields.hpp"

namespace qaview::topology {

/// Parameters of the potentials. Defaults are the original system's real-floor4 parameters.
struct PotentialOptions {
  double robot_radius_m = 0.3;    ///< r: no place closer than this to an obstacle (`min_obstacle_dist`), metres, > 0
  double obstacle_scaling = 5.0;  ///< α, 1/metres, > 0 (`obstacle_cost_scaling`, nav2 `cost_scaling_factor`)
  double view_distance_m = 1.0;   ///< d_V: best distance from obstacles for views (`optimal_view_dist`), metres, >= 0
  double view_scaling = 5.0;      ///< β, 1/metres, >= 0 (`view_cost_scaling`)
  double center_scaling = 10.0;   ///< γ, 1/metres, >= 0 (`center_cost_scaling`)

  /// std::nullopt when valid, else the field at fault and why.
  Validation validate() const;
};

/// φO for an obstacle distance in metres.
double obstacle_potential(double obstacle_distance_m, const PotentialOptions& o);
/// φV for an obstacle distance in metres.
double view_potential(double obstacle_distance_m, const PotentialOptions& o);
/// φC for a distance to the skeleton in metres (+inf gives 0).
double center_potential(double skeleton_distance_m, const PotentialOptions& o);
/// φG from φO, φC and φV.
constexpr double goodness_potential(double phi_o, double phi_c, double phi_v) noexcept {
  return phi_o * (phi_c + phi_v - phi_c * phi_v);
}

/// The potentials as maps over the grid (row-major, cy = 0 first), in [0, 1].
struct PotentialMaps {
  world::MapGeometry geometry;
  std::vector<float> obstacle;  ///< φO (0 on obstacle cells)
  std::vector<float> view;      ///< φV
  std::vector<float> center;    ///< φC
  std::vector<float> goodness;  ///< φG (0 on obstacle cells and closer than r to them)
};

/// Evaluates the potentials on every cell of `fields`. Throws InvalidArgument naming the field of
/// invalid options.
PotentialMaps compute_potentials(const DistanceFields& fields, const PotentialOptions& options = {});

}  // namespace qaview::topology
