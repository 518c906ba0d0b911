// Exact Euclidean distance transforms (Felzenszwalb–Huttenlocher), the Voronoi skeleton of the
// free space from the nearest-obstacle transform, and the distance to the skeleton.

#include "qaview/topology/distance_fields.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "qaview/core/error.hpp"
#include "topology/detail/buffers.hpp"

namespace qaview::topology {

Validation SkeletonOptions::validate() const {
  if (!(min_voronoi_dist_m >= 0 && min_voronoi_dist_m <= 100))
    return invalid("min_voronoi_dist_m", "must be in [0, 100] m (got " + std::to_string(min_voronoi_dist_m) + ")");
  if (!(min_spur_length_m >= 0 && min_spur_length_m <= 100))
    return invalid("min_spur_length_m", "must be in [0, 100] m (got " + std::to_string(min_spur_length_m) + ")");
  return std::nullopt;
}

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr std::int32_t kNone = std::numeric_limits<std::int32_t>::min();

/// Lower envelope of the parabolas (q - p)² + f(p) for the finite f(p), p in [lo, hi], evaluated
/// at q in [0, n). `v` and `z` are scratch of size hi - lo + 2.
template <class F>
void lower_envelope(int lo, int hi, const F& f, int n, double* d, std::int32_t* arg, std::vector<int>& v,
                    std::vector<double>& z) {
  int k = -1;
  for (int q = lo; q <= hi; ++q) {
    const double fq = f(q);
    if (fq == kInf) continue;
    if (k < 0) {
      k = 0;
      v[0] = q;
      z[0] = -kInf;
      z[1] = kInf;
      continue;
    }
    double s;
    for (;;) {  // z[0] = -inf, so k never drops below 0
      const int p = v[static_cast<std::size_t>(k)];
      s = ((fq + double(q) * q) - (f(p) + double(p) * p)) / (2.0 * (q - p));
      if (s > z[static_cast<std::size_t>(k)]) break;
      --k;
    }
    ++k;
    v[static_cast<std::size_t>(k)] = q;
    z[static_cast<std::size_t>(k)] = s;
    z[static_cast<std::size_t>(k) + 1] = kInf;
  }
  if (k < 0) {
    for (int q = 0; q < n; ++q) {
      d[q] = kInf;
      arg[q] = kNone;
    }
    return;
  }
  int j = 0;
  for (int q = 0; q < n; ++q) {
    while (z[static_cast<std::size_t>(j) + 1] < q) ++j;
    const int p = v[static_cast<std::size_t>(j)];
    d[q] = double(q - p) * (q - p) + f(p);
    arg[q] = p;
  }
}

}  // namespace

