#include "qaview/world/prior.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "qaview/core/error.hpp"
#include "qaview/world/rasterize.hpp"
#include "world/detail/grid_walk.hpp"

namespace qaview::world {

// The default class table (metres): c(top μ, σ, footprint side μ, σ, bottom μ, σ). The table,
// and what the columns mean, is documented in docs/formats/prior-classes.md.
std::map<std::string, ObjectClassPrior> PriorOptions::default_object_classes() {
  auto c = [](double h, double hs, double s, double ss, double e = 0.0, double es = 0.0) {
    return ObjectClassPrior{h, hs, s, ss, e, es};
  };
  return {
      {"desk", c(0.75, 0.03, 1.2, 0.2)},
      {"table", c(0.74, 0.03, 1.0, 0.2)},
      {"chair", c(0.90, 0.05, 0.5, 0.05)},
      {"shelf", c(1.80, 0.20, 0.8, 0.1)},
      {"whiteboard", c(2.00, 0.05, 1.5, 0.3, 0.8, 0.05)},
      {"sofa", c(0.85, 0.05, 1.8, 0.2)},
      {"counter", c(0.90, 0.02, 1.0, 0.2)},
      {"printer", c(1.10, 0.15, 0.6, 0.1)},
      {"fridge", c(1.75, 0.10, 0.7, 0.05)},
      {"stapler", c(0.82, 0.01, 0.15, 0.02, 0.75, 0.03)},
      {"food", c(1.05, 0.05, 0.3, 0.05, 0.90, 0.05)},
      {"mail", c(0.90, 0.05, 0.3, 0.05, 0.80, 0.10)},
      {"package", c(0.40, 0.10, 0.4, 0.1)},
      {"laptop", c(0.78, 0.01, 0.35, 0.03, 0.75, 0.03)},
      {"default", c(0.75, 0.05, 0.5, 0.1)},
  };
}

namespace {

/// `1.5 m` (shortest round-trip form).
std::string metres(double v) {
  std::ostringstream s;
  s << v << " m";
  return s.str();
}

}  // namespace

Validation PriorOptions::validate() const {
  auto non_negative = [](double v) { return std::isfinite(v) && v >= 0.0; };
  if (!non_negative(wall_height_m)) return invalid("wall_height_m", "must be finite and >= 0");
  if (!non_negative(window_height_m)) return invalid("window_height_m", "must be finite and >= 0");
  if (!non_negative(closed_door_height_m)) return invalid("closed_door_height_m", "must be finite and >= 0");
  if (!non_negative(open_door_height_m)) return invalid("open_door_height_m", "must be finite and >= 0");
  if (!std::isfinite(floor_z_m)) return invalid("floor_z_m", "must be finite");
  if (!(resolution_m >= 0.001 && resolution_m <= 10.0))
    return invalid("resolution_m", "must be in [0.001, 10] m (got " + metres(resolution_m) + ")");
  const double half_extent = 32768.0 * resolution_m;
  if (!(max_height_m > 0.0) || !(floor_z_m + max_height_m < half_extent) || !(floor_z_m > -half_extent))
    return invalid("max_height_m", "floor_z_m + max_height_m = " + metres(floor_z_m + max_height_m) +
                                       " must be > floor_z_m and inside the octree's z range of ±" +
                                       metres(half_extent) + " at " + metres(resolution_m));
  for (const auto& [name, h] : {std::pair{"wall_height_m", wall_height_m},
                                {"window_height_m", window_height_m},
                                {"closed_door_height_m", closed_door_height_m},
                                {"open_door_height_m", open_door_height_m}})
    if (h > max_height_m) return invalid(name, metres(h) + " is above max_height_m (" + metres(max_height_m) + ")");
  if (classes.count("default") == 0) return invalid("classes", "must have a 'default' entry");
  for (const auto& [name, c] : classes) {
    const std::string field = "classes[" + name + "].";
    if (!non_negative(c.height_mean_m)) return invalid(field + "height_mean_m", "must be finite and >= 0");
    if (!non_negative(c.height_sigma_m)) return invalid(field + "height_sigma_m", "must be finite and >= 0");
    if (!std::isfinite(c.size_mean_m) || c.size_mean_m <= 0.0)
      return invalid(field + "size_mean_m", "must be finite and > 0");
    if (!non_negative(c.size_sigma_m)) return invalid(field + "size_sigma_m", "must be finite and >= 0");
    if (!non_negative(c.elevation_mean_m)) return invalid(field + "elevation_mean_m", "must be finite and >= 0");
    if (!non_negative(c.elevation_sigma_m)) return invalid(field + "elevation_sigma_m", "must be finite and >= 0");
    // A sample is drawn within a few sigma: keep the means where the octree holds them.
    for (const auto& [f, v] : {std::pair{"height_mean_m", c.height_mean_m},
                               {"elevation_mean_m", c.elevation_mean_m},
                               {"size_mean_m", c.size_mean_m}})
      if (v > max_height_m)
        return invalid(field + f, metres(v) + " is above max_height_m (" + metres(max_height_m) + ")");
  }
  return std::nullopt;
}

namespace {

/// Clips segment a→b to the box [lo, hi] (Liang–Barsky); false when it misses the box.
bool clip_segment(Eigen::Vector2d& a, Eigen::Vector2d& b, const Eigen::Vector2d& lo, const Eigen::Vector2d& hi) {
  double t0 = 0.0, t1 = 1.0;
  const Eigen::Vector2d d = b - a;
  for (int axis = 0; axis < 2; ++axis) {
    const double p[2] = {-d[axis], d[axis]};
    const double q[2] = {a[axis] - lo[axis], hi[axis] - a[axis]};
    for (int i = 0; i < 2; ++i) {
      if (p[i] == 0.0) {
        if (q[i] < 0.0) return false;
      } else {
        const double t = q[i] / p[i];
        if (p[i] < 0.0)
          t0 = std::max(t0, t);
        else
          t1 = std::min(t1, t);
      }
    }
  }
  if (t0 > t1) return false;
  const Eigen::Vector2d a0 = a;
  a = a0 + t0 * d;
  b = a0 + t1 * d;
  return true;
}

/// Every cell of the grid whose interior segment a→b passes through (grid traversal of
/// Amanatides & Woo in cell units), including the cells of both end points.
void segment_cells(const MapGeometry& grid, Eigen::Vector2d a, Eigen::Vector2d b, std::vector<Eigen::Vector2i>& out) {
  // Work in continuous cell coordinates, clipped to the grid.
  a = grid.to_grid(a);
  b = grid.to_grid(b);
  if (!clip_segment(a, b, Eigen::Vector2d::Zero(), Eigen::Vector2d(grid.width, grid.height))) return;
  auto clamp_cell = [&](const Eigen::Vector2d& u) {
    return Eigen::Vector2i(std::clamp(static_cast<int>(std::floor(u.x())), 0, grid.width - 1),
                           std::clamp(static_cast<int>(std::floor(u.y())), 0, grid.height - 1));
  };
  detail::walk_grid(a, b, clamp_cell(a), clamp_cell(b), /*supercover=*/false, [&](int cx, int cy) {
    if (!grid.contains(cx, cy)) return false;
    out.emplace_back(cx, cy);
    return true;
  });
}

/// The cells of a structure's geometry: lines by traversal, polygons by cell centres.
std::vector<Eigen::Vector2i> structure_cells(const MapGeometry& grid, const Structure& s) {
  std::vector<Eigen::Vector2i> cells;
  if (s.line) {
    const LineString& line = *s.line;
    if (line.size() == 1) segment_cells(grid, line[0], line[0], cells);
    for (std::size_t i = 1; i < line.size(); ++i) segment_cells(grid, line[i - 1], line[i], cells);
  }
  if (s.polygon) {
    const auto inside = cells_inside(grid, MultiPolygon{*s.polygon});
    cells.insert(cells.end(), inside.begin(), inside.end());
  }
  return cells;
}

/// Draws from N(mean, sigma); sigma == 0 gives the mean without drawing.
double sample(std::mt19937_64& rng, double mean, double sigma) {
  if (sigma == 0.0) return mean;
  return std::normal_distribution<double>(mean, sigma)(rng);
}

/// Spreads the 16 bits of `a` to every third bit (Morton code helper).
std::uint64_t spread3(std::uint64_t a) {
  a &= 0xFFFF;
  a = (a | a << 32) & 0x1F00000000FFFFull;
  a = (a | a << 16) & 0x1F0000FF0000FFull;
  a = (a | a << 8) & 0x100F00F00F00F00Full;
  a = (a | a << 4) & 0x10C30C30C30C30C3ull;
  a = (a | a << 2) & 0x1249249249249249ull;
  return a;
}

/// Inverse of spread3().
std::uint16_t compact3(std::uint64_t a) {
  a &= 0x1249249249249249ull;
  a = (a ^ (a >> 2)) & 0x10C30C30C30C30C3ull;
  a = (a ^ (a >> 4)) & 0x100F00F00F00F00Full;
  a = (a ^ (a >> 8)) & 0x1F0000FF0000FFull;
  a = (a ^ (a >> 16)) & 0x1F00000000FFFFull;
  a = (a ^ (a >> 32)) & 0xFFFFull;
  return static_cast<std::uint16_t>(a);
}

/// Collects the voxels of map-frame boxes [x0,x1) × [y0,y1) × [z0,z1) (those whose centres lie
/// inside; the octree's voxel grid is anchored at the origin), then sets them occupied in octree
/// (Morton) order, so that consecutive insertions share their path from the root.
class VoxelWriter {
public:
  VoxelWriter(octomap::OcTree& tree, std::vector<PriorSourceBox>* sources)
      : tree_(tree), res_(tree.getResolution()), sources_(sources) {}

