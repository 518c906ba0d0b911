// Where a detection lies (detection_area.hpp).
#include "qaview/execution/detection_area.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <vector>

namespace qaview::execution {

PinholeIntrinsics intrinsics_of(const CameraImage& image, const world::CameraParameters& camera) {
  return PinholeIntrinsics::from_fov(image.image.width(), image.image.height(), camera.hfov_deg, camera.vfov_deg);
}

Eigen::Vector3d pixel_ray(const CameraImage& image, const PinholeIntrinsics& k, double u, double v) {
  const Eigen::Vector3d optical((u - k.cx) / k.fx, (v - k.cy) / k.fy, 1.0);
  return (image.pose.linear() * optical).normalized();
}

namespace {

/// Up to 3 × 3 sample pixels of a detection: its mask's pixels nearest a 3 × 3 grid of its box,
/// or the grid itself without a mask.
std::vector<Eigen::Vector2d> sample_pixels(const CameraImage& image, const Detection& d) {
  std::vector<Eigen::Vector2d> out;
  const int w = image.image.width();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      const int x = d.box.x0 + (2 * i + 1) * d.box.width() / 6;
      const int y = d.box.y0 + (2 * j + 1) * d.box.height() / 6;
      if (d.mask.empty()) {
        out.emplace_back(x + 0.5, y + 0.5);
        continue;
      }
      // The nearest covered pixel in the box's sixth around (x, y), if any.
      const int rx = std::max(1, d.box.width() / 6), ry = std::max(1, d.box.height() / 6);
      std::optional<Eigen::Vector2d> best;
      double best_d = std::numeric_limits<double>::infinity();
      for (int yy = std::max(d.box.y0, y - ry); yy < std::min(d.box.y1, y + ry + 1); ++yy)
        for (int xx = std::max(d.box.x0, x - rx); xx < std::min(d.box.x1, x + rx + 1); ++xx)
          if (d.mask[static_cast<std::size_t>(yy) * w + xx] != 0) {
            const double dd = std::hypot(xx - x, yy - y);
            if (dd < best_d) best_d = dd, best = Eigen::Vector2d(xx + 0.5, yy + 0.5);
          }
      if (best) out.push_back(*best);
    }
  return out;
}

}  // namespace

bool detection_in_area(const world::VoxelMap& m3d, const world::MultiPolygon& area, const CameraImage& image,
                       const PinholeIntrinsics& k, const Detection& d, double max_range_m) {
  const Eigen::Vector3d origin = image.pose.translation();
  const double step = 0.5 * m3d.resolution();
  for (const auto& px : sample_pixels(image, d)) {
    const Eigen::Vector3d dir = pixel_ray(image, k, px.x(), px.y());
    octomap::point3d end;
    // Where the ray meets M3D, the detected thing is at the hit (within 0.3 m); where it meets
    // nothing (beyond the depth camera's range, not integrated yet), anywhere along it.
    double first = 0, last = max_range_m;
    if (m3d.octree().castRay(
            {static_cast<float>(origin.x()), static_cast<float>(origin.y()), static_cast<float>(origin.z())},
            {static_cast<float>(dir.x()), static_cast<float>(dir.y()), static_cast<float>(dir.z())}, end, true,
            max_range_m)) {
      const double hit = (Eigen::Vector3d(end.x(), end.y(), end.z()) - origin).norm();
      first = std::max(0.0, hit - 0.3);
      last = hit + 0.3;
    }
    for (double t = first; t <= last; t += step) {
      const Eigen::Vector3d p = origin + t * dir;
      if (world::contains(area, {p.x(), p.y()})) return true;
    }
  }
  return false;
}

}  // namespace qaview::execution