namespace {

/// Outputs of edt(): any may be null.
struct EdtOutputs {
  double* squared = nullptr;  ///< squared distance, cells²
  float* metres = nullptr;    ///< distance × resolution
  double resolution = 1;
  std::int32_t* nearest_x = nullptr;
};

/// The separable exact EDT. On return `row_of` holds the nearest site's row (the feature
/// transform's y) when `out.nearest_x` is set, else the per-column nearest rows. Checks `progress`
/// for a cancel every block of rows (a 2000 x 2000 map takes some 0.3 s under the sanitizers).
void edt(int width, int height, const std::vector<std::uint8_t>& sites, bool border_is_site, const EdtOutputs& out,
         std::vector<std::int32_t>& row_of, const Progress& progress = {}) {
  const std::size_t w = static_cast<std::size_t>(width);
  const std::size_t n = sites.size();
  // Pass 1, along columns: for a binary input the 1D transform is the distance to the nearest site
  // above or below, found by one upward and one downward scan over whole rows (cache friendly).
  detail::assign_buffer(row_of, n, kNone);
  {
    std::vector<std::int32_t> last(w, border_is_site ? -1 : kNone);
    for (int y = 0; y < height; ++y) {
      if (y % 256 == 0) progress.throw_if_cancelled();
      const std::size_t base = static_cast<std::size_t>(y) * w;
      for (std::size_t x = 0; x < w; ++x) {
        if (sites[base + x]) last[x] = y;
        row_of[base + x] = last[x];
      }
    }
    std::fill(last.begin(), last.end(), border_is_site ? height : kNone);
    for (int y = height - 1; y >= 0; --y) {
      const std::size_t base = static_cast<std::size_t>(y) * w;
      for (std::size_t x = 0; x < w; ++x) {
        if (sites[base + x]) last[x] = y;
        const std::int32_t below = row_of[base + x];
        const std::int32_t above = last[x];
        if (above == kNone) continue;
        if (below == kNone || std::int64_t(above) - y < std::int64_t(y) - below) row_of[base + x] = above;
      }
    }
  }
  // Pass 2, along rows: the lower envelope of parabolas rooted at each column's 1D distance.
  // A row reads and rewrites only its own part of row_of, so rows run in parallel.
  const int lo = border_is_site ? -1 : 0;
  const int hi = border_is_site ? width : width - 1;
  tbb::parallel_for(tbb::blocked_range<int>(0, height, 16), [&](const tbb::blocked_range<int>& rows) {
    progress.throw_if_cancelled();  // TBB cancels the other blocks and rethrows in the caller
    std::vector<int> v(w + 3);
    std::vector<double> z(w + 4);
    std::vector<double> g(w + 2);  // g[x + 1]: squared 1D distance of column x; g[0], g[w + 1]: the border
    std::vector<double> d(w);
    std::vector<std::int32_t> arg(w), ny(w);
    for (int y = rows.begin(); y < rows.end(); ++y) {
      const std::size_t base = static_cast<std::size_t>(y) * w;
      g[0] = g[w + 1] = 0.0;
      for (std::size_t x = 0; x < w; ++x) {
        const std::int32_t r = row_of[base + x];
        g[x + 1] = r == kNone ? kInf : double(r - y) * (r - y);
      }
      const double* gp = g.data() + 1;
      lower_envelope(
          lo, hi, [gp](int x) { return gp[x]; }, width, d.data(), arg.data(), v, z);
      if (out.squared) std::copy(d.begin(), d.end(), out.squared + base);
      if (out.metres)
        for (std::size_t x = 0; x < w; ++x) out.metres[base + x] = static_cast<float>(std::sqrt(d[x]) * out.resolution);
      if (!out.nearest_x) continue;
      for (std::size_t x = 0; x < w; ++x) {
        const std::int32_t sx = arg[x];
        out.nearest_x[base + x] = sx;
        ny[x] = sx == kNone ? kNone : (sx < 0 || sx >= width) ? y : row_of[base + static_cast<std::size_t>(sx)];
      }
      std::copy(ny.begin(), ny.end(), row_of.begin() + static_cast<std::ptrdiff_t>(base));
    }
  });
}

void check_sizes(int width, int height, const std::vector<std::uint8_t>& sites) {
  if (width < 0 || height < 0 || sites.size() != static_cast<std::size_t>(width) * static_cast<std::size_t>(height))
    throw InvalidArgument("sites", "size " + std::to_string(sites.size()) + " does not match " + std::to_string(width) +
                                       " x " + std::to_string(height));
}

}  // namespace

SquaredDistanceTransform squared_distance_transform(int width, int height, const std::vector<std::uint8_t>& sites,
                                                    bool border_is_site, bool with_nearest) {
  check_sizes(width, height, sites);
  SquaredDistanceTransform out;
  const std::size_t n = sites.size();
  detail::assign_buffer(out.squared_distance, n, kInf);
  if (with_nearest) detail::assign_buffer(out.nearest_x, n, kNone);
  if (n == 0) return out;
  std::vector<std::int32_t> rows;
  edt(width, height, sites, border_is_site,
      {out.squared_distance.data(), nullptr, 1, with_nearest ? out.nearest_x.data() : nullptr}, rows);
  if (with_nearest) out.nearest_y = std::move(rows);
  return out;
}

