#include "qaview/execution/presence.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <unordered_set>

#include "qaview/core/error.hpp"

namespace qaview::execution {

namespace {

bool probability(double p) {
  return std::isfinite(p) && p >= 0 && p <= 1;
}

}  // namespace

double PresenceOptions::prior_for(const std::string& location, const std::string& target) const {
  if (const auto it = prior_by_location.find(location); it != prior_by_location.end()) return it->second;
  if (const auto it = prior_by_target.find(target); it != prior_by_target.end()) return it->second;
  return prior;
}

double PresenceOptions::detection_range_for(const std::string& target) const {
  const auto it = detection_range_by_target.find(target);
  return it != detection_range_by_target.end() ? it->second : detection_range_m;
}

Validation PresenceOptions::validate() const {
  if (!probability(prior)) return invalid("prior", "must be a probability in [0, 1]");
  for (const auto& [target, p] : prior_by_target)
    if (!probability(p)) return invalid("prior_by_target." + target, "must be a probability in [0, 1]");
  for (const auto& [location, p] : prior_by_location)
    if (!probability(p)) return invalid("prior_by_location." + location, "must be a probability in [0, 1]");
  if (!(std::isfinite(recall) && recall > 0 && recall <= 1)) return invalid("recall", "must be in (0, 1]");
  if (!(std::isfinite(no_threshold) && no_threshold > 0 && no_threshold < 1))
    return invalid("no_threshold", "must be in (0, 1)");
  if (!probability(min_confidence)) return invalid("min_confidence", "must be in [0, 1]");
  if (!(std::isfinite(detection_range_m) && detection_range_m > 0))
    return invalid("detection_range_m", "must be finite and > 0 metres");
  for (const auto& [target, r] : detection_range_by_target)
    if (!(std::isfinite(r) && r > 0))
      return invalid("detection_range_by_target." + target, "must be finite and > 0 metres");
  if (!(std::isfinite(min_gain) && min_gain > 0 && min_gain < 1)) return invalid("min_gain", "must be in (0, 1)");
  if (!(std::isfinite(travel_speed_mps) && travel_speed_mps > 0))
    return invalid("travel_speed_mps", "must be finite and > 0");
  if (!(std::isfinite(turn_rate_rps) && turn_rate_rps > 0)) return invalid("turn_rate_rps", "must be finite and > 0");
  if (!(std::isfinite(look_overhead_s) && look_overhead_s >= 0))
    return invalid("look_overhead_s", "must be finite and >= 0 seconds");
  if (look_rays_h < 1 || look_rays_h > 4096) return invalid("look_rays_h", "must be in [1, 4096]");
  if (look_rays_v < 1 || look_rays_v > 4096) return invalid("look_rays_v", "must be in [1, 4096]");
  if (shortlist < 1 || shortlist > 100000) return invalid("shortlist", "must be in [1, 100000]");
  if (observable_views < 1 || observable_views > 100000) return invalid("observable_views", "must be in [1, 100000]");
  if (dense_candidates < 1 || dense_candidates > 100000) return invalid("dense_candidates", "must be in [1, 100000]");
  if (!(std::isfinite(replan_period_s) && replan_period_s >= 0))
    return invalid("replan_period_s", "must be finite and >= 0 seconds");
  if (max_reframes < 0 || max_reframes > 100) return invalid("max_reframes", "must be in [0, 100]");
  if (confirmations < 0 || confirmations > max_reframes)
    return invalid("confirmations", "must be in [0, max_reframes]");
  if (max_looks < 1 || max_looks > 1000) return invalid("max_looks", "must be in [1, 1000]");
  return std::nullopt;
}

std::optional<std::size_t> column_cell(const world::VoxelMap& voxels, const world::MapGeometry& grid,
                                       const octomap::OcTreeKey& key) {
  const Eigen::Vector3d c = voxels.center(key);
  const Eigen::Vector2i cell = grid.world_to_cell({c.x(), c.y()});
  if (!grid.contains(cell.x(), cell.y())) return std::nullopt;
  return grid.index(cell.x(), cell.y());
}

std::vector<std::size_t> cells_seen(const world::VoxelMap& voxels, std::span<const octomap::OcTreeKey> visible,
                                    const Eigen::Vector3d& camera, const world::MapGeometry& grid, double range_m) {
  std::unordered_set<std::size_t> cells;
  for (const auto& key : visible) {
    if ((voxels.center(key) - camera).norm() > range_m) continue;
    if (const auto cell = column_cell(voxels, grid, key)) cells.insert(*cell);
  }
  std::vector<std::size_t> out(cells.begin(), cells.end());
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<std::size_t> cells_shown(const visibility::RayCaster& caster, const world::VoxelMap& m3d,
                                     const visibility::CameraRayGrid& rays, double x, double y, double theta,
                                     const world::InformationField& field, const world::MapGeometry& grid,
                                     double range_m) {
  const world::CameraParameters& camera = rays.camera();
  std::vector<Eigen::Vector3f> directions;
  rays.directions(theta, directions);
  std::vector<visibility::RayHit> hits(directions.size());
  const Eigen::Vector3f origin = rays.origin(x, y);
  const double reach = std::min(range_m, camera.max_range_m);
  caster.cast_from(origin, directions, reach, hits);
  // The distance to the first hit of ray (i, j), infinity without one.
  const int w = camera.rays_h, h = camera.rays_v;
  std::vector<double> depth(static_cast<std::size_t>(w) * static_cast<std::size_t>(h),
                            std::numeric_limits<double>::infinity());
  const Eigen::Vector3d o = origin.cast<double>();
  for (std::size_t n = 0; n < hits.size(); ++n)
    if (hits[n].hit) {
      const Eigen::Vector2i ij = rays.cells()[n];
      depth[static_cast<std::size_t>(ij.y()) * static_cast<std::size_t>(w) + static_cast<std::size_t>(ij.x())] =
          (m3d.center(hits[n].key) - o).norm();
    }
  const double hfov = camera.hfov_deg * std::numbers::pi / 180, vfov = camera.vfov_deg * std::numbers::pi / 180;
  const double pitch0 = camera.pitch_deg * std::numbers::pi / 180;
  const double half_voxel = 0.5 * m3d.resolution();
  std::unordered_set<std::size_t> cells;
  for (const auto& v : field.voxels) {
    const Eigen::Vector3d c = m3d.center(v.key);
    const Eigen::Vector3d d = c - o;
    const double range = d.norm();
    if (range > reach || range <= 0) continue;
    const double yaw = std::remainder(std::atan2(d.y(), d.x()) - theta, 2 * std::numbers::pi);
    const double pitch = std::atan2(d.z(), std::hypot(d.x(), d.y())) - pitch0;
    const long i = w > 1 ? std::lround((0.5 * hfov - yaw) * (w - 1) / hfov) : 0;
    const long j = h > 1 ? std::lround((0.5 * vfov - pitch) * (h - 1) / vfov) : 0;
    if (i < 0 || j < 0 || i >= w || j >= h) continue;
    const double sin_elevation = std::max(0.1, std::abs(d.z()) / range);
    const double tolerance = 0.075 + half_voxel / sin_elevation;
    if (depth[static_cast<std::size_t>(j) * static_cast<std::size_t>(w) + static_cast<std::size_t>(i)] + tolerance <
        range)
      continue;  // something in front of it
    const Eigen::Vector2i cell = grid.world_to_cell({c.x(), c.y()});
    if (grid.contains(cell.x(), cell.y())) cells.insert(grid.index(cell.x(), cell.y()));
  }
  std::vector<std::size_t> out(cells.begin(), cells.end());
  std::sort(out.begin(), out.end());
  return out;
}

PresenceBelief::PresenceBelief(double prior, double recall) : prior_(prior), recall_(recall) {
  if (!probability(prior)) throw InvalidArgument("prior", "must be a probability in [0, 1]");
  if (!(std::isfinite(recall) && recall > 0 && recall <= 1)) throw InvalidArgument("recall", "must be in (0, 1]");
}

void PresenceBelief::set_field(const world::InformationField& field, const world::VoxelMap& voxels,
                               const world::MapGeometry& grid, const std::unordered_set<std::size_t>* observable) {
  mass_.clear();
  double total = 0, kept = 0;
  for (const auto& v : field.voxels)
    if (const auto cell = column_cell(voxels, grid, v.key)) {
      total += v.weight;
      if (observable && !observable->count(*cell)) continue;
      mass_[*cell] += v.weight;
      kept += v.weight;
    }
  unobservable_ = total > 0 ? 1 - kept / total : 0.0;
  if (kept <= 0) {
    mass_.clear();
    return;
  }
  for (auto& [cell, m] : mass_) m /= kept;
}

double PresenceBelief::observe_absent(std::span<const std::size_t> seen) {
  double shown = 0;
  std::unordered_set<std::size_t> once;
  for (const std::size_t cell : seen) {
    const auto m = mass_.find(cell);
    if (m == mass_.end() || !once.insert(cell).second) continue;
    shown += m->second;
    auto [it, fresh] = residual_.try_emplace(cell, 1.0);
    it->second *= 1 - recall_;
  }
  return shown;
}

double PresenceBelief::residual(std::size_t cell) const noexcept {
  const auto it = residual_.find(cell);
  return it == residual_.end() ? 1.0 : it->second;
}

double PresenceBelief::mass(std::size_t cell) const noexcept {
  const auto it = mass_.find(cell);
  return it == mass_.end() ? 0.0 : it->second;
}

double PresenceBelief::residual_mass() const noexcept {
  double m = 0;
  for (const auto& [cell, mc] : mass_) m += mc * residual(cell);
  return m;
}

double PresenceBelief::p_present() const noexcept {
  if (found_) return 1.0;
  if (mass_.empty()) return prior_;  // nothing observable: no look can tell
  const double pm = prior_ * residual_mass();
  const double denominator = pm + (1 - prior_);
  return denominator > 0 ? pm / denominator : 0.0;
}

double PresenceBelief::mass_seen() const noexcept {
  double m = 0;
  for (const auto& [cell, f] : residual_) m += mass(cell);
  return m;
}

double PresenceBelief::gain(std::span<const std::size_t> cells) const {
  double g = 0;
  std::unordered_set<std::size_t> once;
  for (const std::size_t cell : cells)
    if (once.insert(cell).second) g += mass(cell) * residual(cell);
  return recall_ * g;
}

world::InformationField PresenceBelief::residual_field(const world::InformationField& field,
                                                       const world::VoxelMap& voxels,
                                                       const world::MapGeometry& grid) const {
  world::InformationField out;
  out.voxels.reserve(field.voxels.size());
  for (const auto& v : field.voxels) {
    const auto cell = column_cell(voxels, grid, v.key);
    const double w = v.weight * (cell ? residual(*cell) : 1.0);
    if (w <= 0) continue;
    out.voxels.push_back({v.key, w});
    out.total_weight += w;
  }
  return out;
}

}  // namespace qaview::execution
