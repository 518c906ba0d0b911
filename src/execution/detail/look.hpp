#pragma once
// What look-until-sure needs besides the presence model (presence.hpp) and where a detection
// lies (detection_area.hpp): the detection's hit point, whether it is well framed, what a
// viewpoint's image sees, and how long the drive to it takes. Private to the execution module.

#include <functional>
#include <optional>
#include <queue>
#include <vector>

#include <Eigen/Core>

#include "qaview/execution/detection_area.hpp"
#include "qaview/execution/detector.hpp"
#include "qaview/execution/live_scorer.hpp"
#include "qaview/execution/robot.hpp"
#include "qaview/visibility/camera_rays.hpp"
#include "qaview/world/occupancy_map.hpp"
#include "qaview/world/semantic_map.hpp"
#include "qaview/world/voxel_map.hpp"

namespace qaview::execution::detail {

/// True when the box lies inside the image without touching its border and its centre lies in
/// the middle half of the width.
bool well_framed(const PixelBox& box, int width, int height);

/// The M2D cells (row-major) of the voxels viewpoint `viewpoint_id` sees within `range_m` of its
/// camera, each once, from the live scorer's index (the camera's 100 × 100 rays: they miss many
/// columns between them; for ranking candidates).
std::vector<std::size_t> seen_cells(const LiveScorer& live, const topology::Viewpoint& v, double camera_height_m,
                                    const world::MapGeometry& grid, double range_m);

/// The cells of `field` an image from (x, y, camera height) at yaw `theta` shows, cast now on M3D
/// through the live scorer's caster (cells_shown(), presence.hpp).
std::vector<std::size_t> seen_cells_dense(const LiveScorer& live, const visibility::CameraRayGrid& rays, double x,
                                          double y, double theta, const world::InformationField& field,
                                          const world::MapGeometry& grid, double range_m);

/// Shortest driving distances (metres) over M2D's free cells with clearance >= the robot's
/// radius from one start, 8-connected (Dijkstra): the next look's travel estimate. A start or
/// goal in a narrow cell is joined to the nearest traversable cell within 1 m. The search runs
/// only as far as the goals asked for need (nearby looks settle a few rooms, not the building).
class TravelDistances {
public:
  /// `map` and `clearance_m` must outlive the object.
  TravelDistances(const world::OccupancyMap& map, const std::vector<float>& clearance_m, double robot_radius_m,
                  const Eigen::Vector2d& start);
  /// Metres to drive to `goal` (straight-line distance × 1.5 when it is not connected).
  double to(const Eigen::Vector2d& goal);

private:
  const world::OccupancyMap* map_;
  const std::vector<float>* clearance_m_;
  double radius_m_;
  std::vector<float> distance_;  // per cell: final once settled, tentative while open, else infinity
  Eigen::Vector2d start_;
  using Item = std::pair<float, std::size_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open_;
  bool free(int cx, int cy) const;
  /// Pops the nearest open cell and relaxes its neighbours; true when one in the box lo .. hi
  /// got shorter.
  bool settle_one(const Eigen::Vector2i& lo, const Eigen::Vector2i& hi);
};

}  // namespace qaview::execution::detail
