#include "qaview/experiment/judge.hpp"

#include <algorithm>
#include <cmath>
#include <unordered_map>
#include <unordered_set>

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

std::vector<std::uint32_t> shown_columns(const sim::RgbFrame& frame, const world::InformationField& field,
                                         double resolution, const JudgeOptions& options) {
  throw_if_invalid(options.validate(), "JudgeOptions");
  check_frame(frame);
  const Eigen::Isometry3d optical_from_map = frame.camera.pose.inverse();
  const Eigen::Vector3d origin = frame.camera.pose.translation();
  const auto& in = frame.intrinsics;
  // A column is shown when any of its voxels is.
  std::unordered_set<std::uint32_t> shown;
  for (const auto& v : field.voxels) {
    const std::uint32_t column = column_of(v.key);
    if (shown.count(column)) continue;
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
    if (d <= 0 || !std::isfinite(d) || d + tolerance >= p.z()) shown.insert(column);
  }
  std::vector<std::uint32_t> out(shown.begin(), shown.end());
  std::sort(out.begin(), out.end());
  return out;
}

double column_mass_fraction(const world::InformationField& field, std::span<const std::uint32_t> columns) {
  if (!(field.total_weight > 0)) return 0;
  double shown = 0;
  for (const auto& v : field.voxels)
    if (std::binary_search(columns.begin(), columns.end(), column_of(v.key))) shown += v.weight;
  return std::min(1.0, shown / field.total_weight);
}

double shown_mass_fraction(const sim::RgbFrame& frame, const world::InformationField& field, double resolution,
                           const JudgeOptions& options) {
  if (!(field.total_weight > 0)) {
    throw_if_invalid(options.validate(), "JudgeOptions");
    check_frame(frame);
    return 0;
  }
  return column_mass_fraction(field, shown_columns(frame, field, resolution, options));
}

TargetInView target_in_view(const sim::RgbFrame& frame, std::span<const sim::InstanceId> targets) {
  check_frame(frame);
  struct Box {
    std::size_t pixels = 0;
    int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  };
  std::unordered_map<sim::InstanceId, Box> boxes;
  const int w = frame.labels.width, h = frame.labels.height;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const auto id =
          frame.labels
              .instance[static_cast<std::size_t>(y) * static_cast<std::size_t>(w) + static_cast<std::size_t>(x)];
      if (id == 0 || std::find(targets.begin(), targets.end(), id) == targets.end()) continue;
      Box& b = boxes[id];
      if (b.pixels++ == 0) {
        b.x0 = b.x1 = x;
        b.y0 = b.y1 = y;
      }
      b.x0 = std::min(b.x0, x), b.x1 = std::max(b.x1, x), b.y0 = std::min(b.y0, y), b.y1 = std::max(b.y1, y);
    }
  TargetInView out;
  for (const auto& [id, b] : boxes)
    if (b.pixels > out.pixels) {
      out.pixels = b.pixels;
      out.inside = b.x0 > 0 && b.y0 > 0 && b.x1 < w - 1 && b.y1 < h - 1;
    }
  return out;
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
