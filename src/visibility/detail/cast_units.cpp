#include "visibility/detail/cast_units.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <unordered_map>

namespace qaview::visibility::detail {

std::vector<CastUnit> make_cast_units(const std::vector<topology::Viewpoint>& views, const PanoramicRayGrid* pano) {
  std::vector<CastUnit> units;
  if (!pano) {
    for (std::size_t i = 0; i < views.size(); ++i) {
      CastUnit u;
      u.x = views[i].x;
      u.y = views[i].y;
      u.yaw = views[i].theta;
      u.views = {i};
      units.push_back(std::move(u));
    }
    return units;
  }
  // Group by place (first appearance order); views at the place's position on the column
  // lattice share its panorama, the others are cast on their own.
  std::unordered_map<int, std::size_t> unit_of_place;
  for (std::size_t i = 0; i < views.size(); ++i) {
    const auto& v = views[i];
    auto it = unit_of_place.find(v.place_id);
    if (it == unit_of_place.end()) {
      CastUnit u;
      u.panoramic = true;
      u.x = v.x;
      u.y = v.y;
      u.yaw = v.theta;
      it = unit_of_place.emplace(v.place_id, units.size()).first;
      units.push_back(std::move(u));
    }
    CastUnit& u = units[it->second];
    const int column = pano->column_for(u.yaw, v.theta);
    if (v.x == u.x && v.y == u.y && column >= 0) {
      u.views.push_back(i);
      u.columns.push_back(column);
    } else {
      CastUnit single;
      single.x = v.x;
      single.y = v.y;
      single.yaw = v.theta;
      single.views = {i};
      units.push_back(std::move(single));
    }
  }
  return units;
}

RayAngles::RayAngles(const std::vector<Eigen::Vector2d>& offsets, const std::vector<Eigen::Vector2i>& cells) {
  for (std::size_t n = 0; n < offsets.size(); ++n) {
    const auto col = static_cast<std::size_t>(cells[n].x()), row = static_cast<std::size_t>(cells[n].y());
    if (col >= column_yaw.size()) column_yaw.resize(col + 1);
    if (row >= row_pitch.size()) row_pitch.resize(row + 1);
    column_yaw[col] = offsets[n].x();
    row_pitch[row] = offsets[n].y();
  }
  const auto by_angle = [](const std::vector<double>& a, std::vector<std::uint32_t>& order,
                           std::vector<double>& sorted) {
    order.resize(a.size());
    for (std::size_t i = 0; i < a.size(); ++i) order[i] = static_cast<std::uint32_t>(i);
    std::stable_sort(order.begin(), order.end(), [&](std::uint32_t x, std::uint32_t y) { return a[x] < a[y]; });
    sorted.resize(a.size());
    for (std::size_t i = 0; i < a.size(); ++i) sorted[i] = a[order[i]];
  };
  by_angle(column_yaw, columns_by_yaw, sorted_yaw);
  by_angle(row_pitch, rows_by_pitch, sorted_tan_pitch);
  for (double& t : sorted_tan_pitch) t = std::tan(t);  // pitches within ±90°: the order stays
  ray_at.assign(column_yaw.size() * row_pitch.size(), kNoRay);
  for (std::size_t n = 0; n < cells.size(); ++n)
    ray_at[static_cast<std::size_t>(cells[n].x()) * row_pitch.size() + static_cast<std::size_t>(cells[n].y())] =
        static_cast<std::uint32_t>(n);
}

bool in_window(const CastUnit& u, std::size_t k, int column, const PanoramicRayGrid& pano) noexcept {
  const int nc = pano.columns();
  int d = std::abs(column - u.columns[k]) % nc;
  d = std::min(d, nc - d);
  return d <= pano.half_width();
}

UnitCaster::UnitCaster(const world::CameraParameters& camera, bool panoramic)
    : camera_(camera), grid_(camera), grid_angles_(grid_.offsets(), grid_.cells()) {
  if (panoramic) {
    pano_.emplace(camera);
    pano_angles_ = RayAngles(pano_->offsets(), pano_->cells());
  }
}

void UnitCaster::directions(const CastUnit& u, std::vector<Eigen::Vector3f>& dirs) const {
  if (u.panoramic)
    pano_->directions(u.yaw, dirs);
  else
    grid_.directions(u.yaw, dirs);
}

void UnitCaster::directions(const CastUnit& u, const std::vector<std::uint32_t>& rays,
                            std::vector<Eigen::Vector3f>& dirs) const {
  if (u.panoramic)
    pano_->directions(u.yaw, rays, dirs);
  else
    grid_.directions(u.yaw, rays, dirs);
}

std::size_t UnitCaster::cast(const RayCaster& caster, const CastUnit& u, CastBuffers& s) const {
  directions(u, s.dirs);
  s.hits.resize(s.dirs.size());
  caster.cast_from(origin(u), s.dirs, camera_.max_range_m, s.hits);
  return s.dirs.size();
}

void UnitCaster::cast_selected(const RayCaster& caster, const CastUnit& u, const std::vector<std::uint32_t>& rays,
                               CastBuffers& s, std::vector<RayHit>& hits) const {
  directions(u, rays, s.sub_dirs);
  hits.resize(rays.size());
  if (!rays.empty()) caster.cast_from(origin(u), s.sub_dirs, camera_.max_range_m, hits);
}

void UnitCaster::count_hits(const CastUnit& u, CastBuffers& s, std::vector<ViewKeyCounts>& out) const {
  for_each_view_hits(
      u, s, [](PackedKey) { return true; },
      [&](std::size_t k, std::vector<PackedKey>& keys) {
        KeyCounts kc;
        count_keys(keys, s.tmp, kc);
        out.push_back({u.views[k], std::move(kc)});
      });
}

}  // namespace qaview::visibility::detail
