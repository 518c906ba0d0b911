#pragma once
/// @file
/// The camera's ray grid: which rays a viewpoint casts (the paper's model).

#include <cmath>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "qaview/visibility/ray_caster.hpp"
#include "qaview/world/camera.hpp"

namespace qaview::visibility {

/// A grid of rays_h × rays_v directions uniform in angle over the field of view, edges
/// included: ray (i, j) has yaw offset HFOV/2 − HFOV·i/(rays_h−1) and pitch offset
/// VFOV/2 − VFOV·j/(rays_v−1) (a single ray per axis looks straight ahead), around the camera's
/// yaw and pitch. Directions are stored in 4 × 4 tiles (i fastest within a tile, tiles row by
/// row; partial tiles at the right and bottom edges) so that each group of 16 rays is coherent.
class CameraRayGrid {
public:
  /// Throws InvalidArgument naming the field when `camera` is invalid (CameraParameters::validate).
  explicit CameraRayGrid(const world::CameraParameters& camera);

  /// Number of rays per viewpoint (rays_h × rays_v).
  std::size_t size() const noexcept { return offsets_.size(); }
  /// Yaw and pitch offsets (radians) of the n-th ray in tile order.
  const std::vector<Eigen::Vector2d>& offsets() const noexcept { return offsets_; }
  /// Grid column i and row j of the n-th ray in tile order.
  const std::vector<Eigen::Vector2i>& cells() const noexcept { return cells_; }

  /// Fills `rays` (resized to size()) with the rays of a camera at map-frame position
  /// (x, y, height_m) looking at yaw `theta` (radians, counter-clockwise from +x).
  void rays(double x, double y, double theta, std::vector<Ray>& rays) const;
  /// The same rays as origin + float directions, for RayCaster::cast_from (the fast path).
  Eigen::Vector3f origin(double x, double y) const noexcept {
    return Eigen::Vector3d(x, y, camera_.height_m).cast<float>();
  }
  void directions(double theta, std::vector<Eigen::Vector3f>& directions) const;
  /// Only the rays with the given indices (tile order), in that order.
  void directions(double theta, std::span<const std::uint32_t> which, std::vector<Eigen::Vector3f>& directions) const;

  const world::CameraParameters& camera() const noexcept { return camera_; }

private:
  world::CameraParameters camera_;
  std::vector<Eigen::Vector2d> offsets_;
  std::vector<Eigen::Vector2i> cells_;
  std::vector<Eigen::Vector3d> directions_;  // at yaw 0
};

/// Unit direction of yaw `yaw` and pitch `pitch` (radians), map frame.
inline Eigen::Vector3d direction_of(double yaw, double pitch) noexcept {
  return {std::cos(pitch) * std::cos(yaw), std::cos(pitch) * std::sin(yaw), std::sin(pitch)};
}

/// The panoramic ray set of one place: columns every `column_step` radians all around
/// (a step that divides the yaw spacing 2π/yaws, the largest not above the default grid's
/// column spacing), the default rows; a viewpoint at yaw θ = base + m·2π/yaws uses the columns
/// whose azimuth lies within ±HFOV/2 of θ. Changes the ray set slightly (docs/design/visibility.md,
/// "Panoramic mode"; the deviation is measured in benchmarks/visibility/README.md).
class PanoramicRayGrid {
public:
  explicit PanoramicRayGrid(const world::CameraParameters& camera);

  double column_step() const noexcept { return step_; }    ///< radians between columns
  int columns() const noexcept { return columns_; }        ///< columns all around
  int rows() const noexcept { return rows_; }              ///< rays per column
  int half_width() const noexcept { return half_width_; }  ///< a view uses columns c−half_width .. c+half_width
  std::size_t size() const noexcept { return static_cast<std::size_t>(columns_) * rows_; }

  /// Fills `rays` with the panorama at (x, y, height_m), column 0 at azimuth `base`; ray order
  /// is 4 × 4 tiles of (column, row), the n-th ray in column cells()[n].x().
  void rays(double x, double y, double base, std::vector<Ray>& rays) const;
  /// The same rays as float directions (origin: CameraRayGrid::origin).
  void directions(double base, std::vector<Eigen::Vector3f>& directions) const;
  void directions(double base, std::span<const std::uint32_t> which, std::vector<Eigen::Vector3f>& directions) const;
  /// Azimuth offset from `base` and pitch (radians) of the n-th ray in tile order.
  const std::vector<Eigen::Vector2d>& offsets() const noexcept { return offsets_; }
  /// Column and row of the n-th ray in tile order.
  const std::vector<Eigen::Vector2i>& cells() const noexcept { return cells_; }

  /// The column index nearest azimuth `theta` when `theta − base` is a multiple of the column
  /// step within 1e-6 rad (then the view can use the panorama), else −1.
  int column_for(double base, double theta) const noexcept;

private:
  world::CameraParameters camera_;
  double step_ = 0;
  int columns_ = 0, rows_ = 0, half_width_ = 0;
  std::vector<Eigen::Vector3d> directions_;  // tile order, column 0 at azimuth 0
  std::vector<Eigen::Vector2d> offsets_;
  std::vector<Eigen::Vector2i> cells_;
};

}  // namespace qaview::visibility
