// The Gibbs sampler of the places: candidate region, tiled parallel sweeps, best-sample tracking.

#include "qaview/topology/gibbs_sampler.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <bit>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <sstream>
#include <string>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "qaview/core/error.hpp"
#include "topology/detail/buffers.hpp"

namespace qaview::topology {

namespace {

constexpr int kMaxSweeps = 1'000'000;

/// Shortest round-trip text of a number.
std::string got(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

}  // namespace

Validation GibbsOptions::validate() const {
  if (auto why = nested("potentials", potentials.validate())) return why;
  if (auto why = nested("skeleton", skeleton.validate())) return why;
  if (!(neighbourhood_radius_m > 0 && neighbourhood_radius_m <= 100))
    return invalid("neighbourhood_radius_m", "must be in (0, 100] m (got " + got(neighbourhood_radius_m) + ")");
  if (!(empty_potential >= 1e-9 && empty_potential <= 1))
    return invalid("empty_potential",
                   "must be in [1e-9, 1] (the goodness of a place is in [0, 1]; got " + got(empty_potential) + ")");
  if (sweeps <= 0 || sweeps > kMaxSweeps)
    return invalid("sweeps", "must be in [1, 1000000] (got " + std::to_string(sweeps) + ")");
  if (burn_in < 0 || burn_in >= sweeps)
    return invalid("burn_in", "must be in [0, sweeps) (got " + std::to_string(burn_in) + ", sweeps " +
                                  std::to_string(sweeps) + ")");
  if (start_point && !start_point->allFinite()) return invalid("start_point", "must be finite");
  if (threads < 0) return invalid("threads", "must be >= 0 (got " + std::to_string(threads) + ")");
  return std::nullopt;
}

namespace {

void require_valid(const GibbsOptions& o) {
  throw_if_invalid(o.validate(), "GibbsOptions");
}

/// The radius relative to the map's cells: below one cell the φR constraint allows every cell
/// (millions of places), above 200 cells each update touches 10^5 cells.
void require_radius_fits(const GibbsOptions& o, double resolution) {
  const double cells = o.neighbourhood_radius_m / resolution;
  if (!(cells >= 1.0 && cells <= 200.0))
    throw InvalidArgument("GibbsOptions::neighbourhood_radius_m",
                          got(o.neighbourhood_radius_m) + " m is " + got(cells) +
                              " cells of the map; it must be 1 to 200 cells (" + got(resolution) + " to " +
                              got(200 * resolution) + " m at " + got(resolution) + " m per cell)");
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
double uniform(std::mt19937_64& rng) {
  return static_cast<double>(rng() >> 11) * 0x1.0p-53;
}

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
  if (options.start_point) {
    const Eigen::Vector2d p = *options.start_point;
    char buf[96];
    std::snprintf(buf, sizeof buf, "(%g, %g)", p.x(), p.y());
    const std::string at = buf;
    const Eigen::Vector2i c = g.world_to_cell(p);
    if (!g.contains(c.x(), c.y())) throw InvalidArgument("GibbsOptions::start_point", at + " is outside the map");
    const std::size_t i = g.index(c.x(), c.y());
    if (fields.obstacle[i])
      throw InvalidArgument("GibbsOptions::start_point", at + " is on an occupied or unknown cell");
    chosen = label[i];
    if (candidates_of[static_cast<std::size_t>(chosen)] == 0)
      throw InvalidArgument("GibbsOptions::start_point", "no cell of the free space connected to " + at +
                                                             " is farther than " + std::to_string(r) +
                                                             " m from obstacles (goodness is 0 everywhere there)");
  } else {
    chosen =
        static_cast<std::int32_t>(std::max_element(candidates_of.begin(), candidates_of.end()) - candidates_of.begin());
  }
  std::vector<std::uint8_t> region = detail::make_buffer<std::uint8_t>(n);
  for (std::size_t i = 0; i < n; ++i) region[i] = (label[i] == chosen && potentials.goodness[i] > 0) ? 1 : 0;
  return region;
}

double log_posterior(const PotentialMaps& potentials, const std::vector<std::size_t>& places,
                     const GibbsOptions& options) {
  require_valid(options);
  const world::MapGeometry& g = potentials.geometry;
  const double r2 = std::pow(options.neighbourhood_radius_m / g.resolution, 2) - 1e-6;
  double sum = 0;
  for (std::size_t a = 0; a < places.size(); ++a) {
    const double phi = potentials.goodness.at(places[a]);
    if (!(phi > 0)) return -std::numeric_limits<double>::infinity();
    sum += std::log(phi / options.empty_potential);
    const auto ax = static_cast<double>(places[a] % std::size_t(g.width)),
               ay = static_cast<double>(places[a] / std::size_t(g.width));
    for (std::size_t b = a + 1; b < places.size(); ++b) {
      const auto bx = static_cast<double>(places[b] % std::size_t(g.width)),
                 by = static_cast<double>(places[b] / std::size_t(g.width));
      if ((ax - bx) * (ax - bx) + (ay - by) * (ay - by) < r2) return -std::numeric_limits<double>::infinity();
    }
  }
  return sum;
}

namespace {

/// The sampler's state: candidates grouped by tile, counts of places within the radius on a grid
/// padded by the radius so that the neighbourhood offsets never leave it, and the set of
/// "active" candidates (a place, or no place within the radius). A visit to an inactive cell is a
/// no-op of the exact Gibbs sweep (its conditional is P(N = 1) = 0 and it draws no random
/// number), so a sweep visits only the active cells, in the same order, and gives the same chain.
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
    candidate_of_ = detail::make_buffer<std::int32_t>(pw_ * ph, -1);
    for (const auto& d : hood) offsets_.push_back(std::ptrdiff_t(d.y()) * std::ptrdiff_t(pw_) + d.x());

