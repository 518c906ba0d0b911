#include "qaview/visibility/camera_rays.hpp"

#include <numbers>

#include "qaview/core/angles.hpp"
#include "qaview/core/error.hpp"
#include "qaview/core/validation.hpp"

namespace qaview::visibility {
namespace {

// Tile order over a w × h grid: 4 × 4 tiles row by row, column fastest inside a tile.
template <class F>
void for_each_in_tiles(int w, int h, F&& f) {
  for (int tj = 0; tj < h; tj += 4)
    for (int ti = 0; ti < w; ti += 4)
      for (int j = tj; j < std::min(tj + 4, h); ++j)
        for (int i = ti; i < std::min(ti + 4, w); ++i) f(i, j);
}

double offset(double fov, int n, int i) {
  return n == 1 ? 0.0 : fov / 2 - fov * i / (n - 1);
}

void check(const world::CameraParameters& camera) {
  throw_if_invalid(camera.validate(), "CameraParameters");
}

}  // namespace

CameraRayGrid::CameraRayGrid(const world::CameraParameters& camera) : camera_(camera) {
  check(camera);
  const double hfov = radians(camera.hfov_deg), vfov = radians(camera.vfov_deg);
  offsets_.reserve(static_cast<std::size_t>(camera.rays_h) * camera.rays_v);
  for_each_in_tiles(camera.rays_h, camera.rays_v, [&](int i, int j) {
    offsets_.emplace_back(offset(hfov, camera.rays_h, i), radians(camera.pitch_deg) + offset(vfov, camera.rays_v, j));
    cells_.emplace_back(i, j);
    directions_.push_back(direction_of(offsets_.back().x(), offsets_.back().y()));
  });
}

namespace {
// Rotates yaw-0 directions by `theta` about z.
void rotated(const std::vector<Eigen::Vector3d>& dirs, const Eigen::Vector3d& origin, double theta,
             std::vector<Ray>& out) {
  out.resize(dirs.size());
  const double c = std::cos(theta), s = std::sin(theta);
  for (std::size_t n = 0; n < dirs.size(); ++n) {
    const auto& d = dirs[n];
    out[n].origin = origin;
    out[n].direction = Eigen::Vector3d(c * d.x() - s * d.y(), s * d.x() + c * d.y(), d.z());
  }
}
// The same rotation, float directions (each computed in double, then rounded once); all of
// them, or those with the indices `which`.
Eigen::Vector3f rotated_one(const Eigen::Vector3d& d, double c, double s) {
  return Eigen::Vector3d(c * d.x() - s * d.y(), s * d.x() + c * d.y(), d.z()).cast<float>();
}
void rotated(const std::vector<Eigen::Vector3d>& dirs, double theta, std::vector<Eigen::Vector3f>& out) {
  out.resize(dirs.size());
  const double c = std::cos(theta), s = std::sin(theta);
  for (std::size_t n = 0; n < dirs.size(); ++n) out[n] = rotated_one(dirs[n], c, s);
}
void rotated(const std::vector<Eigen::Vector3d>& dirs, double theta, std::span<const std::uint32_t> which,
             std::vector<Eigen::Vector3f>& out) {
  out.resize(which.size());
  const double c = std::cos(theta), s = std::sin(theta);
  for (std::size_t i = 0; i < which.size(); ++i) out[i] = rotated_one(dirs.at(which[i]), c, s);
}
}  // namespace

void CameraRayGrid::directions(double theta, std::vector<Eigen::Vector3f>& out) const {
  rotated(directions_, theta, out);
}
void CameraRayGrid::directions(double theta, std::span<const std::uint32_t> which,
                               std::vector<Eigen::Vector3f>& out) const {
  rotated(directions_, theta, which, out);
}

void CameraRayGrid::rays(double x, double y, double theta, std::vector<Ray>& out) const {
  rotated(directions_, Eigen::Vector3d(x, y, camera_.height_m), theta, out);
}

PanoramicRayGrid::PanoramicRayGrid(const world::CameraParameters& camera) : camera_(camera) {
  check(camera);
  const double spacing = 2 * std::numbers::pi / camera.yaws;
  const double hfov = radians(camera.hfov_deg);
  const double default_step = camera.rays_h > 1 ? hfov / (camera.rays_h - 1) : spacing;
  const int per_spacing = std::max(1, static_cast<int>(std::ceil(spacing / default_step - 1e-9)));
  step_ = spacing / per_spacing;
  columns_ = camera.yaws * per_spacing;
  half_width_ = camera.rays_h > 1 ? static_cast<int>(std::floor(hfov / 2 / step_ + 1e-9)) : 0;
  rows_ = camera.rays_v;
  const double vfov = radians(camera.vfov_deg);
  for_each_in_tiles(columns_, rows_, [&](int c, int j) {
    offsets_.emplace_back(c * step_, radians(camera.pitch_deg) + offset(vfov, rows_, j));
    directions_.push_back(direction_of(offsets_.back().x(), offsets_.back().y()));
    cells_.emplace_back(c, j);
  });
}

void PanoramicRayGrid::rays(double x, double y, double base, std::vector<Ray>& out) const {
  rotated(directions_, Eigen::Vector3d(x, y, camera_.height_m), base, out);
}

void PanoramicRayGrid::directions(double base, std::vector<Eigen::Vector3f>& out) const {
  rotated(directions_, base, out);
}
void PanoramicRayGrid::directions(double base, std::span<const std::uint32_t> which,
                                  std::vector<Eigen::Vector3f>& out) const {
  rotated(directions_, base, which, out);
}

int PanoramicRayGrid::column_for(double base, double theta) const noexcept {
  const double d = (theta - base) / step_;
  const double m = std::round(d);
  if (std::abs(d - m) * step_ > 1e-6) return -1;
  long c = static_cast<long>(m) % columns_;
  if (c < 0) c += columns_;
  return static_cast<int>(c);
}

}  // namespace qaview::visibility