  /// What the following fill() calls are recorded as (when sources are recorded).
  void set_source(PriorSource s) { source_ = s; }

  /// Key range [lo, hi) of voxels whose centre coordinate lies in [a, b), clipped to the octree.
  std::pair<long, long> range(double a, double b) const {
    const double lo = std::ceil(a / res_ - 0.5) + kKeyOffset, hi = std::ceil(b / res_ - 0.5) + kKeyOffset;
    return {static_cast<long>(std::clamp(lo, 0.0, 65536.0)), static_cast<long>(std::clamp(hi, 0.0, 65536.0))};
  }

  void fill(double x0, double x1, double y0, double y1, double z0, double z1) {
    const auto [kx0, kx1] = range(x0, x1);
    const auto [ky0, ky1] = range(y0, y1);
    const auto [kz0, kz1] = range(z0, z1);
    if (kx0 >= kx1 || ky0 >= ky1 || kz0 >= kz1) return;
    if (sources_) {
      PriorSourceBox b;
      b.min = {static_cast<std::uint16_t>(kx0), static_cast<std::uint16_t>(ky0), static_cast<std::uint16_t>(kz0)};
      b.max = {static_cast<std::uint32_t>(kx1), static_cast<std::uint32_t>(ky1), static_cast<std::uint32_t>(kz1)};
      b.source = source_;
      sources_->push_back(b);
    }
    for (long kx = kx0; kx < kx1; ++kx)
      for (long ky = ky0; ky < ky1; ++ky)
        for (long kz = kz0; kz < kz1; ++kz)
          codes_.push_back(spread3(static_cast<std::uint64_t>(kx)) | spread3(static_cast<std::uint64_t>(ky)) << 1 |
                           spread3(static_cast<std::uint64_t>(kz)) << 2);
  }