namespace {

/// The 8 neighbours in the cyclic order P2..P9 of Zhang–Suen: N, NE, E, SE, S, SW, W, NW
/// (N is +y, the map's up).
constexpr std::array<int, 8> kDx{0, 1, 1, 1, 0, -1, -1, -1};
constexpr std::array<int, 8> kDy{1, 1, 0, -1, -1, -1, 0, 1};

struct Grid {
  int w, h;
  std::vector<std::uint8_t>& m;
  bool at(int x, int y) const {
    return x >= 0 && y >= 0 && x < w && y < h && m[std::size_t(y) * std::size_t(w) + std::size_t(x)];
  }
  std::array<bool, 8> ring(int x, int y) const {
    std::array<bool, 8> r{};
    for (int k = 0; k < 8; ++k) r[std::size_t(k)] = at(x + kDx[std::size_t(k)], y + kDy[std::size_t(k)]);
    return r;
  }
};

int count(const std::array<bool, 8>& r) {
  return static_cast<int>(std::count(r.begin(), r.end(), true));
}
int transitions(const std::array<bool, 8>& r) {
  int t = 0;
  for (std::size_t k = 0; k < 8; ++k) t += (!r[k] && r[(k + 1) % 8]) ? 1 : 0;
  return t;
}

/// Zhang–Suen thinning of the mask, visiting only its set cells.
void thin(Grid g, std::vector<std::size_t>& cells, const Progress& progress) {
  bool changed = true;
  std::vector<std::size_t> remove;
  while (changed) {
    progress.throw_if_cancelled();
    changed = false;
    for (int pass = 0; pass < 2; ++pass) {
      remove.clear();
      for (const std::size_t i : cells) {
        const int x = int(i % std::size_t(g.w)), y = int(i / std::size_t(g.w));
        const auto r = g.ring(x, y);
        const int b = count(r);
        if (b < 2 || b > 6 || transitions(r) != 1) continue;
        // r: 0 N(P2) 1 NE 2 E(P4) 3 SE 4 S(P6) 5 SW 6 W(P8) 7 NW
        const bool ok = pass == 0 ? (!(r[0] && r[2] && r[4]) && !(r[2] && r[4] && r[6]))
                                  : (!(r[0] && r[2] && r[6]) && !(r[0] && r[4] && r[6]));
        if (ok) remove.push_back(i);
      }
      for (const std::size_t i : remove) g.m[i] = 0;
      if (!remove.empty()) {
        changed = true;
        std::erase_if(cells, [&](std::size_t i) { return g.m[i] == 0; });
      }
    }
  }
}

bool is_end(const Grid& g, int x, int y) {
  const auto r = g.ring(x, y);
  return count(r) == 0 || transitions(r) == 1;
}

/// Removes spurs up to `length` cells: erode end points `length` times, then regrow the
/// surviving branches' ends along the original skeleton (Gonzalez & Woods' pruning).
void prune(Grid g, std::vector<std::size_t> cells, int length, const Progress& progress) {
  if (length <= 0) return;
  const std::vector<std::uint8_t> original = g.m;
  std::vector<std::size_t> ends;
  for (int it = 0; it < length; ++it) {
    progress.throw_if_cancelled();
    ends.clear();
    for (const std::size_t i : cells)
      if (is_end(g, int(i % std::size_t(g.w)), int(i / std::size_t(g.w)))) ends.push_back(i);
    if (ends.empty()) break;
    for (const std::size_t i : ends) g.m[i] = 0;
    std::erase_if(cells, [&](std::size_t i) { return g.m[i] == 0; });
  }
  // End points of the pruned skeleton grow back along the original for `length` steps.
  std::vector<std::size_t> frontier;
  for (const std::size_t i : cells)
    if (is_end(g, int(i % std::size_t(g.w)), int(i / std::size_t(g.w)))) frontier.push_back(i);
  std::vector<std::size_t> next;
  for (int it = 0; it < length && !frontier.empty(); ++it) {
    progress.throw_if_cancelled();
    next.clear();
    for (const std::size_t i : frontier) {
      const int x = int(i % std::size_t(g.w)), y = int(i / std::size_t(g.w));
      for (int k = 0; k < 8; ++k) {
        const int nx = x + kDx[std::size_t(k)], ny = y + kDy[std::size_t(k)];
        if (nx < 0 || ny < 0 || nx >= g.w || ny >= g.h) continue;
        const std::size_t j = std::size_t(ny) * std::size_t(g.w) + std::size_t(nx);
        if (original[j] && !g.m[j]) {
          g.m[j] = 1;
          next.push_back(j);
        }
      }
    }
    frontier.swap(next);
  }
}

std::vector<std::uint8_t> obstacle_mask(const world::OccupancyMap& map) {
  const int w = map.width(), h = map.height();
  std::vector<std::uint8_t> obstacle = detail::make_buffer<std::uint8_t>(map.geometry().size());
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      obstacle[std::size_t(y) * std::size_t(w) + std::size_t(x)] = map.state(x, y) == world::CellState::Free ? 0 : 1;
  return obstacle;
}

}  // namespace

