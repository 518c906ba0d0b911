#include "qaview/experiment/judge.hpp"

#include <algorithm>
#include <cmath>
#include <unordered_map>

#include <octomap/OcTreeKey.h>

#include "qaview/core/error.hpp"

namespace qaview::experiment {

namespace {

/// Centre of the voxel with finest-resolution key `k` (keys 32768 + n cover [n·res, (n+1)·res)).
Eigen::Vector3d key_centre(const octomap::OcTreeKey& k, double resolution) {
  return {(static_cast<double>(k[0]) - 32768.0 + 0.5) * resolution,
          (static_cast<double>(k[1]) - 32768.0 + 0.5) * resolution,
          (static_cast<double>(k[2]) - 32768.0 + 0.5) * resolution};
}

void check_frame(const sim::RgbFrame& frame) {
  const auto n = static_cast<std::size_t>(frame.labels.width) * static_cast<std::size_t>(frame.labels.height);
  if (frame.labels.width != frame.intrinsics.width || frame.labels.height != frame.intrinsics.height)
    throw InvalidArgument("frame", "label image size differs from the intrinsics");
  if (frame.labels.instance.size() != n || frame.depth_m.size() != n || frame.voxels.size() != n)
    throw InvalidArgument("frame", "label, depth or voxel image does not have width x height pixels");
}

}  // namespace

Validation JudgeOptions::validate() const {
  if (min_target_pixels < 1) return invalid("min_target_pixels", "must be >= 1");
  if (!(min_prior_mass_fraction > 0 && min_prior_mass_fraction <= 1))
    return invalid("min_prior_mass_fraction", "must be in (0, 1]");
  if (!(max_distance_m > 0)) return invalid("max_distance_m", "must be > 0");
  if (!(depth_tolerance_m >= 0)) return invalid("depth_tolerance_m", "must be >= 0");
  return std::nullopt;
}

double shown_mass_fraction(const sim::RgbFrame& frame, const world::InformationField& field, double resolution,
                           const JudgeOptions& options) {
  throw_if_invalid(options.validate(), "JudgeOptions");
  check_frame(frame);
  if (!(field.total_weight > 0)) return 0;
  const Eigen::Isometry3d optical_from_map = frame.camera.pose.inverse();
  const Eigen::Vector3d origin = frame.camera.pose.translation();
  const auto& in = frame.intrinsics;
  // Per cell (the x, y key of a column): its field mass and whether any of its voxels is shown.
  struct Cell {
    double weight = 0;
    bool shown = false;
  };
  std::unordered_map<std::uint32_t, Cell> cells;
  for (const auto& v : field.voxels) {
    Cell& cell = cells[(static_cast<std::uint32_t>(v.key[0]) << 16) | v.key[1]];
    cell.weight += v.weight;
    if (cell.shown) continue;
    const Eigen::Vector3d centre = key_centre(v.key, resolution);
    const Eigen::Vector3d p = optical_from_map * centre;
    const double range = p.norm();
    if (p.z() <= 0 || range > options.max_distance_m) continue;
    const long u = std::lround(in.fx * p.x() / p.z() + in.cx);
    const long r = std::lround(in.fy * p.y() / p.z() + in.cy);
    if (u < 0 || r < 0 || u >= in.width || r >= in.height) continue;
    const float d =
        frame.depth_m[static_cast<std::size_t>(r) * static_cast<std::size_t>(in.width) + static_cast<std::size_t>(u)];
    // A ray to the centre of a voxel on a floor or a table top crosses half a voxel of it first:
    // resolution / 2 / sin(elevation) along the ray (elevation at least ~6 degrees), in depth.
    const double sin_elevation = std::max(0.1, std::abs(centre.z() - origin.z()) / range);
    const double tolerance = options.depth_tolerance_m + 0.5 * resolution / sin_elevation * p.z() / range;
    // Nothing in range along the pixel, or the first surface lies at or behind the voxel.
    if (d <= 0 || !std::isfinite(d) || d + tolerance >= p.z()) cell.shown = true;
  }
  double shown = 0;
  for (const auto& [key, cell] : cells)
    if (cell.shown) shown += cell.weight;
  return std::min(1.0, shown / field.total_weight);
}

double pixel_mass_fraction(const sim::RgbFrame& frame, const world::InformationField& field) {
  check_frame(frame);
  if (!(field.total_weight > 0)) return 0;
  octomap::KeySet seen;
  for (std::size_t i = 0; i < frame.depth_m.size(); ++i)
    if (frame.depth_m[i] > 0) seen.insert(frame.voxels[i]);
  double shown = 0;
  for (const auto& v : field.voxels)
    if (seen.count(v.key)) shown += v.weight;
  return std::min(1.0, shown / field.total_weight);
}

Verdict judge(const sim::RgbFrame& frame, bool truth_yes, std::span<const sim::InstanceId> targets,
              const world::InformationField& prior_field, const world::InformationField& true_field, double resolution,
              const JudgeOptions& options) {
  throw_if_invalid(options.validate(), "JudgeOptions");
  check_frame(frame);
  Verdict v;
  v.truth_yes = truth_yes;
  for (const auto id : frame.labels.instance)
    if (id != 0 && std::find(targets.begin(), targets.end(), id) != targets.end()) ++v.target_pixels;
  v.prior_mass_shown = shown_mass_fraction(frame, prior_field, resolution, options);
  v.true_mass_shown = pixel_mass_fraction(frame, true_field);
  v.decisive =
      truth_yes ? v.target_pixels >= options.min_target_pixels : v.prior_mass_shown >= options.min_prior_mass_fraction;
  return v;
}

}  // namespace qaview::experiment