  /// Fills the voxels whose centres lie in the box [x0,x1) × [y0,y1) of the grid's axis-aligned
  /// frame (MapGeometry::to_aligned) and in [z0, z1): for a rotated grid a rotated box, whose
  /// voxels are found by testing the centres inside its map-frame bounding box.
  void fill_aligned(const MapGeometry& grid, double x0, double x1, double y0, double y1, double z0, double z1) {
    if (!grid.rotated()) return fill(x0, x1, y0, y1, z0, z1);
    BoundingBox box;
    for (const Eigen::Vector2d& q :
         {Eigen::Vector2d(x0, y0), Eigen::Vector2d(x1, y0), Eigen::Vector2d(x1, y1), Eigen::Vector2d(x0, y1)})
      box.extend(grid.from_aligned(q));
    const auto [kx0, kx1] = range(box.min.x(), std::nextafter(box.max.x(), HUGE_VAL));
    const auto [ky0, ky1] = range(box.min.y(), std::nextafter(box.max.y(), HUGE_VAL));
    const auto [kz0, kz1] = range(z0, z1);
    for (long kx = kx0; kx < kx1; ++kx)
      for (long ky = ky0; ky < ky1; ++ky) {
        const Eigen::Vector2d q = grid.to_aligned(Eigen::Vector2d((static_cast<double>(kx) - kKeyOffset + 0.5) * res_,
                                                                  (static_cast<double>(ky) - kKeyOffset + 0.5) * res_));
        if (!(q.x() >= x0 && q.x() < x1 && q.y() >= y0 && q.y() < y1)) continue;
        for (long kz = kz0; kz < kz1; ++kz)
          codes_.push_back(spread3(static_cast<std::uint64_t>(kx)) | spread3(static_cast<std::uint64_t>(ky)) << 1 |
                           spread3(static_cast<std::uint64_t>(kz)) << 2);
      }
  }

