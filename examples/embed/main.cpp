// qaview-embed: uses an installed qaview. Without arguments it builds a small room in memory
// (M2D, one annotated location, its 3D prior); with a world.yaml it loads that world instead.
// Prints a few figures and exits 0 when they are as expected.
#include <cstdio>
#include <exception>
#include <numeric>

#include <qaview/qaview.hpp>

namespace {

int in_memory() {
  using namespace qaview::world;
  // A 4 m × 3 m room at 0.05 m: walls on the border, free inside.
  MapGeometry g;
  g.width = 80;
  g.height = 60;
  g.resolution = 0.05;
  OccupancyMap map(g, kFreeValue);
  for (int x = 0; x < g.width; ++x) map.set_value(x, 0, kOccupiedValue), map.set_value(x, g.height - 1, kOccupiedValue);
  for (int y = 0; y < g.height; ++y) map.set_value(0, y, kOccupiedValue), map.set_value(g.width - 1, y, kOccupiedValue);

  SemanticMap semantics;
  Location room;
  room.id = "room";
  room.names = {"the room"};
  room.category = "office";
  room.area = {Polygon{{{0.05, 0.05}, {3.95, 0.05}, {3.95, 2.95}, {0.05, 2.95}}, {}}};
  semantics.locations.push_back(room);

  const auto mask = location_mask(g, semantics.locations.front());
  const int cells = std::accumulate(mask.begin(), mask.end(), 0);
  const VoxelMap prior = build_prior(map, semantics);
  std::printf("room: %.2f m2, %d cells; prior: %zu occupied voxels\n", area(room.area), cells, prior.occupied_count());
  // 78 × 58 inner cells; 276 border wall cells extruded to 2.0 m (40 voxels; at least 35 asked).
  return cells == 78 * 58 && prior.occupied_count() >= 276u * 35u ? 0 : 1;
}

int from_file(const char* path) {
  const auto world = qaview::world::load_world(path);
  std::printf("%s: %d x %d cells, %zu locations, %zu people\n", path, world.map.width(), world.map.height(),
              world.semantics.locations.size(), world.knowledge.people().size());
  return world.semantics.locations.empty() ? 1 : 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return argc > 1 ? from_file(argv[1]) : in_memory();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "qaview-embed: %s\n", e.what());
    return 1;
  }
}
