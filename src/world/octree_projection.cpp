#include "qaview/world/octree_projection.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "qaview/core/error.hpp"

namespace qaview::world {
namespace {

/// Whether a voxel column was seen free or occupied in the band.
enum Seen : std::uint8_t { kNothing = 0, kFree = 1, kOccupied = 2 };

/// How far a voxel must reach past a band boundary to count as inside (metres).
constexpr double kTouch = 1e-6;

}  // namespace

std::string to_string(FreeSpace mode) {
  switch (mode) {
    case FreeSpace::Auto:
      return "auto";
    case FreeSpace::Derive:
      return "derive";
    case FreeSpace::AssumeFree:
      return "assume-free";
  }
  return "auto";
}

Validation ProjectionOptions::validate() const {
  if (!std::isfinite(min_z_m)) return invalid("min_z_m", "must be finite");
  if (!std::isfinite(max_z_m)) return invalid("max_z_m", "must be finite");
  if (!(min_z_m <= max_z_m)) return invalid("min_z_m", "must be <= max_z_m");
  if (free_space != FreeSpace::Auto && free_space != FreeSpace::Derive && free_space != FreeSpace::AssumeFree)
    return invalid("free_space", "unknown value");
  return std::nullopt;
}

OctreeProjection project_octree(const octomap::OcTree& tree, const ProjectionOptions& options) {
  throw_if_invalid(options.validate(), "ProjectionOptions");
  OctreeProjection out;
  if (tree.size() == 0) return out;
  double x0, y0, z0, x1, y1, z1;
  tree.getMetricMin(x0, y0, z0);
  tree.getMetricMax(x1, y1, z1);
  const double res = tree.getResolution();
  MapGeometry g;
  g.resolution = res;
  g.origin = {std::floor(x0 / res) * res, std::floor(y0 / res) * res};
  g.width = std::max(1, static_cast<int>(std::ceil((x1 - g.origin.x()) / res - 1e-6)));
  g.height = std::max(1, static_cast<int>(std::ceil((y1 - g.origin.y()) / res - 1e-6)));

  // One pass over the leaves: what each column holds in the band, and whether the tree holds
  // free space at all.
  std::vector<std::uint8_t> seen(g.size(), kNothing);
  bool any_free_leaf = false;
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    const bool occupied = tree.isNodeOccupied(*it);
    any_free_leaf = any_free_leaf || !occupied;
    const double half = it.getSize() / 2;
    const auto c = it.getCoordinate();
    // Reaching into the band, not merely touching it (voxel centres are floats: a floor voxel
    // [0, 0.1] must not count for a band starting at 0.1).
    if (!(c.z() + half > options.min_z_m + kTouch && c.z() - half < options.max_z_m - kTouch)) continue;
    const std::uint8_t mark = occupied ? kOccupied : kFree;
    for (double x = c.x() - half + res / 2; x < c.x() + half; x += res)
      for (double y = c.y() - half + res / 2; y < c.y() + half; y += res) {
        const auto cell = g.world_to_cell({x, y});
        if (!g.contains(cell.x(), cell.y())) continue;
        seen[g.index(cell.x(), cell.y())] |= mark;
      }
  }
  out.free_space = options.free_space;
  if (out.free_space == FreeSpace::Auto) out.free_space = any_free_leaf ? FreeSpace::Derive : FreeSpace::AssumeFree;
  const bool derive = out.free_space == FreeSpace::Derive;

  std::vector<std::int8_t> values(g.size());
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (seen[i] & kOccupied) {
      values[i] = kOccupiedValue;
      ++out.occupied_cells;
    } else if ((seen[i] & kFree) || !derive) {
      values[i] = kFreeValue;
      ++out.free_cells;
    } else {
      values[i] = kUnknownValue;
      ++out.unknown_cells;
    }
  }
  const bool any_free_in_band = std::any_of(seen.begin(), seen.end(), [](std::uint8_t s) { return s & kFree; });
  if (out.occupied_cells == 0 && !any_free_in_band) {
    char band[96];
    std::snprintf(band, sizeof band, "[%g, %g] m", options.min_z_m, options.max_z_m);
    throw InvalidArgument("tree", std::string("holds neither free nor occupied voxels in the height band ") + band +
                                      ": nothing tells free space from obstacles there");
  }
  out.map = OccupancyMap(g, std::move(values));
  return out;
}

OccupancyMap project_octree(const octomap::OcTree& tree) {
  return project_octree(tree, ProjectionOptions{}).map;
}

OccupancyMap project_octree(const octomap::OcTree& tree, double min_z_m, double max_z_m) {
  ProjectionOptions o;
  o.min_z_m = min_z_m;
  o.max_z_m = max_z_m;
  return project_octree(tree, o).map;
}

}  // namespace qaview::world
