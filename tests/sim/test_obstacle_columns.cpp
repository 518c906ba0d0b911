// ObstacleColumns: what a robot's height band collides with, and TrueWorld's shared copies.
#include <catch2/catch.hpp>

#include <set>
#include <thread>
#include <utility>
#include <vector>

#include "qaview/sim/obstacle_columns.hpp"
#include "sim_scenes.hpp"

using namespace qaview;

namespace {

constexpr int kOffset = 32768;  // the key of the voxel at 0 m
int key_of(double metres) {
  return static_cast<int>(std::lround(metres / test::SimScene::kRes)) + kOffset;
}

}  // namespace

TEST_CASE("obstacle columns: the voxels reaching into the band, from the boxes' geometry", "[sim]") {
  test::SimScene scene(4.0, 3.0);
  scene.floor();                                                      // below the band: no obstacle
  scene.add({0.5, 0.5, 0.0}, {1.0, 0.6, 2.0}, "wall", "wall");        // through the band
  scene.add({2.0, 1.0, 0.9}, {2.2, 1.2, 1.0}, "shelf", "furniture");  // its top layer ends at the band's top
  scene.add({3.0, 2.0, 1.0}, {3.5, 2.5, 1.6}, "lamp", "furniture");   // above the band: no obstacle
  scene.add({1.5, 2.0, 0.0}, {1.55, 2.05, 0.05}, "cable", "object");  // one voxel on the floor
  const auto truth = scene.truth();
  const auto columns = sim::obstacle_columns(truth->voxels(), 0.0, 1.0);
  std::set<std::pair<int, int>> expected;
  for (const auto& [lo, hi] : std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>>{
           {{0.5, 0.5}, {1.0, 0.6}}, {{2.0, 1.0}, {2.2, 1.2}}, {{1.5, 2.0}, {1.55, 2.05}}})
    for (int kx = key_of(lo.x()); kx < key_of(hi.x()); ++kx)
      for (int ky = key_of(lo.y()); ky < key_of(hi.y()); ++ky) expected.insert({kx, ky});
  std::size_t found = 0;
  for (int kx = key_of(-0.5); kx < key_of(4.5); ++kx)
    for (int ky = key_of(-0.5); ky < key_of(3.5); ++ky) {
      const bool want = expected.count({kx, ky}) != 0;
      if (columns.at(kx, ky) != want) FAIL("column (" << kx << ", " << ky << ") " << (want ? "missed" : "extra"));
      found += want;
    }
  CHECK(found == expected.size());
  CHECK(columns.z_lo == 0.0);
  CHECK(columns.z_hi == 1.0);
  // The raster spans exactly the obstacles.
  CHECK(columns.kx0 == key_of(0.5));
  CHECK(columns.ky0 == key_of(0.5));
  CHECK(columns.nx == key_of(2.2) - key_of(0.5));
  CHECK(columns.ny == key_of(2.05) - key_of(0.5));

  // A taller band meets the lamp too; an empty band nothing.
  const auto tall = sim::obstacle_columns(truth->voxels(), 0.0, 1.7);
  CHECK(tall.at(key_of(3.2), key_of(2.2)));
  const auto none = sim::obstacle_columns(truth->voxels(), 2.5, 3.0);
  CHECK(none.nx == 0);
  CHECK_FALSE(none.at(key_of(0.7), key_of(0.55)));
}

TEST_CASE("a true world makes each band's obstacle columns once, for every thread, and keeps its bounds", "[sim]") {
  test::SimScene scene(3.0, 3.0);
  scene.floor();
  scene.wall(1.0, 0.0, 1.1, 3.0);
  const auto truth = scene.truth();
  CHECK(truth->bounds().min == truth->voxels().bounds().min);
  CHECK(truth->bounds().max == truth->voxels().bounds().max);
  std::vector<std::shared_ptr<const sim::ObstacleColumns>> seen(4);
  std::vector<std::thread> threads;
  for (std::size_t t = 0; t < seen.size(); ++t)
    threads.emplace_back([&, t] { seen[t] = truth->obstacle_columns(0.0, 1.2); });
  for (auto& t : threads) t.join();
  for (const auto& s : seen) CHECK(s == seen.front());
  const auto other = truth->obstacle_columns(0.0, 0.5);
  CHECK(other != seen.front());
  CHECK(truth->obstacle_columns(0.0, 0.5) == other);
  // The shared copy is what a fresh computation gives.
  const auto fresh = sim::obstacle_columns(truth->voxels(), 0.0, 1.2);
  CHECK(seen.front()->hit == fresh.hit);
  CHECK(seen.front()->kx0 == fresh.kx0);
  CHECK(seen.front()->nx == fresh.nx);
}
