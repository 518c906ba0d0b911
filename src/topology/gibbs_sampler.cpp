// The Gibbs sampler of the places: candidate region, tiled parallel sweeps, best-sample tracking.

#include "qaview/topology/gibbs_sampler.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "qaview/core/error.hpp"
#include "topology/detail/buffers.hpp"
#include "topology/detail/validation.hpp"

namespace qaview::topology {

std::string GibbsOptions::validate() const {
  if (std::string why = potentials.validate(); !why.empty()) return why;
  if (std::string why = skeleton.validate(); !why.empty()) return why;
  if (!std::isfinite(neighbourhood_radius_m) || neighbourhood_radius_m <= 0)
    return "GibbsOptions::neighbourhood_radius_m: must be finite and > 0 (got " + std::to_string(neighbourhood_radius_m) + ")";
  if (!std::isfinite(empty_potential) || empty_potential <= 0)
    return "GibbsOptions::empty_potential: must be finite and > 0 (got " + std::to_string(empty_potential) + ")";
  if (sweeps <= 0) return "GibbsOptions::sweeps: must be > 0 (got " + std::to_string(sweeps) + ")";
  if (burn_in < 0 || burn_in >= sweeps)
    return "GibbsOptions::burn_in: must be in [0, sweeps) (got " + std::to_string(burn_in) + ", sweeps " +
           std::to_string(sweeps) + ")";
  if (seed_point && !seed_point->allFinite()) return "GibbsOptions::seed_point: must be finite";
  if (threads < 0) return "GibbsOptions::threads: must be >= 0 (got " + std::to_string(threads) + ")";
  return {};
}

namespace {

void require_valid(const GibbsOptions& o) {
  detail::throw_if_invalid(o.validate());
}

/// Offsets (dx, dy) of the cells closer than the radius (the φR neighbourhood, centre included).
std::vector<Eigen::Vector2i> neighbourhood(double radius_m, double resolution) {
  const double r = radius_m / resolution;
  const double r2 = r * r - 1e-6;  // a place exactly at the radius is allowed
  const int k = static_cast<int>(std::ceil(r));
  std::vector<Eigen::Vector2i> out;
  for (int dy = -k; dy <= k; ++dy)
    for (int dx = -k; dx <= k; ++dx)
      if (double(dx) * dx + double(dy) * dy < r2) out.emplace_back(dx, dy);
  return out;
}

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

/// Uniform double in [0, 1) from 53 random bits.
double uniform(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

}  // namespace

std::vector<std::uint8_t> candidate_region(const DistanceFields& fields, const PotentialMaps& potentials,
                                           const GibbsOptions& options) {
  require_valid(options);
  const world::MapGeometry& g = fields.geometry;
  const std::size_t n = g.size();
  if (potentials.goodness.size() != n || fields.obstacle.size() != n)
    throw InvalidArgument("potentials", "potential maps do not match the distance fields");
  // Label the 4-connected components of the free space and count their candidate cells.
  std::vector<std::int32_t> label = detail::make_buffer<std::int32_t>(n, -1);
  std::vector<std::size_t> candidates_of;
  std::vector<std::size_t> stack;
  const std::size_t w = static_cast<std::size_t>(g.width);
  for (std::size_t start = 0; start < n; ++start) {
    if (fields.obstacle[start] || label[start] >= 0) continue;
    const auto id = static_cast<std::int32_t>(candidates_of.size());
    std::size_t count = 0;
    label[start] = id;
    stack.assign(1, start);
    while (!stack.empty()) {
      const std::size_t i = stack.back();
      stack.pop_back();
      if (potentials.goodness[i] > 0) ++count;
      const std::size_t x = i % w;
      const auto visit = [&](std::size_t j) {
        if (!fields.obstacle[j] && label[j] < 0) {
          label[j] = id;
          stack.push_back(j);
        }
      };
      if (x > 0) visit(i - 1);
      if (x + 1 < w) visit(i + 1);
      if (i >= w) visit(i - w);
      if (i + w < n) visit(i + w);
    }
    candidates_of.push_back(count);
  }
  const double r = options.potentials.robot_radius_m;
  if (std::all_of(candidates_of.begin(), candidates_of.end(), [](std::size_t c) { return c == 0; }))
    throw InvalidArgument("PotentialOptions::robot_radius_m",
                          "no free cell of the map is farther than " + std::to_string(r) + " m from obstacles");
  std::int32_t chosen = 0;
  if (options.seed_point) {
    const Eigen::Vector2d p = *options.seed_point;
    char buf[96];
    std::snprintf(buf, sizeof buf, "(%g, %g)", p.x(), p.y());
    const std::string at = buf;
    const Eigen::Vector2i c = g.world_to_cell(p);
    if (!g.contains(c.x(), c.y())) throw InvalidArgument("GibbsOptions::seed_point", at + " is outside the map");
    const std::size_t i = g.index(c.x(), c.y());
    if (fields.obstacle[i]) throw InvalidArgument("GibbsOptions::seed_point", at + " is on an occupied or unknown cell");
    chosen = label[i];
    if (candidates_of[static_cast<std::size_t>(chosen)] == 0)
      throw InvalidArgument("GibbsOptions::seed_point", "no cell of the free space connected to " + at +
                                                            " is farther than " + std::to_string(r) +
                                                            " m from obstacles (goodness is 0 everywhere there)");
  } else {
    chosen = static_cast<std::int32_t>(std::max_element(candidates_of.begin(), candidates_of.end()) - candidates_of.begin());
  }
  std::vector<std::uint8_t> region = detail::make_buffer<std::uint8_t>(n);
  for (std::size_t i = 0; i < n; ++i) region[i] = (label[i] == chosen && potentials.goodness[i] > 0) ? 1 : 0;
  return region;
}

double log_posterior(const PotentialMaps& potentials, const std::vector<std::size_t>& places, const GibbsOptions& options) {
  require_valid(options);
  const world::MapGeometry& g = potentials.geometry;
  const double r2 = std::pow(options.neighbourhood_radius_m / g.resolution, 2) - 1e-6;
  double sum = 0;
  for (std::size_t a = 0; a < places.size(); ++a) {
    const double phi = potentials.goodness.at(places[a]);
    if (!(phi > 0)) return -std::numeric_limits<double>::infinity();
    sum += std::log(phi / options.empty_potential);
    const auto ax = static_cast<double>(places[a] % std::size_t(g.width)), ay = static_cast<double>(places[a] / std::size_t(g.width));
    for (std::size_t b = a + 1; b < places.size(); ++b) {
      const auto bx = static_cast<double>(places[b] % std::size_t(g.width)), by = static_cast<double>(places[b] / std::size_t(g.width));
      if ((ax - bx) * (ax - bx) + (ay - by) * (ay - by) < r2) return -std::numeric_limits<double>::infinity();
    }
  }
  return sum;
}

namespace {

/// The sampler's state: candidates grouped by tile, counts of places within the radius on a grid
/// padded by the radius so that the neighbourhood offsets never leave it.
class Chain {
public:
  Chain(const PotentialMaps& potentials, const std::vector<std::uint8_t>& region, const GibbsOptions& o) {
    const world::MapGeometry& g = potentials.geometry;
    const auto hood = neighbourhood(o.neighbourhood_radius_m, g.resolution);
    pad_ = 0;
    for (const auto& d : hood) pad_ = std::max(pad_, std::max(std::abs(d.x()), std::abs(d.y())));
    pw_ = static_cast<std::size_t>(g.width) + 2 * std::size_t(pad_);
    const std::size_t ph = static_cast<std::size_t>(g.height) + 2 * std::size_t(pad_);
    counts_ = detail::make_buffer<std::uint8_t>(pw_ * ph);
    for (const auto& d : hood) offsets_.push_back(std::ptrdiff_t(d.y()) * std::ptrdiff_t(pw_) + d.x());

    // Tiles of side >= 2 × radius (+1) so that same-colour tiles' neighbourhoods never overlap.
    const int side = std::max(2 * pad_ + 2, 32);
    const int tx = (g.width + side - 1) / side, ty = (g.height + side - 1) / side;
    for (int colour = 0; colour < 4; ++colour) {
      for (int j = colour / 2; j < ty; j += 2) {
        for (int i = colour % 2; i < tx; i += 2) {
          Tile t;
          t.begin = cell_.size();
          for (int y = j * side; y < std::min(g.height, (j + 1) * side); ++y)
            for (int x = i * side; x < std::min(g.width, (i + 1) * side); ++x) {
              const std::size_t c = g.index(x, y);
              if (!region[c]) continue;
              const double phi = potentials.goodness[c];
              if (!(phi > 0)) throw InvalidArgument("region", "contains a cell with goodness 0");
              cell_.push_back(c);
              padded_.push_back((std::size_t(y) + std::size_t(pad_)) * pw_ + std::size_t(x) + std::size_t(pad_));
              prob_.push_back(phi / (phi + o.empty_potential));
              gain_.push_back(std::log(phi / o.empty_potential));
            }
          t.end = cell_.size();
          if (t.end == t.begin) continue;
          t.rng.seed(splitmix64(o.seed ^ splitmix64(std::uint64_t(j) * std::uint64_t(tx) + std::uint64_t(i))));
          tiles_.push_back(std::move(t));
        }
      }
      colour_end_[std::size_t(colour)] = tiles_.size();
    }
    state_.assign(cell_.size(), 0);
  }

