#pragma once
// A tree built the way a robot builds one: depth scans of a simple box building inserted with
// world::VoxelMap::insert_point_cloud (free space along each ray, occupied at its end). The
// building is 10 m x 6 m with 0.2 m walls, a floor and a 2.6 m ceiling; an inner wall at
// x = 5 splits it into room A (west) and room B (east) with a 1 m door (y 2.5..3.5); room A has a
// window in the south wall (x 1.5..3.0, z 0.9..2.0) through which the scans reach the ground
// outside. Everything outside the building that no ray passes is unknown in the tree.

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <Eigen/Core>

#include "qaview/world/voxel_map.hpp"

namespace qaview::test {

struct Box {
  Eigen::Vector3d lo, hi;
};

/// The building's solid parts, map frame, metres.
inline std::vector<Box> building_boxes() {
  const double h = 2.6;
  return {
      {{-10, -10, -0.2}, {20, 16, 0.0}},  // the ground, inside and out
      {{0, 0, h}, {10, 6, h + 0.2}},      // ceiling
      {{0, 0, 0}, {1.5, 0.2, h}},         // south wall, west of the window
      {{3.0, 0, 0}, {10, 0.2, h}},        // south wall, east of the window
      {{1.5, 0, 0}, {3.0, 0.2, 0.9}},     // below the window
      {{1.5, 0, 2.0}, {3.0, 0.2, h}},     // above the window
      {{0, 5.8, 0}, {10, 6, h}},          // north wall
      {{0, 0, 0}, {0.2, 6, h}},           // west wall
      {{9.8, 0, 0}, {10, 6, h}},          // east wall
      {{4.9, 0.2, 0}, {5.1, 2.5, h}},     // inner wall, south of the door
      {{4.9, 3.5, 0}, {5.1, 5.8, h}},     // inner wall, north of the door
  };
}

/// Distance along the ray o + t d (|d| = 1) to the first box it enters, or infinity.
inline double first_hit(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const std::vector<Box>& boxes) {
  double best = std::numeric_limits<double>::infinity();
  for (const Box& b : boxes) {
    double t0 = 0.0, t1 = best;
    bool miss = false;
    for (int a = 0; a < 3 && !miss; ++a) {
      if (std::abs(d[a]) < 1e-12) {
        miss = o[a] < b.lo[a] || o[a] > b.hi[a];
        continue;
      }
      double ta = (b.lo[a] - o[a]) / d[a], tb = (b.hi[a] - o[a]) / d[a];
      if (ta > tb) std::swap(ta, tb);
      t0 = std::max(t0, ta);
      t1 = std::min(t1, tb);
      miss = t0 > t1;
    }
    if (!miss && t0 < best) best = t0;
  }
  return best;
}

/// Where the scans are taken: three places in each room, at two heights.
inline std::vector<Eigen::Vector3d> scan_origins() {
  std::vector<Eigen::Vector3d> out;
  for (const Eigen::Vector2d& xy : {Eigen::Vector2d(1.5, 1.5), Eigen::Vector2d(3.5, 4.5), Eigen::Vector2d(2.5, 3.0),
                                    Eigen::Vector2d(7.0, 1.5), Eigen::Vector2d(8.5, 4.5), Eigen::Vector2d(6.5, 3.5)})
    for (const double z : {0.6, 1.4}) out.emplace_back(xy.x(), xy.y(), z);
  return out;
}

/// The tree of the building's scans: one panoramic scan per origin (azimuth every 2 degrees,
/// elevation -70..70 every 5 degrees), range 8 m, resolution `res`.
inline world::VoxelMap scanned_building(double res = 0.1) {
  world::VoxelMap map(res);
  const auto boxes = building_boxes();
  const double range = 8.0;
  for (const Eigen::Vector3d& o : scan_origins()) {
    std::vector<Eigen::Vector3d> points;
    for (int az = 0; az < 180; ++az)
      for (int el = -14; el <= 14; ++el) {
        const double a = az * 2.0 * M_PI / 180.0, e = el * 5.0 * M_PI / 180.0;
        const Eigen::Vector3d d(std::cos(e) * std::cos(a), std::cos(e) * std::sin(a), std::sin(e));
        points.push_back(o + std::min(first_hit(o, d, boxes), range + 1.0) * d);
      }
    map.insert_point_cloud(points, o, range);
  }
  return map;
}

/// True when map-frame point (x, y) lies inside the building's walls.
inline bool inside_building(double x, double y) {
  return x > 0.2 && x < 9.8 && y > 0.2 && y < 5.8;
}

}  // namespace qaview::test
