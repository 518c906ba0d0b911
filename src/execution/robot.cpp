#include "qaview/execution/robot.hpp"

#include <chrono>
#include <cmath>
#include <thread>

#include "qaview/core/angles.hpp"
#include "qaview/core/error.hpp"

namespace qaview::execution {

double SteadyClock::now() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

void SteadyClock::sleep_until(double t) {
  const double dt = t - now();
  if (dt > 0) std::this_thread::sleep_for(std::chrono::duration<double>(dt));
}

std::string to_string(NavigationStatus status) {
  switch (status) {
    case NavigationStatus::Idle:
      return "idle";
    case NavigationStatus::Active:
      return "active";
    case NavigationStatus::Reached:
      return "reached";
    case NavigationStatus::Failed:
      return "failed";
    case NavigationStatus::Cancelled:
      return "cancelled";
  }
  return "unknown";
}

PinholeIntrinsics PinholeIntrinsics::from_fov(int width, int height, double hfov_deg, double vfov_deg) {
  if (width < 1) throw InvalidArgument("PinholeIntrinsics::width", "must be >= 1 (got " + std::to_string(width) + ")");
  if (height < 1)
    throw InvalidArgument("PinholeIntrinsics::height", "must be >= 1 (got " + std::to_string(height) + ")");
  if (!(hfov_deg > 0 && hfov_deg < 180)) throw InvalidArgument("hfov_deg", "must be in (0, 180) degrees");
  if (!(vfov_deg > 0 && vfov_deg < 180)) throw InvalidArgument("vfov_deg", "must be in (0, 180) degrees");
  PinholeIntrinsics k;
  k.width = width;
  k.height = height;
  k.cx = 0.5 * (width - 1);
  k.cy = 0.5 * (height - 1);
  // The centres of the edge pixels (0 and width - 1) lie at ± hfov / 2; a one-pixel image has
  // no edge to fit, so its focal length is that of the field of view over one pixel.
  k.fx = width > 1 ? k.cx / std::tan(0.5 * hfov_deg * kRadiansPerDegree)
                   : 0.5 / std::tan(0.5 * hfov_deg * kRadiansPerDegree);
  k.fy = height > 1 ? k.cy / std::tan(0.5 * vfov_deg * kRadiansPerDegree)
                    : 0.5 / std::tan(0.5 * vfov_deg * kRadiansPerDegree);
  return k;
}

Validation PinholeIntrinsics::validate() const {
  if (width < 1) return invalid("width", "must be >= 1 (got " + std::to_string(width) + ")");
  if (height < 1) return invalid("height", "must be >= 1 (got " + std::to_string(height) + ")");
  if (!(std::isfinite(fx) && fx > 0)) return invalid("fx", "must be finite and > 0 pixels");
  if (!(std::isfinite(fy) && fy > 0)) return invalid("fy", "must be finite and > 0 pixels");
  if (!std::isfinite(cx)) return invalid("cx", "must be finite");
  if (!std::isfinite(cy)) return invalid("cy", "must be finite");
  return std::nullopt;
}

DepthFrame back_project(std::span<const float> depth_m, const PinholeIntrinsics& k,
                        const Eigen::Isometry3d& sensor_pose, double stamp, double min_range_m, double max_range_m) {
  throw_if_invalid(k.validate(), "PinholeIntrinsics");
  if (depth_m.size() != static_cast<std::size_t>(k.width) * static_cast<std::size_t>(k.height))
    throw InvalidArgument("depth_m", "has " + std::to_string(depth_m.size()) + " pixels, the intrinsics " +
                                         std::to_string(k.width) + " x " + std::to_string(k.height));
  DepthFrame frame;
  frame.stamp = stamp;
  frame.origin = sensor_pose.translation();
  frame.max_range_m = max_range_m;
  frame.points.reserve(depth_m.size());
  for (int v = 0; v < k.height; ++v)
    for (int u = 0; u < k.width; ++u) {
      const double d =
          depth_m[static_cast<std::size_t>(v) * static_cast<std::size_t>(k.width) + static_cast<std::size_t>(u)];
      if (!std::isfinite(d) || d <= 0 || d < min_range_m) continue;
      const Eigen::Vector3d ray(d * (u - k.cx) / k.fx, d * (v - k.cy) / k.fy, d);
      if (ray.norm() > max_range_m) continue;
      frame.points.push_back((sensor_pose * ray).cast<float>());
    }
  return frame;
}

Eigen::Isometry3d camera_pose(const Pose2D& pose, double height_m, double pitch_rad) {
  // Optical axes in the robot frame (x forward, y left, z up): z_opt = forward, x_opt = right,
  // y_opt = down; then yaw about z and pitch (positive up) about the robot's y axis.
  Eigen::Matrix3d optical_in_base;
  optical_in_base.col(0) = Eigen::Vector3d(0, -1, 0);
  optical_in_base.col(1) = Eigen::Vector3d(0, 0, -1);
  optical_in_base.col(2) = Eigen::Vector3d(1, 0, 0);
  const Eigen::Matrix3d yaw = Eigen::AngleAxisd(pose.theta, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Matrix3d pitch = Eigen::AngleAxisd(-pitch_rad, Eigen::Vector3d::UnitY()).toRotationMatrix();
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = yaw * pitch * optical_in_base;
  t.translation() = Eigen::Vector3d(pose.x, pose.y, height_m);
  return t;
}

}  // namespace qaview::execution
