#include "execution/detail/look.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <unordered_set>

#include "qaview/execution/presence.hpp"

namespace qaview::execution::detail {

bool well_framed(const PixelBox& box, int width, int height) {
  if (box.empty() || box.x0 <= 0 || box.y0 <= 0 || box.x1 >= width || box.y1 >= height) return false;
  const double centre = 0.5 * (box.x0 + box.x1);
  return centre >= 0.25 * width && centre <= 0.75 * width;
}

std::vector<std::size_t> seen_cells(const LiveScorer& live, const topology::Viewpoint& v, double camera_height_m,
                                    const world::MapGeometry& grid, double range_m) {
  return cells_seen(live.voxels(), live.visible_voxels(v.id), Eigen::Vector3d(v.x, v.y, camera_height_m), grid,
                    range_m);
}

std::vector<std::size_t> seen_cells_dense(const LiveScorer& live, const visibility::CameraRayGrid& rays, double x,
                                          double y, double theta, const world::InformationField& field,
                                          const world::MapGeometry& grid, double range_m) {
  return cells_shown(live.caster(), live.voxels(), rays, x, y, theta, field, grid, range_m);
}

TravelDistances::TravelDistances(const world::OccupancyMap& map, const std::vector<float>& clearance_m,
                                 double robot_radius_m, const Eigen::Vector2d& start)
    : map_(&map), distance_(map.geometry().size(), std::numeric_limits<float>::infinity()), start_(start) {
  const world::MapGeometry& g = map.geometry();
  const auto free = [&](int cx, int cy) {
    return g.contains(cx, cy) && clearance_m[g.index(cx, cy)] >= robot_radius_m;
  };
  // The traversable cell nearest the start, within 1 m.
  const Eigen::Vector2i s = g.world_to_cell(start);
  const int reach = static_cast<int>(std::ceil(1.0 / g.resolution));
  std::optional<Eigen::Vector2i> source;
  double best = std::numeric_limits<double>::infinity();
  for (int dy = -reach; dy <= reach; ++dy)
    for (int dx = -reach; dx <= reach; ++dx)
      if (free(s.x() + dx, s.y() + dy) && std::hypot(dx, dy) < best) {
        best = std::hypot(dx, dy);
        source = Eigen::Vector2i(s.x() + dx, s.y() + dy);
      }
  if (!source) return;
  using Item = std::pair<float, std::size_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  const std::size_t s0 = g.index(source->x(), source->y());
  distance_[s0] = static_cast<float>(best * g.resolution);
  open.emplace(distance_[s0], s0);
  const float diagonal = static_cast<float>(std::sqrt(2.0) * g.resolution);
  const float straight = static_cast<float>(g.resolution);
  while (!open.empty()) {
    const auto [d, i] = open.top();
    open.pop();
    if (d > distance_[i]) continue;
    const int cx = static_cast<int>(i % g.width), cy = static_cast<int>(i / g.width);
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        if ((dx == 0 && dy == 0) || !free(cx + dx, cy + dy)) continue;
        const std::size_t j = g.index(cx + dx, cy + dy);
        const float nd = d + (dx != 0 && dy != 0 ? diagonal : straight);
        if (nd < distance_[j]) {
          distance_[j] = nd;
          open.emplace(nd, j);
        }
      }
  }
}

std::optional<std::size_t> TravelDistances::nearest_reached(const Eigen::Vector2d& p) const {
  const world::MapGeometry& g = map_->geometry();
  const Eigen::Vector2i c = g.world_to_cell(p);
  const int reach = static_cast<int>(std::ceil(1.0 / g.resolution));
  std::optional<std::size_t> best;
  double best_d = std::numeric_limits<double>::infinity();
  for (int dy = -reach; dy <= reach; ++dy)
    for (int dx = -reach; dx <= reach; ++dx) {
      if (!g.contains(c.x() + dx, c.y() + dy)) continue;
      const std::size_t i = g.index(c.x() + dx, c.y() + dy);
      if (!std::isfinite(distance_[i])) continue;
      const double d = distance_[i] + std::hypot(dx, dy) * g.resolution;
      if (d < best_d) best_d = d, best = i;
    }
  return best;
}

double TravelDistances::to(const Eigen::Vector2d& goal) const {
  const world::MapGeometry& g = map_->geometry();
  if (const auto i = nearest_reached(goal)) {
    const Eigen::Vector2d centre = g.cell_center(static_cast<int>(*i % g.width), static_cast<int>(*i / g.width));
    return distance_[*i] + (goal - centre).norm();
  }
  return 1.5 * (goal - start_).norm();
}

}  // namespace qaview::execution::detail
