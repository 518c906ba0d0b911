#pragma once
/// @file
/// A simulated colour camera: the paper's camera (97° × 79° at 1.31 m) as a pinhole image ray
/// cast against the TRUE world, with a colour per class of what the ray hits (class_colour()),
/// simple shading by the angle between the ray and the face it enters, and attenuation with
/// distance, so that a person looking at it can tell a person, a door or a stapler is there.
/// Beside the picture it returns the label image (class and instance per pixel) that an
/// evaluation judges answers with, and the depth of every pixel.

#include <cstdint>
#include <string_view>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "qaview/core/validation.hpp"
#include "qaview/execution/robot.hpp"
#include "qaview/render/image.hpp"
#include "qaview/sim/true_world.hpp"
#include "qaview/world/camera.hpp"

namespace qaview::sim {

/// Options of the colour camera. Defaults: the paper's camera, 640 × 480.
struct RgbCameraOptions {
  int width = 640;                        ///< pixels, >= 1
  int height = 480;                       ///< pixels, >= 1
  double hfov_deg = 97.0;                 ///< horizontal field of view, degrees, in (0, 180)
  double vfov_deg = 79.0;                 ///< vertical field of view, degrees, in (0, 180)
  double height_m = 1.31;                 ///< optical centre above the floor, metres
  double pitch_deg = 0.0;                 ///< pitch, degrees, positive looks up, in (-90, 90)
  double max_range_m = 40.0;              ///< farthest surface drawn, metres, > 0
  render::Rgb background{196, 206, 222};  ///< where no surface is within range (above the walls)
  double ambient = 0.35;                  ///< light of a face seen edge-on, in [0, 1]
  double attenuation_m = 25.0;            ///< distance at which the light halves, metres, > 0

  /// The paper's camera of a world manifest (field of view, height, pitch), other fields default.
  static RgbCameraOptions from_camera(const world::CameraParameters& camera);
  /// std::nullopt when valid, else the field at fault and why.
  Validation validate() const;
};

/// One rendered colour image with its labels.
struct RgbFrame {
  execution::CameraImage camera;  ///< the picture, its pose (map ← optical) and stamp
  execution::PinholeIntrinsics intrinsics;
  LabelImage labels;           ///< what each pixel shows
  std::vector<float> depth_m;  ///< per pixel, metres along the optical axis, 0 = nothing
  /// Per pixel, the key of the true voxel it shows (meaningful where depth_m > 0): with the true
  /// world, what an evaluation needs to weigh what the image shows.
  std::vector<octomap::OcTreeKey> voxels;
};

/// The colour of a class (the documented palette, docs/design/sim.md); classes not in it get a
/// colour derived from their name. `unlabelled` is a neutral grey.
render::Rgb class_colour(std::string_view class_name) noexcept;

/// Renders colour images and labels of a TrueWorld (which must outlive the camera). Thread-safe.
class RgbCamera {
public:
  /// Throws InvalidArgument naming the field of invalid options.
  explicit RgbCamera(const TrueWorld& truth, RgbCameraOptions options = {});

  const RgbCameraOptions& options() const noexcept { return options_; }
  const execution::PinholeIntrinsics& intrinsics() const noexcept { return intrinsics_; }
  /// Map ← optical frame of the camera on a robot at `robot`.
  Eigen::Isometry3d pose_of(const execution::Pose2D& robot) const;

  /// The image from the camera at `pose` (map ← optical) at time `stamp`.
  RgbFrame render(const Eigen::Isometry3d& pose, double stamp = 0) const;
  /// The image from the camera of a robot at `robot`.
  RgbFrame render(const execution::Pose2D& robot, double stamp = 0) const { return render(pose_of(robot), stamp); }

private:
  const TrueWorld* truth_;
  RgbCameraOptions options_;
  execution::PinholeIntrinsics intrinsics_;
  std::vector<Eigen::Vector3f> rays_;  // unit rays in the optical frame, in 4 × 4 tiles
  std::vector<std::uint32_t> pixel_;   // pixel index of each ray
  std::vector<render::Rgb> palette_;   // colour of each class of the truth's labels
};

}  // namespace qaview::sim
