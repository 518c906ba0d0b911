#pragma once
// The naive reference Gibbs sampler, written as the paper describes it and as the original system
// implemented it: every sweep visits every cell of the map (occupied and unknown included), scans
// its whole (2k+1) × (2k+1) neighbourhood (41 × 41 for a 1 m radius at 0.05 m) for places, samples
// the cell, and recomputes the full log-posterior after the sweep. It samples the same model as
// the library (same candidate cells and conditional φG / (φG + φ0)), so it is the speed baseline.

#include <cstdint>
#include <vector>

#include "qaview/topology/gibbs_sampler.hpp"

namespace qaview::bench {

struct NaiveResult {
  std::vector<std::size_t> places;  ///< best sample's place cells, ascending
  double log_posterior = 0;         ///< relative to the empty map (as the library's)
  double seconds_per_sweep = 0;     ///< mean over the sweeps (sampling + full posterior)
};

NaiveResult naive_sample(const topology::PotentialMaps& potentials, const std::vector<std::uint8_t>& region,
                         const topology::GibbsOptions& options, int sweeps);

}  // namespace qaview::bench