    // Tiles of side >= 2 × radius (+2) so that same-colour tiles' neighbourhoods never overlap.
    // Each tile's candidates start on a 64-bit word of the active set (unused slots stay inactive).
    const int side = std::max(2 * pad_ + 2, 32);
    const int tx = (g.width + side - 1) / side, ty = (g.height + side - 1) / side;
    for (int colour = 0; colour < 4; ++colour) {
      for (int j = colour / 2; j < ty; j += 2) {
        for (int i = colour % 2; i < tx; i += 2) {
          Tile t;
          t.begin = padded_.size();
          for (int y = j * side; y < std::min(g.height, (j + 1) * side); ++y)
            for (int x = i * side; x < std::min(g.width, (i + 1) * side); ++x) {
              const std::size_t c = g.index(x, y);
              if (!region[c]) continue;
              const double phi = potentials.goodness[c];
              if (!(phi > 0)) throw InvalidArgument("region", "contains a cell with goodness 0");
              const std::size_t pc = (std::size_t(y) + std::size_t(pad_)) * pw_ + std::size_t(x) + std::size_t(pad_);
              if (padded_.size() >= std::size_t(std::numeric_limits<std::int32_t>::max()))
                throw InvalidArgument("region", "too many candidate cells");
              candidate_of_[pc] = static_cast<std::int32_t>(padded_.size());
              padded_.push_back(pc);
              prob_.push_back(phi / (phi + o.empty_potential));
              gain_.push_back(std::log(phi / o.empty_potential));
            }
          t.end = padded_.size();
          if (t.end == t.begin) continue;
          candidates_ += t.end - t.begin;
          while (padded_.size() % 64) {  // padding slots: never active
            padded_.push_back(0);
            prob_.push_back(0);
            gain_.push_back(0);
          }
          t.rng.seed(splitmix64(o.seed ^ splitmix64(std::uint64_t(j) * std::uint64_t(tx) + std::uint64_t(i))));
          tiles_.push_back(std::move(t));
        }
      }
      colour_end_[std::size_t(colour)] = tiles_.size();
    }
    state_.assign(padded_.size(), 0);
    active_.assign(padded_.size() / 64, 0);
    for (const Tile& t : tiles_)  // empty map: every candidate is active
      for (std::size_t k = t.begin; k < t.end; ++k) active_[k / 64] |= std::uint64_t{1} << (k % 64);
    g_ = g;
  }

  std::size_t candidates() const { return candidates_; }
  double log_posterior() const { return log_posterior_; }

