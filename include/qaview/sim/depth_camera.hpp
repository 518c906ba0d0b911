#pragma once
/// @file
/// A simulated depth camera like the Asus Xtion Pro of the paper's robot: a pinhole depth image
/// ray cast against the TRUE world, with depth noise whose standard deviation grows with the
/// square of the depth (σ = k·z², the structured-light model of Khoshelham & Elberink 2012).
///
/// Depth is the distance along the optical axis to the middle of the pixel's ray's chord through
/// the first occupied voxel (exact), in metres; 0 = no return. A voxel of the truth is occupied
/// because a surface passes through it (OctoMap's meaning), so the surface is measured inside it:
/// a noise-free return lands in that voxel and marks no other, where a return on the voxel's
/// face would fall on either side of it and grow a false layer in front of every wall. A return counts
/// when (after noise) its depth is >= min_range_m and its ray length <= max_range_m, the rule of
/// execution::back_project(), so a frame back-projects to exactly the image's returns.

#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "qaview/core/validation.hpp"
#include "qaview/execution/robot.hpp"
#include "qaview/sim/true_world.hpp"

namespace qaview::sim {

/// Options of the depth camera. Defaults: the Xtion Pro at the paper's mounting.
struct DepthCameraOptions {
  int width = 160;                       ///< pixels, >= 1
  int height = 120;                      ///< pixels, >= 1
  double hfov_deg = 58.0;                ///< horizontal field of view, degrees, in (0, 180)
  double vfov_deg = 45.0;                ///< vertical field of view, degrees, in (0, 180)
  double height_m = 1.25;                ///< optical centre above the floor (the robot pose's z = 0), metres
  double pitch_deg = 0.0;                ///< pitch, degrees, positive looks up, in (-90, 90)
  double min_range_m = 0.5;              ///< smallest depth with a return, metres, >= 0
  double max_range_m = 4.5;              ///< longest ray length with a return, metres, > min_range_m
  double noise_sigma_per_m2 = 1.425e-3;  ///< σ of the depth = this · depth², metres (depth in metres), >= 0

  /// std::nullopt when valid, else the field at fault and why.
  Validation validate() const;
};

/// One depth image with where and when it was taken.
struct DepthImage {
  execution::PinholeIntrinsics intrinsics;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  ///< map ← optical frame
  double stamp = 0;                                        ///< seconds, simulated time
  std::vector<float> depth_m;  ///< row-major, top row first; metres along the optical axis, 0 = no return

  /// Number of pixels with a return.
  std::size_t returns() const;
  /// The depths in millimetres (rounded, 0 = no return, clamped to 65535), for a 16-bit PNG.
  std::vector<std::uint16_t> millimetres() const;
};

/// Renders depth images of a TrueWorld (which must outlive the camera). Thread-safe.
class DepthCamera {
public:
  /// Throws InvalidArgument naming the field of invalid options.
  explicit DepthCamera(const TrueWorld& truth, DepthCameraOptions options = {});

  const DepthCameraOptions& options() const noexcept { return options_; }
  const execution::PinholeIntrinsics& intrinsics() const noexcept { return intrinsics_; }
  /// Map ← optical frame of the camera on a robot at `robot`.
  Eigen::Isometry3d pose_of(const execution::Pose2D& robot) const;

  /// The depth image from the camera at `pose` (map ← optical). `noise_seed`: the seed of the
  /// noise (the same seed gives the same image); nullopt renders without noise. With `labels`,
  /// also the label image of the same cast: per pixel with a return, the instance and class of
  /// the true voxel it hit (0 elsewhere) — no second cast.
  DepthImage render(const Eigen::Isometry3d& pose, double stamp, std::optional<std::uint64_t> noise_seed,
                    LabelImage* labels = nullptr) const;
  /// The same from the camera of a robot at `robot`.
  DepthImage render(const execution::Pose2D& robot, double stamp, std::optional<std::uint64_t> noise_seed,
                    LabelImage* labels = nullptr) const {
    return render(pose_of(robot), stamp, noise_seed, labels);
  }
  /// The image as the point cloud a DepthSensor delivers (back_project() with this camera's ranges).
  execution::DepthFrame to_frame(const DepthImage& image) const;

private:
  const TrueWorld* truth_;
  DepthCameraOptions options_;
  execution::PinholeIntrinsics intrinsics_;
  std::vector<Eigen::Vector3f> rays_;    // unit rays in the optical frame, in 4 × 4 tiles
  std::vector<std::uint32_t> pixel_;     // pixel index of each ray
  std::vector<float> length_per_depth_;  // ray length per metre of depth, of each ray
};

}  // namespace qaview::sim
