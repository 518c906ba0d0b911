// The camera's ray grid (the paper's 100 × 100 grid uniform in angle) and the panoramic grid.
#include <catch2/catch.hpp>

#include <numbers>

#include "qaview/core/error.hpp"
#include "qaview/visibility/camera_rays.hpp"

using namespace qaview;
using Catch::Detail::Approx;

namespace {
constexpr double kDeg = std::numbers::pi / 180;
}

TEST_CASE("default grid: 100 × 100 rays, edges included, in 4 × 4 tiles") {
  const world::CameraParameters cam;
  const visibility::CameraRayGrid grid(cam);
  REQUIRE(grid.size() == 10000);
  // Tile order: the first 16 rays are columns 0..3 of rows 0..3.
  for (int n = 0; n < 16; ++n) {
    CHECK(grid.cells()[static_cast<std::size_t>(n)].x() == n % 4);
    CHECK(grid.cells()[static_cast<std::size_t>(n)].y() == n / 4);
  }
  for (std::size_t n = 0; n < grid.size(); ++n) {
    const int i = grid.cells()[n].x(), j = grid.cells()[n].y();
    CHECK(grid.offsets()[n].x() == Approx((48.5 - 97.0 * i / 99) * kDeg));
    CHECK(grid.offsets()[n].y() == Approx((39.5 - 79.0 * j / 99) * kDeg));
  }
  std::vector<visibility::Ray> rays;
  grid.rays(1.0, 2.0, 0.5, rays);
  REQUIRE(rays.size() == 10000);
  // Ray (0, 0): yaw 0.5 rad + 48.5°, pitch +39.5°, from (1, 2, 1.31).
  CHECK(rays[0].origin.z() == Approx(1.31));
  const auto d = visibility::direction_of(0.5 + 48.5 * kDeg, 39.5 * kDeg);
  CHECK((rays[0].direction - d).norm() < 1e-12);
  for (const auto& r : rays) CHECK(r.direction.norm() == Approx(1.0));
}

TEST_CASE("a single ray per axis looks straight ahead, pitch shifts rows") {
  world::CameraParameters cam;
  cam.rays_h = 1;
  cam.rays_v = 1;
  cam.pitch_deg = -10;
  const visibility::CameraRayGrid grid(cam);
  REQUIRE(grid.size() == 1);
  CHECK(grid.offsets()[0].x() == 0.0);
  CHECK(grid.offsets()[0].y() == Approx(-10 * kDeg));
}

TEST_CASE("bad camera parameters are InvalidArgument naming the field") {
  auto bad = [](auto change) {
    world::CameraParameters c;
    change(c);
    return c;
  };
  for (const auto& c : {bad([](auto& c) { c.hfov_deg = 0; }), bad([](auto& c) { c.hfov_deg = 180; }),
                        bad([](auto& c) { c.vfov_deg = -5; }), bad([](auto& c) { c.rays_h = 0; }),
                        bad([](auto& c) { c.rays_v = 0; }), bad([](auto& c) { c.max_range_m = 0; })}) {
    CHECK_THROWS_AS(visibility::CameraRayGrid(c), InvalidArgument);
    CHECK_THROWS_AS(visibility::PanoramicRayGrid(c), InvalidArgument);
  }
  try {
    visibility::CameraRayGrid(bad([](auto& c) { c.hfov_deg = 200; }));
    FAIL("no throw");
  } catch (const InvalidArgument& e) {
    CHECK(std::string(e.what()).find("hfov_deg") != std::string::npos);
  }
}

TEST_CASE("panoramic grid: a column step dividing 30°, 372 columns, 101 per view") {
  const world::CameraParameters cam;
  const visibility::PanoramicRayGrid pano(cam);
  // 30° / ceil(30° / (97°/99)) = 30° / 31.
  CHECK(pano.column_step() == Approx(30.0 / 31 * kDeg));
  CHECK(pano.columns() == 372);
  CHECK(pano.half_width() == 50);  // 50 · 0.9677° = 48.39° ≤ 48.5°
  CHECK(pano.rows() == 100);
  CHECK(pano.size() == 37200);
  // 12 views × 10 000 rays against 37 200: ≈ 3.2× fewer.
  CHECK(120000.0 / pano.size() == Approx(3.2258).epsilon(1e-3));
  CHECK(pano.column_for(0.3, 0.3) == 0);
  CHECK(pano.column_for(0.3, 0.3 + std::numbers::pi / 6) == 31);
  CHECK(pano.column_for(0.3, 0.3 - std::numbers::pi / 6) == 372 - 31);
  CHECK(pano.column_for(0.3, 0.31) == -1);
  std::vector<visibility::Ray> rays;
  pano.rays(0, 0, 0.3, rays);
  const auto& cells = pano.cells();
  REQUIRE(rays.size() == 37200);
  for (std::size_t n = 0; n < rays.size(); n += 97) {
    const double az = std::atan2(rays[n].direction.y(), rays[n].direction.x());
    const double expected = std::remainder(0.3 + cells[n].x() * pano.column_step(), 2 * std::numbers::pi);
    CHECK(std::remainder(az - expected, 2 * std::numbers::pi) == Approx(0.0).margin(1e-9));
  }
}
