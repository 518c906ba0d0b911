// detail::CastUnit / UnitCaster: grouping viewpoints into units (default grid or a place's
// panorama), the window of a panorama's views, casting a unit whole or ray by ray, and splitting
// a panorama's hits among its views.
#include <catch2/catch.hpp>

#include <algorithm>
#include <map>
#include <numbers>
#include <vector>

#include "qaview/core/error.hpp"
#include "scenes.hpp"
#include "visibility/detail/cast_units.hpp"

using namespace qaview;
using visibility::detail::CastBuffers;
using visibility::detail::CastUnit;
using visibility::detail::in_window;
using visibility::detail::make_cast_units;
using visibility::detail::pack;
using visibility::detail::PackedKey;
using visibility::detail::UnitCaster;

namespace {

// A room 6 m × 6 m × 2.5 m (walls, floor, ceiling) at 0.1 m, with a pillar.
test::Scene room() {
  test::Scene s;
  s.add({-3.0, -3.0, -0.1}, {3.0, 3.0, 0.0});
  s.add({-3.0, -3.0, 2.5}, {3.0, 3.0, 2.6});
  s.add({-3.1, -3.0, 0.0}, {-3.0, 3.0, 2.5});
  s.add({3.0, -3.0, 0.0}, {3.1, 3.0, 2.5});
  s.add({-3.0, -3.1, 0.0}, {3.0, -3.0, 2.5});
  s.add({-3.0, 3.0, 0.0}, {3.0, 3.1, 2.5});
  s.add({1.0, 0.5, 0.0}, {1.3, 0.8, 2.5});
  return s;
}

}  // namespace

TEST_CASE("default grid: one unit per viewpoint, at its position and yaw") {
  const std::vector<topology::Viewpoint> views = {{7, 1, 0.5, 0.25, 0.3}, {8, 1, 0.5, 0.25, 1.2}, {9, 2, -1, 2, -2}};
  const auto units = make_cast_units(views, nullptr);
  REQUIRE(units.size() == 3);
  for (std::size_t i = 0; i < 3; ++i) {
    CHECK_FALSE(units[i].panoramic);
    CHECK(units[i].views == std::vector<std::size_t>{i});
    CHECK(units[i].x == views[i].x);
    CHECK(units[i].y == views[i].y);
    CHECK(units[i].yaw == views[i].theta);
    CHECK(units[i].columns.empty());
  }
  CHECK(UnitCaster(test::small_camera(), false).units(views).size() == 3);
  CHECK(UnitCaster(test::small_camera(), false).panorama() == nullptr);
}

TEST_CASE("panoramic: a place's viewpoints on its position and column lattice share one unit") {
  const auto cam = test::small_camera();  // 12 yaws
  const visibility::PanoramicRayGrid pano(cam);
  const double step = 2 * std::numbers::pi / 12;
  const std::vector<topology::Viewpoint> views = {
      {1, 10, 1.0, 2.0, 0.5},             // place 10's panorama: column 0 at yaw 0.5
      {2, 10, 1.0, 2.0, 0.5 + 3 * step},  // same panorama
      {3, 20, 0.0, 0.0, 0.0},             // place 20's panorama
      {4, 10, 1.0, 2.0, 0.5 + 0.1},       // off the column lattice: its own unit
      {5, 10, 1.5, 2.0, 0.5},             // another position: its own unit
      {6, 20, 0.0, 0.0, -step},           // place 20, wraps to the last yaw
  };
  const auto units = make_cast_units(views, &pano);
  REQUIRE(units.size() == 4);
  CHECK(units[0].panoramic);
  CHECK(units[0].views == std::vector<std::size_t>{0, 1});
  CHECK(units[0].yaw == 0.5);
  const int per_yaw = pano.columns() / 12;
  CHECK(units[0].columns == std::vector<int>{0, 3 * per_yaw});
  CHECK(units[1].panoramic);
  CHECK(units[1].views == std::vector<std::size_t>{2, 5});
  CHECK(units[1].columns == std::vector<int>{0, pano.columns() - per_yaw});
  CHECK_FALSE(units[2].panoramic);
  CHECK(units[2].views == std::vector<std::size_t>{3});
  CHECK(units[2].yaw == 0.5 + 0.1);
  CHECK_FALSE(units[3].panoramic);
  CHECK(units[3].views == std::vector<std::size_t>{4});
  CHECK(units[3].x == 1.5);
}

TEST_CASE("in_window: within half_width columns of the view's centre, around the seam") {
  const visibility::PanoramicRayGrid pano(test::small_camera());
  const int nc = pano.columns(), hw = pano.half_width();
  REQUIRE(hw > 0);
  CastUnit u;
  u.panoramic = true;
  u.views = {0, 1};
  u.columns = {0, nc / 2};
  for (int c = 0; c < nc; ++c) {
    const int d0 = std::min(c, nc - c), d1 = std::abs(c - nc / 2);
    CHECK(in_window(u, 0, c, pano) == (d0 <= hw));
    CHECK(in_window(u, 1, c, pano) == (d1 <= hw));
  }
}

