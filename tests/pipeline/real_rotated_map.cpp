// A rotated copy of a real map (../shared/data/uw-cse real-floor4_corridor, issue #14): the same
// image with origin [R·o, yaw] — the whole floor turned by the yaw about the map frame's origin.
// Places and views built on the copy are those of the original turned by the same rotation.
// Scores: M3D is the prior of each copy (rotated cells are rotated squares in the axis-aligned
// octree). A quarter turn maps the voxel grid onto itself, so scores and v* must turn exactly; at
// 0.5 rad the walls are voxelised differently and the scores may differ by what that changes.
#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>
#include <map>

#include <Eigen/Geometry>

#include "qaview/base/scene.hpp"
#include "qaview/pipeline/answer.hpp"
#include "qaview/world/occupancy_map.hpp"
#include "qaview/world/prior.hpp"
#include "qaview/world/semantic_map.hpp"
#include "test_support.hpp"

using namespace qaview;
namespace fs = std::filesystem;

namespace {

double angle_gap(double a, double b) {
  return std::abs(std::remainder(a - b, 2 * M_PI));
}

/// Writes map, prior octree and region of one copy of the floor into `dir` and scores it.
struct Scored {
  base::Scene scene;
  pipeline::AnswerResult answer;
};

Scored score_copy(const world::OccupancyMap& map, const std::vector<Eigen::Vector2d>& region,
                  const Eigen::Vector2d& start, const fs::path& dir) {
  world::save_occupancy_map(map, dir / "floor.yaml");
  world::build_prior(map, world::SemanticMap{}).save(dir / "floor.bt");
  {
    std::ofstream r(dir / "room.yaml");
    r.precision(17);
    r << "coordinates:\n";
    for (const auto& p : region) r << "- [" << p.x() << ", " << p.y() << "]\n";
  }
  base::SceneSources in;
  in.octomap = dir / "floor.bt";
  in.map = dir / "floor.yaml";
  in.region = dir / "room.yaml";
  base::SceneOptions options;
  options.topomap.gibbs.start_point = start;
  Scored out{base::load_scene(in, options), {}};
  out.answer = pipeline::answer(out.scene, base::Query::about({out.scene.region->id, "any"}));
  return out;
}

/// The original floor, its region and the sampler's seed (the centre of the cell holding (0, 0),
/// where the original seeded its sampler), scored once.
struct Floor {
  world::OccupancyMap map = world::load_occupancy_map(test::uw_cse() / "real-floor4_corridor.yaml");
  std::vector<Eigen::Vector2d> region = world::load_region(test::uw_cse() / "CSE491-region.yaml").area.front().outer;
  Eigen::Vector2d start = [this] {
    const Eigen::Vector2i c = map.geometry().world_to_cell({0.0, 0.0});
    return map.geometry().cell_center(c.x(), c.y());
  }();
  test::TempDir dir;
  Scored scored = score_copy(map, region, start, dir.path());
};

const Floor& floor_once() {
  static const Floor f;
  return f;
}

/// How a copy turned by `yaw` compares with the original.
struct Comparison {
  std::size_t places = 0;
  double place_gap_cells = 0, view_gap_rad = 0;  ///< largest deviation from the turned original
  double score_gap = 0;                          ///< largest |score' − score| of one viewpoint
  double best = 0, best_turned = 0;              ///< v*'s score, original and copy
  double original_best_on_copy = 0;              ///< the original v*'s viewpoint, scored on the copy
  double best_gap_cells = 0, best_angle_gap_rad = 0;
  int best_id = 0, best_id_turned = 0;
};

Comparison compare_turned(double yaw) {
  const Floor& f = floor_once();
  const Eigen::Rotation2Dd turn(yaw);
  world::MapGeometry g = f.map.geometry();
  g.origin = turn * g.origin;
  g.yaw = yaw;
  std::vector<Eigen::Vector2d> region;
  for (const auto& p : f.region) region.push_back(turn * p);
  const test::TempDir dir;
  const Scored s1 = score_copy(world::OccupancyMap(g, f.map.values()), region, turn * f.start, dir.path());
  const Scored& s0 = f.scored;
  CHECK(s1.scene.map.geometry().yaw == Approx(yaw));  // the saved copy keeps its yaw

  Comparison c;
  const double res = g.resolution;
  const auto& p0 = s0.scene.topomap.places;
  const auto& p1 = s1.scene.topomap.places;
  REQUIRE(p0.size() == p1.size());
  c.places = p0.size();
  for (std::size_t i = 0; i < p0.size(); ++i) {
    c.place_gap_cells = std::max(c.place_gap_cells, (p1[i].position - turn * p0[i].position).norm() / res);
    REQUIRE(p0[i].views.size() == p1[i].views.size());
    for (std::size_t k = 0; k < p0[i].views.size(); ++k)
      c.view_gap_rad = std::max(c.view_gap_rad, angle_gap(p1[i].views[k].theta, p0[i].views[k].theta + yaw));
  }
  const auto& r0 = s0.answer.score;
  const auto& r1 = s1.answer.score;
  REQUIRE(r0.best);
  REQUIRE(r1.best);
  std::map<int, double> on_copy;
  for (const auto& v : r1.ranked) on_copy[v.viewpoint_id] = v.score;
  for (const auto& v : r0.ranked) c.score_gap = std::max(c.score_gap, std::abs(on_copy.at(v.viewpoint_id) - v.score));
  c.best = r0.best->score;
  c.best_turned = r1.best->score;
  c.original_best_on_copy = on_copy.at(r0.best->viewpoint_id);
  c.best_id = r0.best->viewpoint_id;
  c.best_id_turned = r1.best->viewpoint_id;
  c.best_gap_cells =
      (Eigen::Vector2d(r1.best->x, r1.best->y) - turn * Eigen::Vector2d(r0.best->x, r0.best->y)).norm() / res;
  c.best_angle_gap_rad = angle_gap(r1.best->theta, r0.best->theta + yaw);
  WARN("turned by " << yaw << " rad: " << c.places << " places, largest place deviation " << c.place_gap_cells
                    << " cells, view " << c.view_gap_rad << " rad; v* " << c.best_id << " -> " << c.best_id_turned
                    << " (" << c.best_gap_cells << " cells), best score " << c.best << " -> " << c.best_turned
                    << ", the original v* on the copy " << c.original_best_on_copy << ", largest score difference "
                    << c.score_gap << " (" << 100 * c.score_gap / c.best << " % of the best)");
  return c;
}

}  // namespace

TEST_CASE("a quarter turn of the real corridor map: places, scores and v* turn exactly", "[real][yaw]") {
  const Comparison c = compare_turned(M_PI / 2);
  CHECK(c.places > 20u);
  CHECK(c.place_gap_cells < 1e-6);
  CHECK(c.view_gap_rad < 1e-9);
  CHECK(c.score_gap <= 1e-9 * c.best);
  CHECK(c.best_id_turned == c.best_id);
  CHECK(c.best_gap_cells < 1.0);
  CHECK(c.best_angle_gap_rad < 1e-9);
}

TEST_CASE("a copy of the real corridor map turned by 0.5 rad: the same places and views, turned", "[real][yaw]") {
  // No cell line of the copy lines up with the octree: places and views (made on the grid) turn
  // exactly; the scores see walls voxelised differently, so they are reported, and v* of the
  // original must stay a near-best viewpoint on the copy.
  const Comparison c = compare_turned(0.5);
  CHECK(c.places > 20u);
  CHECK(c.place_gap_cells < 1e-6);
  CHECK(c.view_gap_rad < 1e-9);
  CHECK(c.original_best_on_copy > 0.9 * c.best_turned);
}
