#pragma once
/// @file
/// Where a detection lies: the rays through its pixels, and whether they end over a location's
/// area. Look-until-sure (executor.hpp) counts a detection of the question's target only when it
/// lies in the question's location; recall (memory/recall.hpp) checks stored images the same
/// way. A person the depth camera saw in the corridor in front of a room ends its rays outside
/// the room, so a detection through the open door of the wrong room is not a "yes".
///
/// ```cpp
/// const execution::PinholeIntrinsics k = execution::intrinsics_of(image, scene.camera);
/// for (const auto& d : execution::sanitize_detections(image, detector.detect(image)).kept)
///   if (d.target == "food" && execution::detection_in_area(m3d, kitchen.area, image, k, d, scene.camera.max_range_m))
///     return true;  // food in the kitchen
/// ```
///
/// Frames and units as robot.hpp and detector.hpp: the map frame, metres; pixels x right, y down.

#include <Eigen/Core>

#include "qaview/execution/detector.hpp"
#include "qaview/execution/robot.hpp"
#include "qaview/world/camera.hpp"
#include "qaview/world/geometry.hpp"
#include "qaview/world/voxel_map.hpp"

namespace qaview::execution {

/// The colour camera's intrinsics for an image of this size (the camera's fields of view, as
/// PinholeIntrinsics::from_fov; throws as that does for an empty image).
PinholeIntrinsics intrinsics_of(const CameraImage& image, const world::CameraParameters& camera);

/// The unit map-frame direction of the ray through pixel (u, v) of `image` (continuous pixel
/// coordinates: the centre of pixel (x, y) is (x + 0.5, y + 0.5)), from image.pose.
Eigen::Vector3d pixel_ray(const CameraImage& image, const PinholeIntrinsics& k, double u, double v);

/// True when a ray through the detection (a 3 × 3 grid of its box, or the mask's pixels nearest
/// that grid) ends over `area`: within 0.3 m of where it meets an occupied voxel of `m3d`, or
/// anywhere along it within `max_range_m` (metres) when it meets none (beyond the depth camera's
/// range, not integrated yet). `d` must have passed sanitize_detections() for `image`.
bool detection_in_area(const world::VoxelMap& m3d, const world::MultiPolygon& area, const CameraImage& image,
                       const PinholeIntrinsics& k, const Detection& d, double max_range_m);

}  // namespace qaview::execution
