#include "visibility/detail/incremental_update.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "qaview/core/angles.hpp"

namespace qaview::visibility::detail {

AzimuthSpan azimuth_span(const Eigen::Vector3d& o, const world::Box3& box) noexcept {
  AzimuthSpan a{std::atan2(0.5 * (box.min.y() + box.max.y()) - o.y(), 0.5 * (box.min.x() + box.max.x()) - o.x()), 1e9,
                -1e9};
  for (int k = 0; k < 4; ++k) {
    const double px = (k & 1 ? box.max.x() : box.min.x()) - o.x(), py = (k & 2 ? box.max.y() : box.min.y()) - o.y();
    const double rel = wrap_pi(std::atan2(py, px) - a.centre);
    a.lo = std::min(a.lo, rel);
    a.hi = std::max(a.hi, rel);
  }
  return a;
}

bool may_see(const topology::Viewpoint& v, const world::CameraParameters& camera, const world::Box3& box) noexcept {
  const Eigen::Vector3d o(v.x, v.y, camera.height_m);
  const Eigen::Vector3d nearest = o.cwiseMax(box.min).cwiseMin(box.max);
  if ((nearest - o).norm() > camera.max_range_m + 1e-3) return false;
  if (o.x() >= box.min.x() && o.x() <= box.max.x() && o.y() >= box.min.y() && o.y() <= box.max.y()) return true;
  const auto [ac, lo, hi] = azimuth_span(o, box);
  const double h = radians(camera.hfov_deg) / 2 + 1e-6;
  const double c = wrap_pi(ac - v.theta);
  for (int k = -1; k <= 1; ++k) {
    const double shift = c + 2 * std::numbers::pi * k;
    if (shift + lo <= h && shift + hi >= -h) return true;
  }
  return false;
}

world::Box3 grown_by_a_voxel(const world::Box3& changed, double resolution) noexcept {
  world::Box3 grown = changed;
  grown.min.array() -= resolution + 1e-6;
  grown.max.array() += resolution + 1e-6;
  return grown;
}

world::Box3 bounding_box(std::span<const world::Box3> boxes) noexcept {
  world::Box3 all;
  for (const auto& b : boxes) {
    if (b.empty()) continue;
    if (all.empty()) {
      all = b;
    } else {
      all.min = all.min.cwiseMin(b.min);
      all.max = all.max.cwiseMax(b.max);
    }
  }
  return all;
}

UpdatePlan plan_update(const std::vector<CastUnit>& units, const std::vector<topology::Viewpoint>& views,
                       const world::CameraParameters& camera, const std::vector<std::uint8_t>& was_inside,
                       const std::vector<std::uint8_t>& inside, std::span<const world::Box3> boxes,
                       bool per_ray_possible) {
  UpdatePlan plan;
  const world::Box3 all = bounding_box(boxes);
  // A view that cannot see the boxes' hull sees none of them: the common case, tested first.
  const auto sees_one = [&](const topology::Viewpoint& v) {
    if (all.empty() || !may_see(v, camera, all)) return false;
    if (boxes.size() == 1) return true;
    return std::any_of(boxes.begin(), boxes.end(),
                       [&](const world::Box3& b) { return !b.empty() && may_see(v, camera, b); });
  };
  for (std::size_t u = 0; u < units.size(); ++u) {
    bool moved = false, sees = false;
    for (std::size_t vi : units[u].views) {
      moved = moved || was_inside[vi] != inside[vi];
      sees = sees || (inside[vi] && sees_one(views[vi]));
    }
    if (moved || (sees && !per_ray_possible))
      plan.whole.push_back(u);
    else if (sees)
      plan.per_ray.push_back(u);
  }
  return plan;
}

std::uint16_t reach_of(const Eigen::Vector3d& origin, const RayHit& hit, const octomap::OcTree& tree,
                       double quantum) noexcept {
  if (!hit.hit) return kUnboundedReach;
  const octomap::point3d c = tree.keyToCoord(hit.key);
  const double d = (Eigen::Vector3d(c.x(), c.y(), c.z()) - origin).norm();
  const double units = std::ceil(d / quantum);
  return units < static_cast<double>(kUnboundedReach) ? static_cast<std::uint16_t>(units) : kUnboundedReach;
}

void rays_through(const Eigen::Vector3d& o, double yaw0, const std::vector<Eigen::Vector2i>& cells,
                  const RayAngles& angles, std::span<const world::Box3> boxes, std::vector<std::uint32_t>& out,
                  const ReachFilter& filter) {
  out.clear();
  const auto& [column_yaw, row_pitch] = angles;
  const std::size_t columns = column_yaw.size(), rows = row_pitch.size();
  constexpr double kEps = 1e-4;  // float directions vs their exact angles
  constexpr float kNever = std::numeric_limits<float>::infinity();
  // Per (column, row): the distance to the nearest box that admits it, marked box by box.
  std::vector<float> nearest(columns * rows, kNever);
  std::vector<std::uint32_t> col_ok, row_ok;
  for (const world::Box3& box : boxes) {
    if (box.empty()) continue;
    const bool over = o.x() >= box.min.x() && o.x() <= box.max.x() && o.y() >= box.min.y() && o.y() <= box.max.y();
    const double dmin = std::hypot(std::max({box.min.x() - o.x(), 0.0, o.x() - box.max.x()}),
                                   std::max({box.min.y() - o.y(), 0.0, o.y() - box.max.y()}));
    const double dmax = std::hypot(std::max(std::abs(box.min.x() - o.x()), std::abs(box.max.x() - o.x())),
                                   std::max(std::abs(box.min.y() - o.y()), std::abs(box.max.y() - o.y())));
    const double zt = box.max.z() - o.z(), zb = box.min.z() - o.z();
    const double elev_hi = std::atan2(zt, zt > 0 ? dmin : dmax), elev_lo = std::atan2(zb, zb < 0 ? dmin : dmax);
    // Rounded down: a ray cannot enter the box closer than this.
    const float near3 =
        static_cast<float>(std::hypot(dmin, std::max({box.min.z() - o.z(), 0.0, o.z() - box.max.z()})) * (1 - 1e-6));
    row_ok.clear();
    for (std::size_t r = 0; r < rows; ++r)
      if (row_pitch[r] >= elev_lo - kEps && row_pitch[r] <= elev_hi + kEps)
        row_ok.push_back(static_cast<std::uint32_t>(r));
    if (row_ok.empty()) continue;
    col_ok.clear();
    if (over) {
      for (std::size_t c = 0; c < columns; ++c) col_ok.push_back(static_cast<std::uint32_t>(c));
    } else {
      const auto [ac, lo, hi] = azimuth_span(o, box);
      for (std::size_t c = 0; c < columns; ++c) {
        const double rel = wrap_pi(yaw0 + column_yaw[c] - ac);
        if (rel >= lo - kEps && rel <= hi + kEps) col_ok.push_back(static_cast<std::uint32_t>(c));
      }
    }
    for (std::uint32_t c : col_ok)
      for (std::uint32_t r : row_ok) {
        float& n = nearest[c * rows + r];
        n = std::min(n, near3);
      }
  }
  const bool by_reach = !filter.reach.empty();
  for (std::size_t n = 0; n < cells.size(); ++n) {
    const float d = nearest[static_cast<std::size_t>(cells[n].x()) * rows + static_cast<std::size_t>(cells[n].y())];
    if (d == kNever) continue;
    if (by_reach && filter.reach[n] != kUnboundedReach &&
        static_cast<double>(d) > filter.reach[n] * filter.quantum + filter.slack)
      continue;  // blocked before every box it could pass through
    out.push_back(static_cast<std::uint32_t>(n));
  }
}

void rays_through(const UnitCaster& caster, const CastUnit& u, std::span<const world::Box3> boxes,
                  std::vector<std::uint32_t>& out, const ReachFilter& filter) {
  rays_through(caster.origin(u).cast<double>(), u.yaw, caster.cells(u), caster.angles(u), boxes, out, filter);
}

std::vector<ViewDelta> net_deltas(const CastUnit& u, const RayDelta& d, const PanoramicRayGrid* pano) {
  std::vector<ViewDelta> out;
  std::vector<std::uint64_t> code;  // key << 1 | (1 = a ray now hits it, 0 = a ray no longer does)
  for (std::size_t k = 0; k < u.views.size(); ++k) {
    code.clear();
    for (std::size_t i = 0; i < d.rays.size(); ++i) {
      const RayHit &a = d.before[i], &b = d.after[i];
      if (a.hit == b.hit && (!a.hit || a.key == b.key)) continue;
      if (u.panoramic && !in_window(u, k, pano->cells()[d.rays[i]].x(), *pano)) continue;
      if (a.hit) code.push_back(pack(a.key) << 1);
      if (b.hit) code.push_back(pack(b.key) << 1 | 1);
    }
    if (code.empty()) continue;
    std::sort(code.begin(), code.end());
    std::vector<KeyDelta> net;
    for (std::size_t i = 0; i < code.size();) {
      const PackedKey key = code[i] >> 1;
      long n = 0;
      for (; i < code.size() && code[i] >> 1 == key; ++i) n += (code[i] & 1) ? 1 : -1;
      if (n != 0) net.push_back({key, n});
    }
    if (!net.empty()) out.push_back({u.views[k], std::move(net)});
  }
  return out;
}

}  // namespace qaview::visibility::detail
