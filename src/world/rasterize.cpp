#include "qaview/world/rasterize.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "qaview/core/error.hpp"
#include "world/detail/ring_crossing.hpp"

namespace qaview::world {
namespace {

using Index = long long;  // lattice index; may lie outside the grid

void check_grid(const MapGeometry& grid) {
  if (grid.width <= 0 || grid.height <= 0) {
    throw InvalidArgument("grid", "width and height must be > 0 (got " + std::to_string(grid.width) + " x " +
                                      std::to_string(grid.height) + ")");
  }
  if (!std::isfinite(grid.resolution) || grid.resolution <= 0.0)
    throw InvalidArgument("grid.resolution", "must be > 0 and finite");
  if (!grid.origin.allFinite()) throw InvalidArgument("grid.origin", "must be finite");
  if (!std::isfinite(grid.yaw)) throw InvalidArgument("grid.yaw", "must be finite");
}

/// Centre coordinate of lattice index `i` along one axis of an unrotated grid, computed exactly as
/// MapGeometry::cell_center does (so masks agree with contains()). Rotated grids are scanned in
/// their axis-aligned frame (AlignedPolygon).
double centre(double origin, double resolution, Index i) noexcept {
  return origin + resolution * (static_cast<double>(i) + 0.5);
}

/// The smallest lattice index whose centre is >= x.
Index first_centre_at_or_above(double origin, double resolution, double x) noexcept {
  auto i = static_cast<Index>(std::ceil((x - origin) / resolution - 0.5));
  // The estimate is off by at most one after rounding; a few steps make it exact.
  for (int step = 0; step < 4 && centre(origin, resolution, i) < x; ++step) ++i;
  for (int step = 0; step < 4 && centre(origin, resolution, i - 1) >= x; ++step) --i;
  return i;
}

/// The smallest lattice index whose centre is > x.
Index first_centre_above(double origin, double resolution, double x) noexcept {
  Index i = first_centre_at_or_above(origin, resolution, x);
  if (centre(origin, resolution, i) <= x) ++i;
  return i;
}

/// Calls visit(cy, cx_begin, cx_end) for every run of lattice cells of row cy whose centres lie
/// inside the polygon (even-odd rule over all its rings, identical to contains()), for rows in
/// [row_begin, row_end) and columns clipped to [col_begin, col_end).
template <class Visit>
void scan_polygon(const MapGeometry& grid, const Polygon& polygon, Index row_begin, Index row_end, Index col_begin,
                  Index col_end, Visit&& visit) {
  const BoundingBox box = bounding_box(polygon);
  if (box.empty()) return;
  const double res = grid.resolution;
  const double ox = grid.origin.x();
  const double oy = grid.origin.y();
  row_begin = std::max(row_begin, first_centre_at_or_above(oy, res, box.min.y()));
  row_end = std::min(row_end, first_centre_at_or_above(oy, res, box.max.y()) + 1);
  std::vector<const Ring*> rings{&polygon.outer};
  for (const Ring& hole : polygon.holes) rings.push_back(&hole);
  std::vector<double> xs;
  for (Index cy = row_begin; cy < row_end; ++cy) {
    const double y = centre(oy, res, cy);
    xs.clear();
    for (const Ring* ring : rings) {
      const std::size_t n = ring->size();
      for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
        if (const auto x = detail::crossing_x((*ring)[j], (*ring)[i], y)) xs.push_back(*x);
      }
    }
    std::sort(xs.begin(), xs.end());
    // Inside ⇔ an odd number of crossings lie strictly right of the centre ⇔ xs[2k] <= x < xs[2k+1].
    for (std::size_t k = 0; k + 1 < xs.size(); k += 2) {
      const Index begin = std::max(col_begin, first_centre_at_or_above(ox, res, xs[k]));
      const Index end = std::min(col_end, first_centre_at_or_above(ox, res, xs[k + 1]));
      if (begin < end) visit(cy, begin, end);
    }
  }
}

/// Marks the cells of the grid whose centres lie in the polygon.
void fill(const MapGeometry& grid, const Polygon& polygon, std::vector<std::uint8_t>& mask) {
  scan_polygon(grid, polygon, 0, grid.height, 0, grid.width, [&](Index cy, Index b, Index e) {
    const std::size_t row = static_cast<std::size_t>(cy) * static_cast<std::size_t>(grid.width);
    std::fill(mask.begin() + static_cast<std::ptrdiff_t>(row + static_cast<std::size_t>(b)),
              mask.begin() + static_cast<std::ptrdiff_t>(row + static_cast<std::size_t>(e)), std::uint8_t{1});
  });
}

/// Adds `weight` spread uniformly over the polygon's lattice cells; cells outside the grid keep
/// their share (it is lost), so a polygon half outside the map contributes half its weight.
/// A polygon too small to hold a cell centre puts its weight on the cell holding its centroid.
void add_uniform(const MapGeometry& grid, const Polygon& polygon, double weight, std::vector<double>& p) {
  constexpr Index kAll = static_cast<Index>(1) << 60;
  double total = 0.0;
  scan_polygon(grid, polygon, -kAll, kAll, -kAll, kAll,
               [&](Index, Index b, Index e) { total += static_cast<double>(e - b); });
  if (total == 0.0) {
    Eigen::Vector2d c = Eigen::Vector2d::Zero();
    for (const Eigen::Vector2d& v : polygon.outer) c += v;
    c /= static_cast<double>(polygon.outer.size());
    const Eigen::Vector2i f = grid.world_to_cell(c);
    if (grid.contains(f.x(), f.y())) p[grid.index(f.x(), f.y())] += weight;
    return;
  }
  const double share = weight / total;
  scan_polygon(grid, polygon, 0, grid.height, 0, grid.width, [&](Index cy, Index b, Index e) {
    for (Index cx = b; cx < e; ++cx) p[grid.index(static_cast<int>(cx), static_cast<int>(cy))] += share;
  });
}

/// One axis of a separable, truncated, discretely normalised Gaussian: values at the lattice
/// centres of the grid's cells [0, count) and the normaliser over the whole truncation window.
struct Axis {
  std::vector<double> value;  // exp(-(d² - d_min²) / 2σ²) for each grid index, 0 outside the window
  double normaliser = 0.0;    // sum of the same over every lattice index of the window
  int begin = 0, end = 0;     // the window clipped to the grid: value is 0 outside [begin, end)
};

Axis gaussian_axis(double origin, double res, int count, double mu, double sigma) {
  constexpr double kTruncation = 4.0;  // sigmas
  // A Gaussian a millionth of a cell wide is a point mass on the grid: narrower ones (down to
  // 5e-324, whose square underflows to 0) give the same cells without dividing by zero.
  sigma = std::max(sigma, 1e-6 * res);
  const Index containing = static_cast<Index>(std::floor((mu - origin) / res));
  const Index lo = std::min(containing, first_centre_at_or_above(origin, res, mu - kTruncation * sigma));
  const Index hi = std::max(containing + 1, first_centre_above(origin, res, mu + kTruncation * sigma));
  // Distance of the nearest centre, subtracted in the exponent so that the peak is 1 even when
  // sigma is far smaller than a cell (no underflow to an all-zero distribution).
  double d_min = std::abs(centre(origin, res, containing) - mu);
  d_min = std::min(d_min, std::abs(centre(origin, res, containing + 1) - mu));
  d_min = std::min(d_min, std::abs(centre(origin, res, containing - 1) - mu));
  const auto g = [&](Index i) {
    const double d = centre(origin, res, i) - mu;
    return std::exp(-(d * d - d_min * d_min) / (2.0 * sigma * sigma));
  };
  Axis axis;
  constexpr Index kExactWindow = 4'000'000;
  if (hi - lo <= kExactWindow) {
    for (Index i = lo; i < hi; ++i) axis.normaliser += g(i);
  } else {  // a Gaussian far wider than the map: the sum is the integral to within 1e-6
    axis.normaliser = std::exp(d_min * d_min / (2.0 * sigma * sigma)) * sigma / res *
                      std::sqrt(2.0 * std::numbers::pi) * std::erf(kTruncation / std::numbers::sqrt2);
  }
  axis.value.assign(static_cast<std::size_t>(count), 0.0);
  axis.begin = static_cast<int>(std::clamp<Index>(lo, 0, count));
  axis.end = static_cast<int>(std::clamp<Index>(hi, axis.begin, count));
  for (int i = axis.begin; i < axis.end; ++i) axis.value[static_cast<std::size_t>(i)] = g(i);
  return axis;
}

void add_gaussian(const MapGeometry& grid, const Eigen::Vector2d& mu, double sigma, double weight,
                  std::vector<double>& p) {
  const Axis ax = gaussian_axis(grid.origin.x(), grid.resolution, grid.width, mu.x(), sigma);
  const Axis ay = gaussian_axis(grid.origin.y(), grid.resolution, grid.height, mu.y(), sigma);
  const double scale = weight / (ax.normaliser * ay.normaliser);
  if (!std::isfinite(scale)) return;
  for (int cy = ay.begin; cy < ay.end; ++cy) {
    const double wy = ay.value[static_cast<std::size_t>(cy)] * scale;
    for (int cx = ax.begin; cx < ax.end; ++cx) p[grid.index(cx, cy)] += wy * ax.value[static_cast<std::size_t>(cx)];
  }
}

/// A polygon in the grid's axis-aligned frame (MapGeometry::to_aligned), where the scans above
/// work; `polygon` itself when the grid is not rotated.
class AlignedPolygon {
public:
  AlignedPolygon(const MapGeometry& grid, const Polygon& polygon) : polygon_(&polygon) {
    if (!grid.rotated()) return;
    turned_ = grid.to_aligned(polygon);
    polygon_ = &turned_;
  }
  const Polygon& get() const noexcept { return *polygon_; }

private:
  Polygon turned_;
  const Polygon* polygon_;
};

}  // namespace

