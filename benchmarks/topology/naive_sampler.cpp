// The naive reference sampler (see naive_sampler.hpp).

#include "naive_sampler.hpp"

#include <cmath>
#include <limits>
#include <random>

#include "qaview/core/stopwatch.hpp"

namespace qaview::bench {

NaiveResult naive_sample(const topology::PotentialMaps& potentials, const std::vector<std::uint8_t>& region,
                         const topology::GibbsOptions& options, int sweeps) {
  const world::MapGeometry& g = potentials.geometry;
  const int w = g.width, h = g.height;
  const double r = options.neighbourhood_radius_m / g.resolution;
  const double r2 = r * r - 1e-6;
  const int k = static_cast<int>(std::ceil(r));
  const double log_empty = std::log(options.empty_potential);
  std::vector<std::uint8_t> n(g.size(), 0);
  std::mt19937_64 rng(options.seed);
  NaiveResult result;
  result.log_posterior = -std::numeric_limits<double>::infinity();
  // Number of places other than (x, y) closer than the radius, by a full window scan.
  const auto neighbours = [&](int x, int y) {
    int count = 0;
    for (int dy = -k; dy <= k; ++dy)
      for (int dx = -k; dx <= k; ++dx) {
        const int nx = x + dx, ny = y + dy;
        if ((dx == 0 && dy == 0) || nx < 0 || ny < 0 || nx >= w || ny >= h) continue;
        if (n[g.index(nx, ny)] && double(dx) * dx + double(dy) * dy < r2) ++count;
      }
    return count;
  };
  const Stopwatch sweeping;
  for (int s = 0; s < sweeps; ++s) {
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const std::size_t i = g.index(x, y);
        const double phi = region[i] ? potentials.goodness[i] : 0.0;
        const double p = neighbours(x, y) > 0 ? 0.0 : phi / (phi + options.empty_potential);
        const double u = static_cast<double>(rng() >> 11) * 0x1.0p-53;
        n[i] = u < p ? 1 : 0;
      }
    // The full log-posterior: every cell's potential and every place's φR.
    double log_post = 0;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const std::size_t i = g.index(x, y);
        if (!n[i]) continue;
        if (neighbours(x, y) > 0) log_post = -std::numeric_limits<double>::infinity();
        log_post += std::log(potentials.goodness[i]) - log_empty;
      }
    if (s >= std::min(options.burn_in, sweeps - 1) && log_post > result.log_posterior) {
      result.log_posterior = log_post;
      result.places.clear();
      for (std::size_t i = 0; i < n.size(); ++i)
        if (n[i]) result.places.push_back(i);
    }
  }
  result.seconds_per_sweep = sweeping.seconds() / sweeps;
  return result;
}

}  // namespace qaview::bench
