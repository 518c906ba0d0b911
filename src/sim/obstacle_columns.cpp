#include "qaview/sim/obstacle_columns.hpp"

#include <algorithm>
#include <utility>

namespace qaview::sim {

ObstacleColumns obstacle_columns(const world::VoxelMap& voxels, double z_lo, double z_hi) {
  ObstacleColumns out;
  out.z_lo = z_lo;
  out.z_hi = z_hi;
  const double res = voxels.resolution();
  std::vector<std::pair<int, int>> columns;
  int x0 = 65536, y0 = 65536, x1 = -1, y1 = -1;
  voxels.for_each_occupied([&](const octomap::OcTreeKey& k, const Eigen::Vector3d& c) {
    if (c.z() + 0.5 * res <= z_lo + 1e-9 || c.z() - 0.5 * res >= z_hi) return;
    columns.emplace_back(k[0], k[1]);
    x0 = std::min<int>(x0, k[0]), x1 = std::max<int>(x1, k[0]);
    y0 = std::min<int>(y0, k[1]), y1 = std::max<int>(y1, k[1]);
  });
  if (columns.empty()) return out;
  out.kx0 = x0, out.ky0 = y0, out.nx = x1 - x0 + 1, out.ny = y1 - y0 + 1;
  out.hit.assign(static_cast<std::size_t>(out.nx) * static_cast<std::size_t>(out.ny), 0);
  for (const auto& [x, y] : columns)
    out.hit[static_cast<std::size_t>(y - y0) * static_cast<std::size_t>(out.nx) + static_cast<std::size_t>(x - x0)] = 1;
  return out;
}

}  // namespace qaview::sim
