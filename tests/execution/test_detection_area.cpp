// Where a detection lies, on a hand-made M3D: the rays through its box or mask end at the wall
// they meet (in the room in front of it, not the one behind), or anywhere along them within the
// range when they meet nothing; the cells an image sees within the detection range (by the
// scorer's visible voxels) and shows (a dense cast, behind walls not).
#include <catch2/catch.hpp>

#include <vector>

#include "qaview/execution/detection_area.hpp"
#include "qaview/execution/presence.hpp"
#include "qaview/visibility/camera_rays.hpp"
#include "qaview/visibility/ray_caster.hpp"

using namespace qaview;

namespace {

/// A square room [x0, x1] × [-2, 2].
world::MultiPolygon room(double x0, double x1) {
  world::Polygon p;
  p.outer = {{x0, -2}, {x1, -2}, {x1, 2}, {x0, 2}};
  return {p};
}

/// A wall at x = 3 m (y in [-1, 1], z in [0, 2]) in 0.1 m voxels, and a 64 × 48 image taken
/// from (0, 0) at 1 m height looking along +x.
struct Setup {
  world::VoxelMap m3d{0.1};
  world::CameraParameters camera;
  execution::CameraImage image;
  explicit Setup(bool wall = true) {
    if (wall)
      for (double y = -1; y <= 1; y += 0.05)
        for (double z = 0.05; z <= 2; z += 0.05) m3d.set_occupied({3.02, y, z});
    camera.hfov_deg = 90;
    camera.vfov_deg = 70;
    image.image = render::Image(64, 48);
    image.pose = execution::camera_pose({0, 0, 0}, 1.0);
  }
  execution::Detection middle() const { return {"food", {28, 20, 36, 28}, {}, 0.9}; }
};

}  // namespace

TEST_CASE("a detection lies where its rays meet M3D, not behind the wall", "[execution]") {
  Setup s;
  const execution::PinholeIntrinsics k = execution::intrinsics_of(s.image, s.camera);
  CHECK(k.width == 64);
  CHECK(k.height == 48);
  // The optical axis is the map's +x.
  const Eigen::Vector3d axis = execution::pixel_ray(s.image, k, k.cx, k.cy);
  CHECK(axis.x() == Approx(1.0));
  CHECK(axis.norm() == Approx(1.0));
  CHECK(execution::pixel_ray(s.image, k, 0, k.cy).y() > 0);  // the left edge looks to +y
  const auto d = s.middle();
  CHECK(execution::detection_in_area(s.m3d, room(2, 4), s.image, k, d, 15));        // the wall's room
  CHECK_FALSE(execution::detection_in_area(s.m3d, room(4, 8), s.image, k, d, 15));  // behind the wall
  CHECK_FALSE(execution::detection_in_area(s.m3d, room(-4, -1), s.image, k, d, 15));
}

TEST_CASE("a detection whose rays meet nothing lies anywhere along them within the range", "[execution]") {
  Setup s(false);
  const execution::PinholeIntrinsics k = execution::intrinsics_of(s.image, s.camera);
  const auto d = s.middle();
  CHECK(execution::detection_in_area(s.m3d, room(4, 8), s.image, k, d, 15));
  CHECK_FALSE(execution::detection_in_area(s.m3d, room(4, 8), s.image, k, d, 3));  // beyond the range
  // A mask: only its pixels' rays count. A box across the whole width sees the corridor ahead
  // through its middle; its mask covers only the left edge, whose rays look to +y, off it.
  world::Polygon corridor;
  corridor.outer = {{1, -0.5}, {20, -0.5}, {20, 0.5}, {1, 0.5}};
  execution::Detection wide{"food", {0, 20, 64, 28}, {}, 0.9};
  CHECK(execution::detection_in_area(s.m3d, {corridor}, s.image, k, wide, 15));
  wide.mask.assign(64 * 48, 0);
  for (int y = 20; y < 28; ++y)
    for (int x = 0; x < 4; ++x) wide.mask[static_cast<std::size_t>(y) * 64 + x] = 1;
  CHECK_FALSE(execution::detection_in_area(s.m3d, {corridor}, s.image, k, wide, 15));
}

TEST_CASE("an image sees the cells under its visible voxels within the detection range, each once", "[execution]") {
  const world::MapGeometry grid{10, 4, 1.0, {0.0, 0.0}, 0.0};
  world::VoxelMap voxels(0.5);
  std::vector<octomap::OcTreeKey> visible;
  for (const double x : {0.25, 0.75, 2.25, 5.25, 9.75, 12.25})  // two voxels over cell 0; one off the grid
    visible.push_back(*voxels.key({x, 0.25, 0.25}));
  visible.push_back(*voxels.key({2.25, 3.25, 1.75}));  // cell (2, 3)
  const Eigen::Vector3d camera(0, 0, 0.25);
  CHECK(execution::cells_seen(voxels, visible, camera, grid, 100) == std::vector<std::size_t>{0, 2, 5, 9, 32});
  CHECK(execution::cells_seen(voxels, visible, camera, grid, 3) == std::vector<std::size_t>{0, 2});
  CHECK(execution::cells_seen(voxels, {}, camera, grid, 100).empty());
}

TEST_CASE("an image shows the field's cells its dense rays reach, not those behind a wall or beyond the range",
          "[execution]") {
  // Boxes on the floor 2-3 m and 4-5 m ahead of a camera at (0, 0), 1 m high, looking along +x; a
  // wall at x = 3.5 m between them. 1 m cells.
  const world::MapGeometry grid{8, 4, 1.0, {0.0, -2.0}, 0.0};
  world::VoxelMap m3d(0.1);
  world::InformationField field;
  for (const double x : {2.05, 2.55, 4.05, 4.55}) {
    m3d.set_occupied({x, 0.05, 0.05});
    field.voxels.push_back({*m3d.key({x, 0.05, 0.05}), 1.0});
    field.total_weight += 1.0;
  }
  for (double y = -1.5; y <= 1.5; y += 0.05)
    for (double z = 0.05; z <= 2.5; z += 0.05) m3d.set_occupied({3.55, y, z});
  const visibility::CameraRayGrid rays(
      world::CameraParameters{.height_m = 1.0, .hfov_deg = 90, .vfov_deg = 70, .rays_h = 160, .rays_v = 120});
  const auto caster = visibility::make_ray_caster(m3d.octree(), visibility::RayCasterBackend::Octomap);
  // Cells (2, 2) (x in [2, 3), y in [0, 1)) shown; (4, 2) behind the wall not.
  CHECK(execution::cells_shown(*caster, m3d, rays, 0, 0, 0, field, grid, 15) == std::vector<std::size_t>{18});
  CHECK(execution::cells_shown(*caster, m3d, rays, 0, 0, 0, field, grid, 1.5).empty());       // beyond the range
  CHECK(execution::cells_shown(*caster, m3d, rays, 0, 0, 3.14159, field, grid, 15).empty());  // looking away
  // From beyond the wall, looking back (-x): the far boxes are in view, the near ones behind it.
  CHECK(execution::cells_shown(*caster, m3d, rays, 6.5, 0, 3.14159, field, grid, 15) == std::vector<std::size_t>{20});
}