  /// One sweep: the four colours in turn, the tiles of a colour in parallel.
  void sweep(tbb::task_arena& arena) {
    std::size_t begin = 0;
    for (int colour = 0; colour < 4; ++colour) {
      const std::size_t end = colour_end_[std::size_t(colour)];
      arena.execute([&] {
        tbb::parallel_for(tbb::blocked_range<std::size_t>(begin, end, 1),
                          [&](const tbb::blocked_range<std::size_t>& r) {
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
      if (state[k]) {
        const std::size_t y = padded_[k] / pw_ - std::size_t(pad_), x = padded_[k] % pw_ - std::size_t(pad_);
        out.push_back(y * std::size_t(g_.width) + x);
      }
    std::sort(out.begin(), out.end());
    return out;
  }

private:
  struct Tile {
    std::size_t begin = 0, end = 0;  ///< candidate range; begin is a multiple of 64
    std::mt19937_64 rng;
    double delta = 0;
  };

  /// Active-set words are shared by neighbouring tiles of other colours, whose bits a tile's
  /// changes may flip while another tile of its colour flips other bits of the same word.
  void set_active(std::size_t k, bool on) {
    std::atomic_ref<std::uint64_t> word(active_[k / 64]);
    const std::uint64_t bit = std::uint64_t{1} << (k % 64);
    if (on)
      word.fetch_or(bit, std::memory_order_relaxed);
    else
      word.fetch_and(~bit, std::memory_order_relaxed);
  }

  /// Adds `by` (±1) place at padded cell `pc` to the counts, keeping the active set.
  void add(std::size_t pc, int by) {
    std::uint8_t* base = counts_.data() + pc;
    const std::int32_t* cand = candidate_of_.data() + pc;
    for (const std::ptrdiff_t d : offsets_) {
      const auto c = static_cast<std::uint8_t>(base[d] + by);
      base[d] = c;
      const std::int32_t k = cand[d];
      if (k < 0) continue;
      if (by > 0 && c == 1 && !state_[std::size_t(k)]) set_active(std::size_t(k), false);
      if (by < 0 && c == 0) set_active(std::size_t(k), true);
    }
  }

  void sweep_tile(Tile& t) {
    const std::size_t w_end = (t.end + 63) / 64;
    for (std::size_t wi = t.begin / 64; wi < w_end; ++wi) {
      std::uint64_t bits = std::atomic_ref<std::uint64_t>(active_[wi]).load(std::memory_order_relaxed);
      while (bits) {
        const int b = std::countr_zero(bits);
        bits &= bits - 1;
        const std::size_t k = wi * 64 + std::size_t(b);
        const std::size_t pc = padded_[k];
        bool changed = false;
        if (state_[k]) {
          // The configuration is valid, so no other place is within the radius.
          if (uniform(t.rng) >= prob_[k]) {
            state_[k] = 0;
            add(pc, -1);
            t.delta -= gain_[k];
            changed = true;
          }
        } else if (counts_[pc] == 0 && uniform(t.rng) < prob_[k]) {
          state_[k] = 1;
          add(pc, +1);
          t.delta += gain_[k];
          changed = true;
        }
        if (changed && b < 63) {  // later cells of this word may have changed state
          const std::uint64_t now = std::atomic_ref<std::uint64_t>(active_[wi]).load(std::memory_order_relaxed);
          bits = now & (~std::uint64_t{0} << (b + 1));
        }
      }
    }
  }

  world::MapGeometry g_;
  int pad_ = 0;
  std::size_t pw_ = 0;
  std::size_t candidates_ = 0;
  std::vector<std::uint8_t> counts_;
  std::vector<std::int32_t> candidate_of_;  ///< candidate index of each padded cell, -1 for none
  std::vector<std::ptrdiff_t> offsets_;
  std::vector<Tile> tiles_;
  std::array<std::size_t, 4> colour_end_{};
  std::vector<std::size_t> padded_;
  std::vector<double> prob_, gain_;
  std::vector<std::uint8_t> state_;
  std::vector<std::uint64_t> active_;  ///< bit k: candidate k is a place or has no place within the radius
  double log_posterior_ = 0;
};

}  // namespace

SampleResult sample_places(const PotentialMaps& potentials, const std::vector<std::uint8_t>& region,
                           const GibbsOptions& options, const Progress& progress) {
  require_valid(options);
  require_radius_fits(options, potentials.geometry.resolution);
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