  std::size_t candidates() const { return cell_.size(); }
  double log_posterior() const { return log_posterior_; }

  /// One sweep: the four colours in turn, the tiles of a colour in parallel.
  void sweep(tbb::task_arena& arena) {
    std::size_t begin = 0;
    for (int colour = 0; colour < 4; ++colour) {
      const std::size_t end = colour_end_[std::size_t(colour)];
      arena.execute([&] {
        tbb::parallel_for(tbb::blocked_range<std::size_t>(begin, end, 1), [&](const tbb::blocked_range<std::size_t>& r) {
          for (std::size_t t = r.begin(); t < r.end(); ++t) sweep_tile(tiles_[t]);
        });
      });
      for (std::size_t t = begin; t < end; ++t) {  // fixed order: the sum does not depend on threads
        log_posterior_ += tiles_[t].delta;
        tiles_[t].delta = 0;
      }
      begin = end;
    }
  }

  std::vector<std::uint8_t> state() const { return state_; }
  std::vector<std::size_t> places(const std::vector<std::uint8_t>& state) const {
    std::vector<std::size_t> out;
    for (std::size_t k = 0; k < state.size(); ++k)
      if (state[k]) out.push_back(cell_[k]);
    std::sort(out.begin(), out.end());
    return out;
  }

private:
  struct Tile {
    std::size_t begin = 0, end = 0;
    std::mt19937_64 rng;
    double delta = 0;
  };

