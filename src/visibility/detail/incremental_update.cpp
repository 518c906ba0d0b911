#include "visibility/detail/incremental_update.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <numbers>

#include "qaview/core/angles.hpp"

namespace qaview::visibility::detail {

AzimuthSpan azimuth_span(const Eigen::Vector3d& o, const world::Box3& box) noexcept {
  const Eigen::Vector2d c(0.5 * (box.min.x() + box.max.x()) - o.x(), 0.5 * (box.min.y() + box.max.y()) - o.y());
  // The corners seen farthest clockwise and counter-clockwise: from outside the footprint they
  // span less than a half turn, so the sign of a cross product orders them.
  const auto corner = [&](int k) {
    return Eigen::Vector2d((k & 1 ? box.max.x() : box.min.x()) - o.x(), (k & 2 ? box.max.y() : box.min.y()) - o.y());
  };
  const auto cross = [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); };
  Eigen::Vector2d cw = corner(0), ccw = cw;
  for (int k = 1; k < 4; ++k) {
    const Eigen::Vector2d p = corner(k);
    if (cross(cw, p) < 0) cw = p;
    if (cross(ccw, p) > 0) ccw = p;
  }
  return {std::atan2(c.y(), c.x()), std::min(0.0, std::atan2(cross(c, cw), c.dot(cw))),
          std::max(0.0, std::atan2(cross(c, ccw), c.dot(ccw)))};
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

world::Box3 grown_for_rounding(const world::Box3& changed, double resolution) noexcept {
  world::Box3 grown = changed;
  grown.min.array() -= 0.01 * resolution + 1e-6;
  grown.max.array() += 0.01 * resolution + 1e-6;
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
                       bool per_ray_possible, std::span<const world::Box3> unit_bounds) {
  UpdatePlan plan;
  const world::Box3 all = bounding_box(boxes);
  // A view that cannot see the boxes' hull sees none of them: the common case, tested first.
  const auto sees_one = [&](const topology::Viewpoint& v, const world::Box3* within) {
    if (all.empty() || !may_see(v, camera, all)) return false;
    if (boxes.size() == 1 && !within) return true;
    return std::any_of(boxes.begin(), boxes.end(), [&](const world::Box3& b) {
      return !b.empty() && (!within || b.intersects(*within)) && may_see(v, camera, b);
    });
  };
  for (std::size_t u = 0; u < units.size(); ++u) {
    const world::Box3* within = unit_bounds.empty() ? nullptr : &unit_bounds[u];
    const bool bounded_out = within && (within->empty() || !within->intersects(all));
    bool moved = false, sees = false;
    for (std::size_t vi : units[u].views) {
      moved = moved || was_inside[vi] != inside[vi];
      sees = sees || (!bounded_out && inside[vi] && sees_one(views[vi], within));
    }
    if (moved || (sees && !per_ray_possible))
      plan.whole.push_back(u);
    else if (sees)
      plan.per_ray.push_back(u);
  }
  return plan;
}

void rays_through(const Eigen::Vector3d& o, double yaw0, const RayAngles& angles, double max_range_m,
                  std::span<const world::Box3> boxes, std::vector<std::uint32_t>& out, const ReachFilter& filter,
                  ThroughScratch& s, std::vector<std::uint32_t>* slots) {
  out.clear();
  if (slots) slots->clear();
  const auto& column_yaw = angles.column_yaw;
  const auto& row_pitch = angles.row_pitch;
  const std::size_t columns = column_yaw.size(), rows = row_pitch.size();
  if (columns == 0 || rows == 0) return;
  constexpr double kEps = 1e-4;  // float directions vs their exact angles
  constexpr double kPi = std::numbers::pi;
  constexpr float kNever = std::numeric_limits<float>::infinity();
  if (s.nearest.size() != columns * rows) s.nearest.assign(columns * rows, kNever);
  s.marked.clear();
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const double yaw0_wrapped = wrap_pi(yaw0);
  // tan(atan2(z, d)) for d >= 0, ±infinity straight up or down.
  const auto slope = [](double z, double d) { return d > 0 ? z / d : (z > 0 ? kInf : z < 0 ? -kInf : 0.0); };
  // Appends the indices `order[i]` of the sorted angles within [a, b].
  const auto within = [](const std::vector<double>& sorted, const std::vector<std::uint32_t>& order, double a, double b,
                         std::vector<std::uint32_t>& to) {
    const auto first = std::lower_bound(sorted.begin(), sorted.end(), a);
    const auto last = std::upper_bound(first, sorted.end(), b);
    for (auto it = first; it != last; ++it) to.push_back(order[static_cast<std::size_t>(it - sorted.begin())]);
  };
  // The horizontal wedge of a ray set narrower than a half turn: boxes wholly outside one of its
  // edges' half-planes are skipped before any trigonometry.
  const double yaw_lo = angles.sorted_yaw.front(), yaw_hi = angles.sorted_yaw.back();
  const bool wedge = yaw_hi - yaw_lo < kPi - 4 * kEps;
  const double a_lo = yaw0 + yaw_lo - kEps, a_hi = yaw0 + yaw_hi + kEps;
  const Eigen::Vector2d d_lo(std::cos(a_lo), std::sin(a_lo)), d_hi(std::cos(a_hi), std::sin(a_hi));
  for (const world::Box3& box : boxes) {
    if (box.empty()) continue;
    const bool over = o.x() >= box.min.x() && o.x() <= box.max.x() && o.y() >= box.min.y() && o.y() <= box.max.y();
    const double dmin = std::hypot(std::max({box.min.x() - o.x(), 0.0, o.x() - box.max.x()}),
                                   std::max({box.min.y() - o.y(), 0.0, o.y() - box.max.y()}));
    const double near = std::hypot(dmin, std::max({box.min.z() - o.z(), 0.0, o.z() - box.max.z()}));
    if (near > max_range_m + 1e-6) continue;  // beyond every ray's range
    if (wedge && !over) {
      bool right_of_lo = true, left_of_hi = true;
      for (int k = 0; k < 4; ++k) {
        const Eigen::Vector2d p((k & 1 ? box.max.x() : box.min.x()) - o.x(),
                                (k & 2 ? box.max.y() : box.min.y()) - o.y());
        right_of_lo = right_of_lo && d_lo.x() * p.y() - d_lo.y() * p.x() < 0;
        left_of_hi = left_of_hi && d_hi.x() * p.y() - d_hi.y() * p.x() > 0;
      }
      if (right_of_lo || left_of_hi) continue;  // outside the wedge
    }
    const double dmax = std::hypot(std::max(std::abs(box.min.x() - o.x()), std::abs(box.max.x() - o.x())),
                                   std::max(std::abs(box.min.y() - o.y()), std::abs(box.max.y() - o.y())));
    // The elevation interval [atan2(zb, ·), atan2(zt, ·)] widened by kEps, as tangents (rows by
    // the tangent of their pitch: no trigonometry per box).
    const double zt = box.max.z() - o.z(), zb = box.min.z() - o.z();
    const double t_hi = slope(zt, zt > 0 ? dmin : dmax), t_lo = slope(zb, zb < 0 ? dmin : dmax);
    const double e = std::tan(kEps);
    const double up = 1 - t_hi * e, down = 1 + t_lo * e;
    const double t_hi_wide = std::isfinite(t_hi) && up > 0 ? (t_hi + e) / up : kInf;
    const double t_lo_wide = std::isfinite(t_lo) && down > 0 ? (t_lo - e) / down : -kInf;
    // Rounded down: a ray cannot enter the box closer than this.
    const float near3 = static_cast<float>(near * (1 - 1e-6));
    s.row_ok.clear();
    within(angles.sorted_tan_pitch, angles.rows_by_pitch, t_lo_wide, t_hi_wide, s.row_ok);
    if (s.row_ok.empty()) continue;
    s.col_ok.clear();
    if (over) {
      for (std::size_t c = 0; c < columns; ++c) s.col_ok.push_back(static_cast<std::uint32_t>(c));
    } else {
      // The box's azimuth interval relative to yaw0 (narrower than a half turn outside the box),
      // and its copies a turn away.
      const auto [ac, lo, hi] = azimuth_span(o, box);
      double c = ac - yaw0_wrapped;
      if (c >= kPi)
        c -= 2 * kPi;
      else if (c < -kPi)
        c += 2 * kPi;
      for (const double turn : {-2 * kPi, 0.0, 2 * kPi})
        within(angles.sorted_yaw, angles.columns_by_yaw, c + lo - kEps + turn, c + hi + kEps + turn, s.col_ok);
    }
    for (std::uint32_t c : s.col_ok)
      for (std::uint32_t r : s.row_ok) {
        const std::uint32_t cell = c * static_cast<std::uint32_t>(rows) + r;
        float& n = s.nearest[cell];
        if (n == kNever) s.marked.push_back(cell);
        n = std::min(n, near3);
      }
  }
  // The kept rays as bits by ray index, read out in order (no sort).
  const bool sparse = !filter.hits.empty() && !filter.rays.empty();
  const bool by_reach = !filter.hits.empty() && !sparse;
  // A ray blocked before every box it could pass through is not kept.
  const auto reaches = [&](float d, std::uint32_t code) {
    return static_cast<double>(d) <= filter.record->reach_m(code) + filter.slack;
  };
  s.kept.assign((columns * rows + 63) / 64, 0);
  if (sparse && s.ray_nearest.size() != columns * rows) s.ray_nearest.resize(columns * rows);
  for (const std::uint32_t cell : s.marked) {
    const float d = s.nearest[cell];
    s.nearest[cell] = kNever;  // ready for the next call
    const std::uint32_t n = angles.ray_at[cell];
    if (n == RayAngles::kNoRay) continue;
    if (by_reach && !reaches(d, filter.hits[n])) continue;
    if (sparse) s.ray_nearest[n] = d;
    s.kept[n / 64] |= std::uint64_t{1} << (n % 64);
  }
  // Read out in ray order; a sparse filter's rays are sorted too, so its entries are found by a
  // galloping search forward from the last one (kept rays come in runs: a few steps each).
  auto next = filter.rays.begin();
  const auto end = filter.rays.end();
  const auto forward = [&](std::uint32_t n) {
    auto lo = next, hi = next;
    for (std::ptrdiff_t step = 1; hi != end && *hi < n; step *= 2) {
      lo = hi;
      hi = end - hi > step ? hi + step : end;
    }
    return std::lower_bound(lo, hi, n);
  };
  for (std::size_t w = 0; w < s.kept.size(); ++w)
    for (std::uint64_t bits = s.kept[w]; bits != 0; bits &= bits - 1) {
      const auto n = static_cast<std::uint32_t>(w * 64 + static_cast<std::size_t>(std::countr_zero(bits)));
      if (sparse) {
        next = forward(n);
        if (next == end) return;
        if (*next != n) continue;
        const auto slot = static_cast<std::uint32_t>(next - filter.rays.begin());
        if (!reaches(s.ray_nearest[n], filter.hits[slot])) continue;
        if (slots) slots->push_back(slot);
      }
      out.push_back(n);
    }
}

void rays_through(const UnitCaster& caster, const CastUnit& u, std::span<const world::Box3> boxes,
                  std::vector<std::uint32_t>& out, const ReachFilter& filter, ThroughScratch* scratch,
                  std::vector<std::uint32_t>* slots) {
  ThroughScratch local;
  rays_through(caster.origin(u).cast<double>(), u.yaw, caster.angles(u), caster.max_range_m(), boxes, out, filter,
               scratch ? *scratch : local, slots);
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