  /// Fills the voxels above M2D cell (cx, cy) between z0 and z1 (those whose centres it holds).
  void fill_cell(const MapGeometry& grid, int cx, int cy, double z0, double z1) {
    const double x0 = grid.origin.x() + cx * grid.resolution, y0 = grid.origin.y() + cy * grid.resolution;
    fill_aligned(grid, x0, x0 + grid.resolution, y0, y0 + grid.resolution, z0, z1);
  }

  /// Writes the collected voxels into the tree (occupied, maximal log-odds).
  void flush() {
    std::sort(codes_.begin(), codes_.end());
    codes_.erase(std::unique(codes_.begin(), codes_.end()), codes_.end());
    const float value = tree_.getClampingThresMaxLog();
    for (const std::uint64_t c : codes_)
      tree_.setNodeValue(octomap::OcTreeKey(compact3(c), compact3(c >> 1), compact3(c >> 2)), value,
                         /*lazy_eval=*/true);
    codes_.clear();
  }

private:
  static constexpr double kKeyOffset = 32768.0;  // key of the voxel [0, res) on each axis
  octomap::OcTree& tree_;
  double res_;
  std::vector<std::uint64_t> codes_;
  std::vector<PriorSourceBox>* sources_;
  PriorSource source_;
};

}  // namespace

void add_non_object_targets(PriorOptions& options, const KnowledgeBase& knowledge) {
  for (const TargetEntry& t : knowledge.targets())
    if (t.kind != TargetKind::Object) options.non_object_targets.insert(t.symbol);
}

namespace {

/// The ranges of the inputs (see build_prior()): the field at fault (`map` for the map's extent,
/// `structures[i].height_m`, `targets[i]`) and why.
Validation check_ranges(const OccupancyMap& map, const SemanticMap& semantics, const PriorOptions& options) {
  const double half = 32768.0 * options.resolution_m;
  const MapGeometry& g = map.geometry();
  const Eigen::Vector2d far = g.origin + g.resolution * Eigen::Vector2d(g.width, g.height);
  const auto inside = [&](double v) { return v > -half && v < half; };
  if (!inside(g.origin.x()) || !inside(g.origin.y()) || !inside(far.x()) || !inside(far.y()))
    return invalid("origin", "the map spans x [" + metres(g.origin.x()) + ", " + metres(far.x()) + "], y [" +
                                 metres(g.origin.y()) + ", " + metres(far.y()) + "], outside the ±" + metres(half) +
                                 " the octree holds at " + metres(options.resolution_m));
  for (std::size_t i = 0; i < semantics.structures.size(); ++i) {
    const Structure& s = semantics.structures[i];
    if (s.height_m && *s.height_m > options.max_height_m)
      return invalid("structures[" + std::to_string(i) + "]" + (s.id.empty() ? "" : " '" + s.id + "'") + ".height_m",
                     metres(*s.height_m) + " is above the prior's max_height_m of " + metres(options.max_height_m) +
                         " (millimetres?)");
  }
  for (std::size_t i = 0; i < semantics.targets.size(); ++i) {
    const auto& p = semantics.targets[i].point;
    if (p && (!inside(p->x()) || !inside(p->y())))
      return invalid("targets[" + std::to_string(i) + "]", "point (" + metres(p->x()) + ", " + metres(p->y()) +
                                                               ") is outside the ±" + metres(half) +
                                                               " the octree holds");
  }
  return std::nullopt;
}

}  // namespace

VoxelMap build_prior(const World& world, PriorOptions options, const Progress& progress) {
  add_non_object_targets(options, world.knowledge);
  throw_if_invalid(options.validate(), "PriorOptions");
  if (Validation why = check_ranges(world.map, world.semantics, options)) {
    const bool map_field = why->field == "origin";
    throw FormatError((map_field ? world.manifest.map : world.manifest.semantics).string(),
                      map_field ? "key 'origin'" : why->field, why->reason);
  }
  return build_prior(world.map, world.semantics, options, nullptr, progress);
}

VoxelMap build_prior(const OccupancyMap& map, const SemanticMap& semantics, const PriorOptions& options,
                     std::vector<PriorSourceBox>* sources, const Progress& progress) {
  throw_if_invalid(options.validate(), "PriorOptions");
  throw_if_invalid(check_ranges(map, semantics, options), "build_prior");
  const MapGeometry& grid = map.geometry();
  VoxelMap voxels(options.resolution_m);
  octomap::OcTree& tree = voxels.octree();
  if (sources) sources->clear();
  VoxelWriter writer(tree, sources);
  const double floor = options.floor_z_m;

  // 1. Column tops above the floor per M2D cell (0 = no column), by the precedence rules.
  std::vector<double> top(grid.size(), 0.0);
  // The structure that set each column's top (index + 1; 0 = the M2D cell), for `sources`.
  std::vector<std::uint32_t> top_source(sources ? grid.size() : 0, 0);
  for (int cy = 0; cy < grid.height; ++cy)
    for (int cx = 0; cx < grid.width; ++cx)
      if (map.state(cx, cy) == CellState::Occupied) top[grid.index(cx, cy)] = options.wall_height_m;
  for (const StructureKind kind : {StructureKind::Wall, StructureKind::Window, StructureKind::Door}) {
    for (std::size_t si = 0; si < semantics.structures.size(); ++si) {
      const Structure& s = semantics.structures[si];
      if (s.kind != kind) continue;
      double h = 0.0;
      switch (kind) {
        case StructureKind::Wall:
          h = s.height_m.value_or(options.wall_height_m);
          break;
        case StructureKind::Window:
          h = s.height_m.value_or(options.window_height_m);
          break;
        default:
          h = s.open ? options.open_door_height_m : s.height_m.value_or(options.closed_door_height_m);
          break;
      }
      for (const Eigen::Vector2i& c : structure_cells(grid, s)) {
        const std::size_t i = grid.index(c.x(), c.y());
        double& t = top[i];
        const bool sets = kind != StructureKind::Wall || h >= t;
        t = kind == StructureKind::Wall ? std::max(t, h) : h;
        if (sources && sets) top_source[i] = static_cast<std::uint32_t>(si) + 1;
      }
    }
  }
  for (int cy = 0; cy < grid.height; ++cy) {
    progress.throw_if_cancelled();
    for (int cx = 0; cx < grid.width; ++cx)
      if (const double t = top[grid.index(cx, cy)]; t > 0.0) {
        if (sources) {
          const std::uint32_t s = top_source[grid.index(cx, cy)];
          writer.set_source(s == 0 ? PriorSource{} : PriorSource{PriorSource::Kind::Structure, s - 1});
        }
        writer.fill_cell(grid, cx, cy, floor, floor + t);
      }
  }

  // 2. Objects, sampled in semantic-map order.
  std::mt19937_64 rng(options.seed);
  const double res = options.resolution_m;
  auto class_of = [&](const std::string& name) -> const ObjectClassPrior& {
    const auto it = options.classes.find(name);
    return it != options.classes.end() ? it->second : options.classes.at("default");
  };
  auto span = [&](const ObjectClassPrior& c, std::optional<double> height) {
    const double sampled_top = std::max(0.0, sample(rng, c.height_mean_m, c.height_sigma_m));
    const double bottom = std::max(0.0, sample(rng, c.elevation_mean_m, c.elevation_sigma_m));
    const double t = std::max(height.value_or(sampled_top), bottom + res);
    return std::pair{floor + bottom, floor + t};
  };
  for (std::size_t si = 0; si < semantics.structures.size(); ++si) {
    const Structure& s = semantics.structures[si];
    if (s.kind != StructureKind::Furniture) continue;
    progress.throw_if_cancelled();
    writer.set_source({PriorSource::Kind::Structure, static_cast<std::uint32_t>(si)});
    const auto [z0, z1] = span(class_of(s.object_class), s.height_m);
    for (const Eigen::Vector2i& c : structure_cells(grid, s)) writer.fill_cell(grid, c.x(), c.y(), z0, z1);
  }
  for (std::size_t ti = 0; ti < semantics.targets.size(); ++ti) {
    const TargetPrior& t = semantics.targets[ti];
    if (!t.point || options.non_object_targets.count(t.target) != 0) continue;
    writer.set_source({PriorSource::Kind::Target, static_cast<std::uint32_t>(ti)});
    const ObjectClassPrior& c = class_of(t.target);
    const auto [z0, z1] = span(c, std::nullopt);
    const double side = std::max(res, sample(rng, c.size_mean_m, c.size_sigma_m));
    // The box is centred on the Gaussian's mean, its sides along the grid's axes.
    const Eigen::Vector2d p = grid.to_aligned(*t.point);
    writer.fill_aligned(grid, p.x() - side / 2, p.x() + side / 2, p.y() - side / 2, p.y() + side / 2, z0, z1);
  }

  progress.throw_if_cancelled();
  writer.flush();
  progress.throw_if_cancelled();
  tree.updateInnerOccupancy();
  tree.prune();
  return voxels;
}

}  // namespace qaview::world