std::vector<std::uint8_t> polygon_mask(const MapGeometry& grid, const MultiPolygon& area) {
  check_grid(grid);
  std::vector<std::uint8_t> mask(grid.size(), 0);
  const MapGeometry aligned = grid.aligned();
  for (const Polygon& polygon : area) fill(aligned, AlignedPolygon(grid, polygon).get(), mask);
  return mask;
}

std::vector<std::uint8_t> location_mask(const MapGeometry& grid, const Location& location) {
  return polygon_mask(grid, location.area);
}

std::vector<Eigen::Vector2i> cells_inside(const MapGeometry& grid, const MultiPolygon& area) {
  const std::vector<std::uint8_t> mask = polygon_mask(grid, area);
  std::vector<Eigen::Vector2i> cells;
  for (int cy = 0; cy < grid.height; ++cy) {
    for (int cx = 0; cx < grid.width; ++cx) {
      if (mask[grid.index(cx, cy)] != 0) cells.emplace_back(cx, cy);
    }
  }
  return cells;
}

std::vector<double> target_distribution(const MapGeometry& grid, const SemanticMap& semantics,
                                        std::string_view target) {
  check_grid(grid);
  if (target == "any") return std::vector<double>(grid.size(), 1.0 / static_cast<double>(grid.size()));
  std::vector<double> p(grid.size(), 0.0);
  const MapGeometry aligned = grid.aligned();  // a rotated grid: priors turned into its frame
  bool any_prior = false;
  for (const TargetPrior& prior : semantics.targets) {
    if (prior.target != target) continue;
    any_prior = true;
    if (!(prior.weight > 0.0) || !std::isfinite(prior.weight)) {
      throw InvalidArgument("semantics.targets.weight",
                            "must be > 0 and finite for target '" + std::string(target) + "'");
    }
    if (prior.point) {
      if (!(prior.sigma_m > 0.0) || !std::isfinite(prior.sigma_m)) {
        throw InvalidArgument("semantics.targets.sigma_m",
                              "must be > 0 and finite for target '" + std::string(target) + "'");
      }
      add_gaussian(aligned, grid.to_aligned(*prior.point), prior.sigma_m, prior.weight, p);
    } else if (prior.polygon) {
      add_uniform(aligned, AlignedPolygon(grid, *prior.polygon).get(), prior.weight, p);
    }
  }
  if (!any_prior)
    throw InvalidArgument("target", "no prior for target '" + std::string(target) + "' in the semantic map");
  double sum = 0.0;
  for (double v : p) sum += v;
  if (!(sum > 0.0) || !std::isfinite(sum)) {
    throw InvalidArgument("target", "all the mass of target '" + std::string(target) + "' falls outside the map");
  }
  for (double& v : p) v /= sum;
  return p;
}

}  // namespace qaview::world