TEST_CASE("cast: a unit's rays from its position at its yaw, cast_selected: the same hits ray by ray") {
  const auto scene = room();
  const auto tree = scene.tree();
  const visibility::OctomapRayCaster caster(tree);
  const auto cam = test::small_camera();
  for (bool panoramic : {false, true}) {
    INFO((panoramic ? "panoramic" : "default grid"));
    const UnitCaster uc(cam, panoramic);
    const std::vector<topology::Viewpoint> views = {{1, 1, 0.35, -0.45, 0.7},
                                                    {2, 1, 0.35, -0.45, 0.7 + std::numbers::pi}};
    const auto units = uc.units(views);
    REQUIRE(units.size() == (panoramic ? 1u : 2u));
    const CastUnit& u = units[0];
    // The expected hits: the same directions cast directly.
    std::vector<Eigen::Vector3f> dirs;
    if (panoramic)
      uc.panorama()->directions(0.7, dirs);
    else
      uc.grid().directions(0.7, dirs);
    std::vector<visibility::RayHit> expected(dirs.size());
    caster.cast_from(uc.grid().origin(0.35, -0.45), dirs, cam.max_range_m, expected);
    CastBuffers s;
    REQUIRE(uc.cast(caster, u, s) == dirs.size());
    REQUIRE(s.hits.size() == dirs.size());
    std::size_t hits = 0;
    for (std::size_t n = 0; n < dirs.size(); ++n) {
      REQUIRE(s.hits[n].hit == expected[n].hit);
      REQUIRE(s.hits[n].key == expected[n].key);
      hits += s.hits[n].hit;
    }
    CHECK(hits == dirs.size());  // a closed room: every ray hits
    CHECK(uc.cells(u).size() == dirs.size());
    // Every 7th ray on its own.
    std::vector<std::uint32_t> some;
    for (std::uint32_t n = 3; n < dirs.size(); n += 7) some.push_back(n);
    std::vector<visibility::RayHit> selected;
    uc.cast_selected(caster, u, some, s, selected);
    REQUIRE(selected.size() == some.size());
    for (std::size_t i = 0; i < some.size(); ++i) {
      CHECK(selected[i].hit == expected[some[i]].hit);
      CHECK(selected[i].key == expected[some[i]].key);
    }
    uc.cast_selected(caster, u, {}, s, selected);
    CHECK(selected.empty());
  }
}

TEST_CASE("a panorama's hits go to the views whose window holds their column") {
  const auto scene = room();
  const auto tree = scene.tree();
  const visibility::OctomapRayCaster caster(tree);
  const UnitCaster uc(test::small_camera(), true);
  const auto& pano = *uc.panorama();
  std::vector<topology::Viewpoint> views;
  for (int k = 0; k < 12; ++k) views.push_back({k + 1, 1, -0.55, 0.25, 0.2 + k * std::numbers::pi / 6});
  const auto units = uc.units(views);
  REQUIRE(units.size() == 1);
  const CastUnit& u = units[0];
  CastBuffers s;
  uc.cast(caster, u, s);
  // Only keys with an even x key pass the filter.
  const auto keep = [](PackedKey p) { return ((p >> 32) & 1) == 0; };
  std::vector<std::map<PackedKey, int>> got(u.views.size());
  uc.for_each_view_hits(u, s, keep, [&](std::size_t k, const std::vector<PackedKey>& keys) {
    for (PackedKey p : keys) ++got[k][p];
  });
  std::vector<visibility::detail::ViewKeyCounts> counted;
  uc.count_hits(u, s, counted);
  REQUIRE(counted.size() == u.views.size());
  for (std::size_t k = 0; k < u.views.size(); ++k) {
    INFO("view " << k);
    std::map<PackedKey, int> expected, all;
    for (std::size_t n = 0; n < s.hits.size(); ++n) {
      if (!s.hits[n].hit || !in_window(u, k, pano.cells()[n].x(), pano)) continue;
      ++all[pack(s.hits[n].key)];
      if (keep(pack(s.hits[n].key))) ++expected[pack(s.hits[n].key)];
    }
    CHECK(got[k] == expected);
    // count_hits: every hit of the window (no filter), as sorted keys with ray counts.
    CHECK(counted[k].view == u.views[k]);
    std::map<PackedKey, int> c;
    for (std::size_t i = 0; i < counted[k].hits.keys.size(); ++i)
      c[counted[k].hits.keys[i]] = static_cast<int>(counted[k].hits.counts[i]);
    CHECK(c == all);
    CHECK(std::is_sorted(counted[k].hits.keys.begin(), counted[k].hits.keys.end()));
  }
}

TEST_CASE("UnitCaster rejects invalid camera parameters") {
  auto cam = test::small_camera();
  cam.hfov_deg = 0;
  CHECK_THROWS_AS(UnitCaster(cam, false), InvalidArgument);
  CHECK_THROWS_AS(UnitCaster(cam, true), InvalidArgument);
}
