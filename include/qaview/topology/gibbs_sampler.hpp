#pragma once
/// @file
/// MAP inference of the places by Gibbs sampling from the paper's model
///   p(N | M2D) = (1/Z) Π_i φR(𝒩_i) φ(N_i),  φ(1) = φG_i,  φ(0) = φ0 (a constant),
/// where N_i says whether cell i holds a place and φR is a hard exclusion: two places closer than
/// the neighbourhood radius have probability 0.
///
/// The sampler is an exact systematic-scan Gibbs sampler of that posterior, run on several
/// threads; its result depends on the seed only, not on the number of threads. How it works and
/// why it is fast: docs/design/topology.md.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>
#include "qaview/core/validation.hpp"

#include <Eigen/Core>

#include "qaview/core/progress.hpp"
#include "qaview/topology/distance_fields.hpp"
#include "qaview/topology/potentials.hpp"

namespace qaview::topology {

/// Options of the place sampler. Defaults are the paper's / original system's values.
struct GibbsOptions {
  PotentialOptions potentials;  ///< φO, φV, φC parameters
  SkeletonOptions skeleton;     ///< Voronoi skeleton for φC
  /// φR: minimum distance between places, metres, in (0, 100] and 1 to 200 cells of the map
  /// (checked by sample_places() against the map's resolution).
  double neighbourhood_radius_m = 1.0;
  double empty_potential = 0.01;  ///< φ0 = φ(N_i = 0), in [1e-9, 1] (the original's scoring constant)
  int sweeps = 100;               ///< Gibbs sweeps over the candidate cells, in [1, 10^6]
  int burn_in = 10;               ///< first sweeps not considered for the best sample, in [0, sweeps)
  std::uint64_t seed = 1;         ///< random seed; same seed → same places
  /// Robot start position, map-frame metres: only the free space connected to it gets places.
  /// Unset: the free-space component with the most candidate cells.
  std::optional<Eigen::Vector2d> start_point;
  int threads = 0;  ///< worker threads for the sweeps, >= 0 (0 = all cores); does not change the result

  /// std::nullopt when valid, else the field at fault and why.
  Validation validate() const;
};

/// Reads the original system's parameter file (e.g. real-floor4-topo-params.yaml) over `base`:
/// `min_obstacle_dist` → r, `optimal_view_dist` → d_V, `min_voronoi_dist` → skeleton
/// min_voronoi_dist_m, `obstacle_cost_scaling` → α, `view_cost_scaling` → β,
/// `center_cost_scaling` → γ; qaview's own keys `neighbourhood_radius`, `empty_potential`,
/// `sweeps`, `burn_in`, `seed`, `min_spur_length` are read too. The original's
/// `*_cost_weight` keys are accepted and ignored (the paper's φG has no weights). Unknown keys,
/// non-numbers and out-of-range values throw FormatError naming the file and key.
GibbsOptions load_gibbs_params(const std::filesystem::path& path, GibbsOptions base = {});

/// The sampler's outcome.
struct SampleResult {
  /// Cells (row-major index, cy = 0 first) of the best sample's places, ascending.
  std::vector<std::size_t> places;
  /// Log-posterior of the best sample relative to the empty map: Σ_places log(φG_i / φ0).
  double log_posterior = 0;
  int best_sweep = -1;                      ///< sweep (0-based) that produced the best sample
  std::vector<double> log_posterior_trace;  ///< log-posterior after each sweep
  std::size_t candidate_cells = 0;          ///< cells swept (φG > 0 and in the seed's free space)
};

/// The cells that may hold a place: φG > 0 and inside the free-space component (4-connected free
/// cells) of `options.start_point`, or of the component with the most such cells when unset.
/// Throws InvalidArgument naming `GibbsOptions::start_point` when the seed is outside the map, on
/// a non-free cell, or its free space has no cell with φG > 0, and naming
/// `PotentialOptions::robot_radius_m` when no free cell of the map is farther than r from obstacles.
std::vector<std::uint8_t> candidate_region(const DistanceFields& fields, const PotentialMaps& potentials,
                                           const GibbsOptions& options);

/// Runs the Gibbs sampler on the candidate cells (`region`, non-zero = candidate; must have φG > 0)
/// and returns the best sample. Reports ("sampling", fraction) after each sweep; throws Cancelled
/// when `progress` asks to stop, InvalidArgument naming the field of invalid options.
SampleResult sample_places(const PotentialMaps& potentials, const std::vector<std::uint8_t>& region,
                           const GibbsOptions& options, const Progress& progress = {});

/// Log-posterior of a set of place cells relative to the empty map, computed from scratch:
/// Σ log(φG_i / φ0), or -inf when two places are closer than the radius or a place has φG = 0.
double log_posterior(const PotentialMaps& potentials, const std::vector<std::size_t>& places,
                     const GibbsOptions& options);

}  // namespace qaview::topology