std::vector<float> obstacle_distance_field(const world::OccupancyMap& map) {
  const auto obstacle = obstacle_mask(map);
  std::vector<float> d = detail::make_buffer<float>(obstacle.size());
  std::vector<std::int32_t> rows;
  if (!obstacle.empty())
    edt(map.width(), map.height(), obstacle, true, {nullptr, d.data(), map.resolution(), nullptr}, rows);
  return d;
}

DistanceFields compute_distance_fields(const world::OccupancyMap& map, const SkeletonOptions& options,
                                       const Progress& progress) {
  throw_if_invalid(options.validate(), "SkeletonOptions");
  DistanceFields f;
  f.geometry = map.geometry();
  const int w = map.width(), h = map.height();
  const std::size_t n = f.geometry.size();
  const double res = map.resolution();
  f.obstacle = obstacle_mask(map);
  f.obstacle_distance = detail::make_buffer<float>(n);
  f.skeleton = detail::make_buffer<std::uint8_t>(n);
  f.skeleton_distance = detail::make_buffer<float>(n, std::numeric_limits<float>::infinity());
  if (n == 0) return f;
  progress.throw_if_cancelled();
  std::vector<std::int32_t> nearest_x = detail::make_buffer<std::int32_t>(n), nearest_y;
  edt(w, h, f.obstacle, true, {nullptr, f.obstacle_distance.data(), res, nearest_x.data()}, nearest_y, progress);
  progress.throw_if_cancelled();

  // Skeleton: pairs of 4-neighbours whose nearest obstacles are far apart. Squared distances in
  // cells² from the metres (equal distances stay equal, so ridge ties are kept).
  const float* d_o = f.obstacle_distance.data();
  const double min_d = options.min_voronoi_dist_m;
  const auto d2 = [&](std::size_t i) {
    const double c = d_o[i] / res;
    return c * c;
  };
  const auto eligible = [&](std::size_t i) { return !f.obstacle[i] && d_o[i] > min_d; };
  tbb::parallel_for(tbb::blocked_range<int>(0, h, 32), [&](const tbb::blocked_range<int>& rows) {
    progress.throw_if_cancelled();
    for (int y = rows.begin(); y < rows.end(); ++y) {
      for (int x = 0; x < w; ++x) {
        const std::size_t i = std::size_t(y) * std::size_t(w) + std::size_t(x);
        if (!eligible(i)) continue;
        const double di = d2(i);
        // Each unordered pair is examined from both cells; a cell only flags itself.
        for (const auto& [nx, ny] :
             {std::pair{x + 1, y}, std::pair{x - 1, y}, std::pair{x, y + 1}, std::pair{x, y - 1}}) {
          if (nx < 0 || ny < 0 || nx >= w || ny >= h) continue;
          const std::size_t j = std::size_t(ny) * std::size_t(w) + std::size_t(nx);
          if (!eligible(j)) continue;
          const double dj = d2(j);
          if (di < dj) continue;  // the farther of the two from obstacles (both on a tie)
          const double sx = double(nearest_x[i]) - nearest_x[j];
          const double sy = double(nearest_y[i]) - nearest_y[j];
          if (sx * sx + sy * sy < di) continue;  // the two sites subtend < 60° seen from the cell
          f.skeleton[i] = 1;
          break;
        }
      }
    }
  });
  std::vector<std::size_t> cells;
  for (std::size_t i = 0; i < f.skeleton.size(); ++i)
    if (f.skeleton[i]) cells.push_back(i);
  Grid grid{w, h, f.skeleton};
  progress.throw_if_cancelled();
  thin(grid, cells, progress);
  prune(grid, cells, static_cast<int>(std::lround(options.min_spur_length_m / res)), progress);
  progress.throw_if_cancelled();

  edt(w, h, f.skeleton, false, {nullptr, f.skeleton_distance.data(), res, nullptr}, nearest_y, progress);
  return f;
}

}  // namespace qaview::topology
