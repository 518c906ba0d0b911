#pragma once
/// @file
/// Camera and robot parameters, with the paper's values as defaults.

#include <string>
#include "qaview/core/validation.hpp"

namespace qaview::world {

/// The robot's camera model used to score viewpoints.
struct CameraParameters {
  double height_m = 1.31;     ///< camera centre above the floor, metres, [-100, 100]
  double hfov_deg = 97.0;     ///< horizontal field of view, degrees, in (0, 180)
  double vfov_deg = 79.0;     ///< vertical field of view, degrees, in (0, 180)
  int rays_h = 100;           ///< rays across the horizontal field of view, [1, 4096]
  int rays_v = 100;           ///< rays across the vertical field of view, [1, 4096]; rays_h·rays_v <= 10^6
  double max_range_m = 15.0;  ///< maximum ray length, metres, (0, 1000]; rays_h·rays_v·max_range_m <= 2·10^6
  double pitch_deg = 0.0;     ///< camera pitch, degrees (positive looks up)
  int yaws = 12;              ///< viewpoints per place (yaw every 360°/yaws), [1, 360]

  /// std::nullopt when valid, else the field at fault and why.
  Validation validate() const;
};

/// The robot's footprint.
struct RobotParameters {
  double radius_m = 0.3;  ///< robot radius r, metres, (0, 10] (minimum clearance of a place)

  /// std::nullopt when valid, else the field at fault and why.
  Validation validate() const;
};

}  // namespace qaview::world
