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
    : map_(&map),
      clearance_m_(&clearance_m),
      radius_m_(robot_radius_m),
      distance_(map.geometry().size(), std::numeric_limits<float>::infinity()),
      start_(start) {
  const world::MapGeometry& g = map.geometry();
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
  const std::size_t s0 = g.index(source->x(), source->y());
  distance_[s0] = static_cast<float>(best * g.resolution);
  open_.emplace(distance_[s0], s0);
}

bool TravelDistances::free(int cx, int cy) const {
  const world::MapGeometry& g = map_->geometry();
  return g.contains(cx, cy) && (*clearance_m_)[g.index(cx, cy)] >= radius_m_;
}

bool TravelDistances::settle_one(const Eigen::Vector2i& lo, const Eigen::Vector2i& hi) {
  const world::MapGeometry& g = map_->geometry();
  const float diagonal = static_cast<float>(std::sqrt(2.0) * g.resolution);
  const float straight = static_cast<float>(g.resolution);
  const auto [d, i] = open_.top();
  open_.pop();
  if (d > distance_[i]) return false;
  const int cx = static_cast<int>(i % g.width), cy = static_cast<int>(i / g.width);
  bool inside = false;
  for (int dy = -1; dy <= 1; ++dy)
    for (int dx = -1; dx <= 1; ++dx) {
      if ((dx == 0 && dy == 0) || !free(cx + dx, cy + dy)) continue;
      const std::size_t j = g.index(cx + dx, cy + dy);
      const float nd = d + (dx != 0 && dy != 0 ? diagonal : straight);
      if (nd < distance_[j]) {
        distance_[j] = nd;
        open_.emplace(nd, j);
        inside = inside || (cx + dx >= lo.x() && cx + dx <= hi.x() && cy + dy >= lo.y() && cy + dy <= hi.y());
      }
    }
  return inside;
}

double TravelDistances::to(const Eigen::Vector2d& goal) {
  const world::MapGeometry& g = map_->geometry();
  const Eigen::Vector2i c = g.world_to_cell(goal);
  const int reach = static_cast<int>(std::ceil(1.0 / g.resolution));
  // The goal's cells within 1 m: the box lo .. hi.
  const Eigen::Vector2i lo(std::max(0, c.x() - reach), std::max(0, c.y() - reach));
  const Eigen::Vector2i hi(std::min(g.width - 1, c.x() + reach), std::min(g.height - 1, c.y() + reach));
  if (lo.x() > hi.x() || lo.y() > hi.y()) return 1.5 * (goal - start_).norm();  // off the map
  // The way to the goal through the box's cell with the least distance plus offset (`none`: no
  // cell of the box reached yet).
  constexpr std::size_t none = std::numeric_limits<std::size_t>::max();
  std::size_t via = none;
  double best = std::numeric_limits<double>::infinity();
  const auto through_box = [&] {
    via = none;
    best = std::numeric_limits<double>::infinity();
    for (int y = lo.y(); y <= hi.y(); ++y)
      for (int x = lo.x(); x <= hi.x(); ++x) {
        const std::size_t i = g.index(x, y);
        if (!std::isfinite(distance_[i])) continue;
        const double d = distance_[i] + std::hypot(x - c.x(), y - c.y()) * g.resolution;
        if (d < best) best = d, via = i;
      }
  };
  through_box();
  // Dijkstra goes on only until no cell still open can beat it: a tentative distance never falls
  // below the open set's smallest, so the result is the one a complete run would give.
  while (!open_.empty() && !(via != none && open_.top().first >= best))
    if (settle_one(lo, hi)) through_box();
  if (via == none) return 1.5 * (goal - start_).norm();
  const Eigen::Vector2d centre = g.cell_center(static_cast<int>(via % g.width), static_cast<int>(via / g.width));
  return distance_[via] + (goal - centre).norm();
}

}  // namespace qaview::execution::detail
