#include "qaview/execution/frame_insert.hpp"

#include <cmath>
#include <vector>

namespace qaview::execution {

FrameInsert insert_frame(world::VoxelMap& m3d, const DepthFrame& frame, const FrameInsertOptions& options) {
  FrameInsert out;
  if (!frame.origin.allFinite() || !m3d.key(frame.origin)) {
    out.skipped = true;
    out.dropped_points = frame.points.size();
    return out;
  }
  std::vector<Eigen::Vector3f> obstacles, ground;
  obstacles.reserve(frame.points.size());
  const float ground_top = static_cast<float>(options.floor_z_m + options.ground_clearance_m);
  for (const auto& p : frame.points) {
    if (!p.allFinite() || !m3d.key(p.cast<double>())) {
      ++out.dropped_points;
      continue;
    }
    (p.z() < ground_top ? ground : obstacles).push_back(p);
  }
  out.points = obstacles.size();
  out.ground_points = ground.size();
  const double range = std::isfinite(frame.max_range_m) && frame.max_range_m > 0 ? frame.max_range_m : -1.0;
  out.update = m3d.insert_point_cloud(obstacles, frame.origin, range, ground, options.ray_tracing);
  return out;
}

}  // namespace qaview::execution
