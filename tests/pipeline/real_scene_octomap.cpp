// load_scene on the real occupied-only corridor model of the UW CSE 4th floor (../shared/data/uw-cse)
// with no 2D map: the occupied-only rule (every unobstructed column free), as before issue #14.
#include <catch2/catch.hpp>

#include "qaview/base/scene.hpp"
#include "qaview/world/occupancy_map.hpp"
#include "test_support.hpp"

using namespace qaview;

TEST_CASE("real corridor model, no map: assumed free, places on free cells reachable from (0, 0)", "[real][scene]") {
  base::SceneSources in;
  in.octomap = test::uw_cse() / "real-floor4_corridor-model.bt";
  in.region = test::uw_cse() / "CSE491-region.yaml";
  base::SceneOptions options;
  options.topomap.gibbs.start_point = Eigen::Vector2d(0.0, 0.0);  // where the original seeded its sampler
  const auto scene = base::load_scene(in, options);
  REQUIRE(scene.derived_map);
  CHECK(scene.derived_map->free_space == world::FreeSpace::AssumeFree);  // the tree holds no free voxel
  CHECK(scene.derived_map->unknown_cells == 0);
  CHECK(scene.derived_map->occupied_cells > 0);
  CHECK(scene.map.resolution() == Approx(0.05));
  REQUIRE_FALSE(scene.topomap.places.empty());
  const auto& g = scene.map.geometry();
  std::size_t on_free = 0, views = 0;
  for (const auto& p : scene.topomap.places) {
    const auto c = g.world_to_cell(p.position);
    on_free += g.contains(c.x(), c.y()) && scene.map.state(c.x(), c.y()) == world::CellState::Free;
    views += p.views.size();
  }
  CHECK(on_free == scene.topomap.places.size());
  WARN("corridor model: " << scene.derived_map->free_cells << " free, " << scene.derived_map->occupied_cells
                          << " occupied cells; " << scene.topomap.places.size() << " places, " << views
                          << " viewpoints in " << scene.load_seconds << " s");
}