  void add(std::size_t padded, int by) {
    std::uint8_t* base = counts_.data() + padded;
    for (const std::ptrdiff_t d : offsets_) base[d] = static_cast<std::uint8_t>(base[d] + by);
  }

  void sweep_tile(Tile& t) {
    for (std::size_t k = t.begin; k < t.end; ++k) {
      const std::size_t pc = padded_[k];
      if (state_[k]) {
        // The configuration is valid, so no other place is within the radius.
        if (uniform(t.rng) >= prob_[k]) {
          state_[k] = 0;
          add(pc, -1);
          t.delta -= gain_[k];
        }
      } else if (counts_[pc] == 0 && uniform(t.rng) < prob_[k]) {
        state_[k] = 1;
        add(pc, +1);
        t.delta += gain_[k];
      }
    }
  }

  int pad_ = 0;
  std::size_t pw_ = 0;
  std::vector<std::uint8_t> counts_;
  std::vector<std::ptrdiff_t> offsets_;
  std::vector<Tile> tiles_;
  std::array<std::size_t, 4> colour_end_{};
  std::vector<std::size_t> cell_, padded_;
  std::vector<double> prob_, gain_;
  std::vector<std::uint8_t> state_;
  double log_posterior_ = 0;
};

}  // namespace

SampleResult sample_places(const PotentialMaps& potentials, const std::vector<std::uint8_t>& region,
                           const GibbsOptions& options, const Progress& progress) {
  require_valid(options);
  if (region.size() != potentials.geometry.size() || potentials.goodness.size() != region.size())
    throw InvalidArgument("region", "size does not match the potential maps");
  Chain chain(potentials, region, options);
  tbb::task_arena arena(options.threads > 0 ? options.threads : tbb::task_arena::automatic);
  SampleResult result;
  result.candidate_cells = chain.candidates();
  result.log_posterior = -std::numeric_limits<double>::infinity();
  std::vector<std::uint8_t> best;
  for (int s = 0; s < options.sweeps; ++s) {
    progress.throw_if_cancelled();
    chain.sweep(arena);
    result.log_posterior_trace.push_back(chain.log_posterior());
    if (s >= options.burn_in && chain.log_posterior() > result.log_posterior) {
      result.log_posterior = chain.log_posterior();
      result.best_sweep = s;
      best = chain.state();
    }
    progress("sampling", double(s + 1) / options.sweeps);
  }
  result.places = chain.places(best);
  return result;
}

}  // namespace qaview::topology
