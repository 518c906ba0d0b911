#include "qaview/sim/depth_camera.hpp"

#include <cmath>

#include "qaview/core/angles.hpp"
#include "qaview/core/error.hpp"
#include "sim/detail/pinhole_rays.hpp"

namespace qaview::sim {

Validation DepthCameraOptions::validate() const {
  if (auto v = detail::validate_pinhole(width, height, hfov_deg, vfov_deg, height_m, pitch_deg)) return v;
  if (!(std::isfinite(min_range_m) && min_range_m >= 0)) return invalid("min_range_m", "must be finite and >= 0");
  if (!(std::isfinite(max_range_m) && max_range_m > min_range_m))
    return invalid("max_range_m", "must be finite and > min_range_m");
  if (!(std::isfinite(noise_sigma_per_m2) && noise_sigma_per_m2 >= 0))
    return invalid("noise_sigma_per_m2", "must be finite and >= 0");
  return std::nullopt;
}

std::size_t DepthImage::returns() const {
  std::size_t n = 0;
  for (const float d : depth_m) n += d > 0;
  return n;
}

std::vector<std::uint16_t> DepthImage::millimetres() const {
  std::vector<std::uint16_t> mm(depth_m.size(), 0);
  for (std::size_t i = 0; i < depth_m.size(); ++i)
    if (depth_m[i] > 0) mm[i] = static_cast<std::uint16_t>(std::min(65535.0, std::round(1000.0 * depth_m[i])));
  return mm;
}

DepthCamera::DepthCamera(const TrueWorld& truth, DepthCameraOptions options)
    : truth_(&truth), options_(std::move(options)) {
  throw_if_invalid(options_.validate(), "DepthCameraOptions");
  intrinsics_ =
      execution::PinholeIntrinsics::from_fov(options_.width, options_.height, options_.hfov_deg, options_.vfov_deg);
  auto rays = detail::make_pinhole_rays(intrinsics_);
  rays_ = std::move(rays.rays);
  pixel_ = std::move(rays.pixel);
  // Ray length per metre of depth, for the range cut's quick test.
  length_per_depth_.reserve(pixel_.size());
  const auto w = static_cast<std::uint32_t>(intrinsics_.width);
  for (const std::uint32_t p : pixel_)
    length_per_depth_.push_back(
        static_cast<float>(detail::ray_length(intrinsics_, static_cast<int>(p % w), static_cast<int>(p / w), 1.0f)));
}

Eigen::Isometry3d DepthCamera::pose_of(const execution::Pose2D& robot) const {
  return execution::camera_pose(robot, options_.height_m, radians(options_.pitch_deg));
}

DepthImage DepthCamera::render(const Eigen::Isometry3d& pose, double stamp, std::optional<std::uint64_t> noise_seed,
                               LabelImage* labels) const {
  DepthImage img;
  img.intrinsics = intrinsics_;
  img.pose = pose;
  img.stamp = stamp;
  img.depth_m.assign(pixel_.size(), 0.0f);
  if (labels) {
    labels->width = intrinsics_.width;
    labels->height = intrinsics_.height;
    labels->instance.assign(pixel_.size(), 0);
    labels->class_id.assign(pixel_.size(), 0);
  }
  const std::vector<LabelInstance>& instances = truth_->labels().instances();
  // The noise may carry a return past the range: cast a little farther and cut after the noise.
  const double slack = noise_seed ? 6.0 * options_.noise_sigma_per_m2 * options_.max_range_m * options_.max_range_m : 0;
  const auto w = static_cast<std::uint32_t>(intrinsics_.width);
  const double near = options_.max_range_m * (1 - 1e-6), far = options_.max_range_m * (1 + 1e-6);
  detail::cast_pinhole(*truth_, rays_, pose, options_.max_range_m + slack,
                       [&](std::size_t first, std::span<const SurfaceHit> hits, std::span<const Eigen::Vector3f>) {
                         for (std::size_t k = 0; k < hits.size(); ++k) {
                           if (!hits[k].hit) continue;
                           const std::size_t i = first + k;
                           // The surface lies inside the voxel (a voxel is occupied because one
                           // passes through it): the middle of the ray's chord through it.
                           const double t = 0.5 * (static_cast<double>(hits[k].distance_m) + hits[k].exit_m);
                           double z = t * static_cast<double>(rays_[i].z());  // z(): cos to the axis
                           if (noise_seed)
                             z += options_.noise_sigma_per_m2 * z * z * detail::normal_variate(*noise_seed, pixel_[i]);
                           const float d = static_cast<float>(z);
                           // The rule of back_project(): depth >= min range, ray length <= max range.
                           if (!(d > 0) || d < options_.min_range_m) continue;
                           // The ray length to within 1e-7 (the per-pixel factor is a float);
                           // exactly as back_project() computes it only near the range.
                           const double length = static_cast<double>(d) * length_per_depth_[i];
                           if (length > far) continue;
                           if (length >= near) {
                             const int u = static_cast<int>(pixel_[i] % w), v = static_cast<int>(pixel_[i] / w);
                             if (detail::ray_length(intrinsics_, u, v, d) > options_.max_range_m) continue;
                           }
                           img.depth_m[pixel_[i]] = d;
                           if (labels) {
                             const InstanceId inst = truth_->instance_at(hits[k].key);
                             labels->instance[pixel_[i]] = inst;
                             labels->class_id[pixel_[i]] = instances[inst].class_id;
                           }
                         }
                       });
  return img;
}

execution::DepthFrame DepthCamera::to_frame(const DepthImage& image) const {
  return execution::back_project(image.depth_m, image.intrinsics, image.pose, image.stamp, options_.min_range_m,
                                 options_.max_range_m);
}

}  // namespace qaview::sim
