#include "qaview/world/octree_projection.hpp"

#include <algorithm>
#include <cmath>

#include "qaview/core/error.hpp"

namespace qaview::world {

OccupancyMap project_octree(const octomap::OcTree& tree, double min_z_m, double max_z_m) {
  if (!(min_z_m <= max_z_m)) throw InvalidArgument("min_z_m", "must be <= max_z_m");
  if (tree.size() == 0) return {};
  double x0, y0, z0, x1, y1, z1;
  tree.getMetricMin(x0, y0, z0);
  tree.getMetricMax(x1, y1, z1);
  const double res = tree.getResolution();
  MapGeometry g;
  g.resolution = res;
  g.origin = {std::floor(x0 / res) * res, std::floor(y0 / res) * res};
  g.width = std::max(1, static_cast<int>(std::ceil((x1 - g.origin.x()) / res - 1e-6)));
  g.height = std::max(1, static_cast<int>(std::ceil((y1 - g.origin.y()) / res - 1e-6)));
  OccupancyMap map(g, kFreeValue);
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    const bool occupied = tree.isNodeOccupied(*it);
    if (!occupied) continue;
    const double half = it.getSize() / 2;
    const auto c = it.getCoordinate();
    const bool in_band = c.z() + half > min_z_m && c.z() - half < max_z_m;
    for (double x = c.x() - half + res / 2; x < c.x() + half; x += res)
      for (double y = c.y() - half + res / 2; y < c.y() + half; y += res) {
        const auto cell = g.world_to_cell({x, y});
        if (!g.contains(cell.x(), cell.y())) continue;
        if (occupied && in_band) map.set_value(cell.x(), cell.y(), kOccupiedValue);
      }
  }
  return map;
}

}  // namespace qaview::world
