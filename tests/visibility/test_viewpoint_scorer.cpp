// ViewpointScorer: hand-computed scores on analytic scenes, statuses, reachability, pruning,
// the visibility index, incremental updates against full rebuilds, determinism.
#include <catch2/catch.hpp>

#include <algorithm>
#include <numbers>
#include <random>
#include <set>

#include "qaview/core/error.hpp"
#include "qaview/visibility/camera_rays.hpp"
#include "qaview/visibility/score_ranking.hpp"
#include "qaview/visibility/viewpoint_scorer.hpp"
#include "scenes.hpp"

using namespace qaview;
using Eigen::Vector3d;
using visibility::ScoreStatus;
using visibility::ViewpointScorer;

namespace {

// Door scene: wall at x = 2 m with a 1 m × 2 m door, back wall at x = 4 m, floor; all 0.1 m voxels.
test::Scene door_scene(bool closed) {
  test::Scene s;
  s.add({-1.0, -3.0, -0.1}, {4.1, 3.0, 0.0});  // floor
  s.add({2.0, -3.0, 0.0}, {2.1, -0.5, 2.5});
  s.add({2.0, 0.5, 0.0}, {2.1, 3.0, 2.5});
  s.add({2.0, -0.5, 2.0}, {2.1, 0.5, 2.5});
  if (closed) s.add({2.0, -0.5, 0.0}, {2.1, 0.5, 2.0});
  s.add({4.0, -3.0, 0.0}, {4.1, 3.0, 2.5});
  return s;
}

// The field "the back wall": every voxel of the x = 4.0..4.1 layer, weight 1.
world::InformationField back_wall_field(const octomap::OcTree& tree) {
  world::InformationField f;
  const auto x = tree.coordToKey(4.05);
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    if (!tree.isNodeOccupied(*it) || it.getDepth() != tree.getTreeDepth()) continue;
    if (it.getKey()[0] == x) f.voxels.push_back({it.getKey(), 1.0});
  }
  std::sort(f.voxels.begin(), f.voxels.end(), [](const auto& a, const auto& b) {
    return std::lexicographical_compare(&a.key[0], &a.key[0] + 3, &b.key[0], &b.key[0] + 3);
  });
  f.total_weight = static_cast<double>(f.voxels.size());
  return f;
}

std::vector<topology::Viewpoint> views_at(const std::vector<Eigen::Vector2d>& positions, int yaws) {
  std::vector<topology::Viewpoint> v;
  int id = 1;
  for (std::size_t p = 0; p < positions.size(); ++p)
    for (int k = 0; k < yaws; ++k)
      v.push_back({id++, static_cast<int>(p) + 1, positions[p].x(), positions[p].y(), 2 * std::numbers::pi * k / yaws});
  return v;
}

void require_same_scores(const visibility::ScoreResult& a, const visibility::ScoreResult& b) {
  REQUIRE(a.ranked.size() == b.ranked.size());
  for (std::size_t i = 0; i < a.ranked.size(); ++i) {
    INFO("rank " << i);
    REQUIRE(a.ranked[i].viewpoint_id == b.ranked[i].viewpoint_id);
    REQUIRE(a.ranked[i].score == b.ranked[i].score);
    REQUIRE(a.ranked[i].visible == b.ranked[i].visible);
  }
}

}  // namespace

TEST_CASE("door open/closed: the score is the number of distinct back-wall voxels seen") {
  const world::CameraParameters cam;
  for (bool closed : {false, true}) {
    const auto scene = door_scene(closed);
    const auto tree = scene.tree();
    const auto field = back_wall_field(tree);
    REQUIRE(field.voxels.size() == 60 * 25 + 60);  // the wall and the floor row under it
    const std::vector<topology::Viewpoint> views = {{1, 1, 0.013, 0.021, 0.0}, {2, 1, 0.013, 0.021, std::numbers::pi}};
    // Expected: the distinct analytic first hits on the back wall of viewpoint 1's rays.
    std::vector<visibility::Ray> rays;
    visibility::CameraRayGrid(cam).rays(0.013, 0.021, 0.0, rays);
    std::set<std::array<int, 3>> expected;
    const auto x_back = tree.coordToKey(4.05);
    for (const auto& r : rays) {
      const auto k = scene.first_hit(r, cam.max_range_m);
      if (k && (*k)[0] == x_back) expected.insert({(*k)[0], (*k)[1], (*k)[2]});
    }
    for (auto backend : {visibility::RayCasterBackend::Embree, visibility::RayCasterBackend::Octomap}) {
      visibility::ScorerOptions o;
      o.backend = backend;
      ViewpointScorer scorer(tree, views, cam, o);
      const auto r = scorer.score(field);
      if (closed) {
        CHECK(expected.empty());
        CHECK(r.status == ScoreStatus::NothingVisible);
        CHECK_FALSE(r.best.has_value());
        CHECK(r.ranked[0].score == 0.0);
      } else {
        // Looking through the door from 2 m: a good part of the wall, each voxel once.
        CHECK(expected.size() > 300);
        REQUIRE(r.status == ScoreStatus::Ok);
        REQUIRE(r.best);
        CHECK(r.best->viewpoint_id == 1);
        // Within the analytic set up to edge ties (none expected off the voxel edges here).
        CHECK(std::abs(static_cast<double>(r.best->visible) - static_cast<double>(expected.size())) <= 2);
        CHECK(r.best->score == Catch::Detail::Approx(static_cast<double>(r.best->visible)).epsilon(1e-9));
        CHECK(r.ranked[1].score == 0.0);  // looking away
        REQUIRE(r.places.size() == 1);
        CHECK(r.places[0].best_viewpoint_id == 1);
        CHECK(r.places[0].viewpoints == 2);
      }
    }
  }
}

TEST_CASE("unreachable viewpoints score 0, unknown ids are rejected") {
  const auto tree = door_scene(false).tree();
  const auto field = back_wall_field(tree);
  ViewpointScorer scorer(tree, views_at({{0.013, 0.021}, {0.5, -0.3}}, 4), test::small_camera());
  const auto before = scorer.score(field);
  REQUIRE(before.best);
  const int best = before.best->viewpoint_id;
  scorer.set_reachable(best, false);
  CHECK_FALSE(scorer.reachable(best));
  const auto after = scorer.score(field);
  for (const auto& v : after.ranked)
    if (v.viewpoint_id == best) {
      CHECK(v.score == 0.0);
      CHECK_FALSE(v.reachable);
    }
  REQUIRE(after.best);
  CHECK(after.best->viewpoint_id != best);
  CHECK_THROWS_AS(scorer.set_reachable(9999, false), InvalidArgument);
  CHECK_THROWS_AS(scorer.reachable(-1), InvalidArgument);
}

TEST_CASE("the scorer ranks and summarises its places as rank_scores does, and keeps its message") {
  const auto tree = door_scene(false).tree();
  const auto field = back_wall_field(tree);
  const ViewpointScorer scorer(tree, views_at({{0.013, 0.021}, {0.5, -0.3}, {-0.4, 0.2}}, 4), test::small_camera());
  const auto r = scorer.score(field);
  REQUIRE(r.status == ScoreStatus::Ok);
  REQUIRE(r.best);
  CHECK(r.message ==
        "best viewpoint " + std::to_string(r.best->viewpoint_id) + " (place " + std::to_string(r.best->place_id) + ")");
  auto again = r;
  std::reverse(again.ranked.begin(), again.ranked.end());
  again.places.clear();
  again.best.reset();
  visibility::rank_scores(again);
  REQUIRE(again.ranked.size() == r.ranked.size());
  for (std::size_t i = 0; i < r.ranked.size(); ++i) CHECK(again.ranked[i].viewpoint_id == r.ranked[i].viewpoint_id);
  REQUIRE(again.places.size() == 3);
  REQUIRE(r.places.size() == 3);
  for (std::size_t i = 0; i < r.places.size(); ++i) {
    CHECK(again.places[i].place_id == r.places[i].place_id);
    CHECK(again.places[i].best_viewpoint_id == r.places[i].best_viewpoint_id);
    CHECK(again.places[i].total_score == r.places[i].total_score);
    CHECK(again.places[i].viewpoints == 4);
  }
  REQUIRE(again.best);
  CHECK(again.best->viewpoint_id == r.best->viewpoint_id);
}

TEST_CASE("pruning, the index and thread counts never change a score") {
  auto scene = door_scene(false);
  scene.add({-30.0, -3.0, 0.0}, {-29.9, 3.0, 2.5});  // a far wall, so far viewpoints lie inside the map
  const auto tree = scene.tree();
  const auto field = back_wall_field(tree);
  const auto views = views_at({{0.013, 0.021}, {1.2, 1.7}, {-1.0, -2.0}, {-20.0, 0.5}, {-25.0, -1.0}}, 6);
  visibility::ScorerOptions no_prune;
  no_prune.prune = false;
  const auto reference = ViewpointScorer(tree, views, test::small_camera(), no_prune).score(field);
  ViewpointScorer pruned(tree, views, test::small_camera());
  const auto p = pruned.score(field);
  CHECK(p.stats.viewpoints_pruned == 12);  // the two places 20+ m away, 8 m range
  require_same_scores(reference, p);
  for (int threads : {1, 2, 3}) {
    visibility::ScorerOptions o;
    o.threads = threads;
    ViewpointScorer s(tree, views, test::small_camera(), o);
    require_same_scores(reference, s.score(field));
    s.build_index();
    const auto indexed = s.score(field);
    CHECK(indexed.stats.used_index);
    require_same_scores(reference, indexed);
  }
}

TEST_CASE("statuses: empty field, no viewpoints, outside the map, empty map") {
  const auto tree = door_scene(false).tree();
  const auto views = views_at({{0.013, 0.021}}, 4);
  ViewpointScorer scorer(tree, views, test::small_camera());
  const auto empty = scorer.score(world::InformationField{});
  CHECK(empty.status == ScoreStatus::EmptyField);
  CHECK(empty.message == "no occupied voxel in the region: all scores are 0");
  CHECK(empty.ranked.size() == 4);
  CHECK_FALSE(empty.best);
  const auto field = back_wall_field(tree);
  CHECK(ViewpointScorer(tree, {}, test::small_camera()).score(field).status == ScoreStatus::NoViewpoints);
  const auto outside = ViewpointScorer(tree, views_at({{50, 50}}, 2), test::small_camera()).score(field);
  CHECK(outside.status == ScoreStatus::NoViewpointInsideMap);
  CHECK_FALSE(outside.ranked[0].inside_map);
  // Some outside, some inside: the inside ones are scored, the message says so.
  auto mixed_views = views_at({{0.013, 0.021}}, 1);
  mixed_views.push_back({99, 9, 80.0, 0.0, 0.0});
  const auto mixed = ViewpointScorer(tree, mixed_views, test::small_camera()).score(field);
  CHECK(mixed.status == ScoreStatus::Ok);
  CHECK(mixed.message.find("1 viewpoint(s) outside the map") != std::string::npos);
  octomap::OcTree none(0.05);
  const auto e = ViewpointScorer(none, views, test::small_camera()).score(field);
  CHECK(e.status == ScoreStatus::NoViewpointInsideMap);
  CHECK(e.message.find("empty") != std::string::npos);
  CHECK(visibility::to_string(ScoreStatus::EmptyField) == "empty_field");
}

TEST_CASE("bad input: camera parameters, options, duplicate ids") {
  const auto tree = door_scene(false).tree();
  const auto views = views_at({{0.0, 0.0}}, 2);
  world::CameraParameters cam;
  cam.hfov_deg = 180;
  CHECK_THROWS_AS(ViewpointScorer(tree, views, cam), InvalidArgument);
  cam = {};
  cam.max_range_m = 0;
  CHECK_THROWS_AS(ViewpointScorer(tree, views, cam), InvalidArgument);
  cam = {};
  cam.rays_v = 0;
  CHECK_THROWS_AS(ViewpointScorer(tree, views, cam), InvalidArgument);
  visibility::ScorerOptions o;
  CHECK_FALSE(o.validate());
  o.threads = -1;
  REQUIRE(o.validate());
  CHECK(o.validate()->field == "threads");
  CHECK_THROWS_AS(ViewpointScorer(tree, views, test::small_camera(), o), InvalidArgument);
  CHECK_THROWS_WITH(ViewpointScorer(tree, views, test::small_camera(), o),
                    "ScorerOptions::threads: must be >= 0 (got -1)");
  o = {};
  o.ignore_unknown = false;
  REQUIRE(o.validate());
  CHECK(o.validate()->field == "ignore_unknown");
  o.backend = visibility::RayCasterBackend::Octomap;
  CHECK_FALSE(o.validate());
  // The Embree options are named by their path.
  o = {};
  o.embree.chunk_voxels = 0;
  REQUIRE(o.validate());
  CHECK(*o.validate() == Invalid{"embree.chunk_voxels", "must be in [1, 64] (got 0)"});
  CHECK_THROWS_WITH(ViewpointScorer(tree, views, test::small_camera(), o),
                    "ScorerOptions::embree.chunk_voxels: must be in [1, 64] (got 0)");
  auto dup = views;
  dup[1].id = dup[0].id;
  CHECK_THROWS_AS(ViewpointScorer(tree, dup, test::small_camera()), InvalidArgument);
}

TEST_CASE("incremental updates equal full rebuilds on random changes") {
  // Embree re-casts only the rays through the change (default and panoramic rays) against their
  // recorded hits, or (variant 3: a range too long for a record) cast before and after; the
  // OctoMap caster reads the live tree, so it re-casts the affected viewpoints whole. Variants 4-6
  // repeat 0, 1 and 3 with interest boxes (a corner of the room and a slab of a wall): their
  // scores of a field inside the boxes equal a full scorer's without boxes, and their visible
  // voxels are the full scorer's inside the boxes.
  for (int variant = 0; variant < 7; ++variant) {
    const bool with_interest = variant >= 4;
    const int base = with_interest ? (variant == 4 ? 0 : variant == 5 ? 1 : 3) : variant;
    const bool panoramic = base == 1;
    const auto backend = base == 2 ? visibility::RayCasterBackend::Octomap : visibility::RayCasterBackend::Embree;
    auto camera = test::small_camera();
    if (base == 3) camera.max_range_m = 60.0;  // 600 voxels of 0.1 m: beyond HitRecord::kMaxOffset
    std::mt19937_64 rng(panoramic ? 11 : 5 + variant);
    test::Scene scene;
    scene.res = 0.1;
    scene.add({-3.0, -3.0, -0.1}, {3.0, 3.0, 0.0});  // floor
    scene.add({-3.0, -3.0, 0.0}, {-2.9, 3.0, 2.5});
    scene.add({2.9, -3.0, 0.0}, {3.0, 3.0, 2.5});
    scene.add({-3.0, -3.0, 0.0}, {3.0, -2.9, 2.5});
    scene.add({-3.0, 2.9, 0.0}, {3.0, 3.0, 2.5});
    auto tree = scene.tree();
    // No camera on the room's diagonals: a ray through an exact voxel corner (from (-1.5, -1.5)
    // at 45 degrees to (2.9, 2.9)) hits either voxel, by the triangles' floating-point order,
    // which a re-meshed chunk may change (seen with clang).
    auto views = views_at({{-1.48, -1.5}, {1.5, -1.46}, {0.2, 0.3}, {-1.2, 1.8}, {1.7, 1.1}}, 12);
    views.push_back({1000, 1, -1.48, -1.5, 0.1});  // off the place's panoramic column lattice: cast alone
    visibility::ScorerOptions o;
    o.panoramic = panoramic;
    o.backend = backend;
    o.embree.chunk_voxels = 16;
    visibility::ScorerOptions with = o;
    if (with_interest) {
      with.interest.resize(2);
      with.interest[0].min = {0.4, -1.0, -50.0};
      with.interest[0].max = {2.95, 2.0, 50.0};
      with.interest[1].min = {-3.0, -2.0, 1.0};
      with.interest[1].max = {-2.9, -1.2, 1.6};
    }
    const auto of_interest = [&](const octomap::OcTreeKey& k) {
      if (!with_interest) return true;
      const Vector3d c(tree.keyToCoord(k[0]), tree.keyToCoord(k[1]), tree.keyToCoord(k[2]));
      return std::any_of(with.interest.begin(), with.interest.end(), [&](const world::Box3& b) {
        return (c.array() >= b.min.array()).all() && (c.array() <= b.max.array()).all();
      });
    };
    ViewpointScorer inc(tree, views, camera, with);
    const auto& built = inc.build_index();
    if (with_interest) {
      ViewpointScorer everything(tree, views, camera, o);
      CHECK(built.rays_cast < everything.build_index().rays_cast * 3 / 4);
    }
    // Hit records: 4 bytes per ray cast (none when the range is too long for one).
    if (base == 3)
      CHECK(built.reach_bytes < views.size() * 64);
    else
      CHECK(built.reach_bytes >= 4 * built.rays_cast);
    // The field: every voxel of the room, weight by height.
    std::uniform_int_distribution<int> cell(-28, 27), size(1, 8), height(0, 20);
    Vector3d last_lo(2.9, -1.0, 0.5), last_hi(3.0, 0.0, 1.5);
    for (int round = 0; round < 8; ++round) {
      // A random block appears or disappears.
      // Every third round removes the block added before (or a part of a wall).
      const bool add = round % 3 != 2;
      Vector3d lo(cell(rng) * 0.1, cell(rng) * 0.1, height(rng) * 0.1);
      Vector3d hi = lo + Vector3d(size(rng) * 0.1, size(rng) * 0.1, size(rng) * 0.1);
      if (!add) {
        lo = last_lo;
        hi = last_hi;
      }
      last_lo = lo;
      last_hi = hi;
      world::Box3 changed;
      for (double x = lo.x() + 0.05; x < hi.x(); x += 0.1)
        for (double y = lo.y() + 0.05; y < hi.y(); y += 0.1)
          for (double z = lo.z() + 0.05; z < hi.z(); z += 0.1) {
            auto* n = tree.search(x, y, z);
            const bool was = n && tree.isNodeOccupied(n);
            if (was == add) continue;
            tree.setNodeValue(octomap::point3d(static_cast<float>(x), static_cast<float>(y), static_cast<float>(z)),
                              add ? 2.0f : -2.0f);  // log-odds: clearly occupied / clearly free
            const Vector3d c(x, y, z);
            if (changed.empty()) {
              changed.min = c.array() - 0.05;
              changed.max = c.array() + 0.05;
            } else {
              changed.min = changed.min.cwiseMin(Vector3d(c.array() - 0.05));
              changed.max = changed.max.cwiseMax(Vector3d(c.array() + 0.05));
            }
          }
      CHECK_FALSE(changed.empty());
      const auto st = inc.update(changed);
      ViewpointScorer full(tree, views, camera, o);
      full.build_index();
      INFO("round " << round << " variant " << variant);
      CHECK(st.viewpoints_recast <= views.size());
      for (std::size_t i = 0; i < views.size(); ++i) {
        auto expected = full.visible_voxels(i);
        std::erase_if(expected, [&](const octomap::OcTreeKey& k) { return !of_interest(k); });
        REQUIRE(inc.visible_voxels(i) == expected);
      }
      world::InformationField field;
      for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it)
        if (tree.isNodeOccupied(*it) && it.getDepth() == tree.getTreeDepth() && of_interest(it.getKey()))
          field.voxels.push_back({it.getKey(), 0.1 + it.getCoordinate().z()});
      require_same_scores(inc.score(field), full.score(field));
      CHECK(inc.score(field).best.has_value());
    }
  }
}

TEST_CASE("an update far from every viewpoint's view re-casts nothing") {
  auto scene = door_scene(false);
  scene.add({-30.0, -3.0, 0.0}, {-29.9, 3.0, 2.5});
  auto tree = scene.tree();
  ViewpointScorer s(tree, views_at({{0.013, 0.021}}, 4), test::small_camera());
  s.build_index();
  world::Box3 b;
  b.min = {-29.9, 0, 0};
  b.max = {-29.8, 0.1, 0.1};
  tree.updateNode(octomap::point3d(-29.85f, 0.05f, 0.05f), true);
  CHECK(s.update(b).viewpoints_recast == 0);
  // Behind the camera but within range: only the views facing it.
  b.min = {-1.5, -0.1, 1.0};
  b.max = {-1.4, 0.0, 1.1};
  tree.updateNode(octomap::point3d(-1.45f, -0.05f, 1.05f), true);
  const auto st = s.update(b);
  CHECK(st.viewpoints_recast >= 1);
  CHECK(st.viewpoints_recast <= 3);
  // Only the rays that can pass through the 0.1 m box, cast before and after the change.
  const std::size_t per_view = static_cast<std::size_t>(test::small_camera().rays_h * test::small_camera().rays_v);
  CHECK(st.rays_cast > 0);
  CHECK(st.rays_cast < st.viewpoints_recast * per_view / 4);
}

TEST_CASE("panoramic scores stay close to the default ones") {
  const auto tree = door_scene(false).tree();
  const auto field = back_wall_field(tree);
  const auto views = views_at({{0.013, 0.021}, {0.8, -0.4}}, 12);
  const world::CameraParameters cam;
  visibility::ScorerOptions pano;
  pano.panoramic = true;
  const auto a = ViewpointScorer(tree, views, cam).score(field);
  const auto b = ViewpointScorer(tree, views, cam, pano).score(field);
  REQUIRE(a.best);
  REQUIRE(b.best);
  // Panoramic columns are 1.2 % denser and shifted by up to half a column: every score within
  // 5 % of the best score, and the default v* within 5 % of the panoramic best.
  auto score_of = [](const visibility::ScoreResult& r, int id) {
    for (const auto& v : r.ranked)
      if (v.viewpoint_id == id) return v.score;
    return -1.0;
  };
  for (const auto& v : a.ranked) {
    INFO("viewpoint " << v.viewpoint_id << " default " << v.score << " panoramic " << score_of(b, v.viewpoint_id));
    CHECK(std::abs(v.score - score_of(b, v.viewpoint_id)) <= 0.05 * a.best->score);
  }
  CHECK(score_of(b, a.best->viewpoint_id) >= 0.95 * b.best->score);
  CHECK(b.stats.rays_cast < a.stats.rays_cast / 3);
}

TEST_CASE("an update skips the rays blocked before the change and re-casts those that hit it") {
  // The closed door hides the back wall: a voxel freed in the back wall changes no ray's first
  // hit, and no ray is cast; a door voxel freed (the first hit of some rays) is re-cast.
  auto tree = door_scene(true).tree();
  const auto views = views_at({{0.013, 0.021}}, 4);
  ViewpointScorer s(tree, views, test::small_camera());
  s.build_index();
  CHECK(s.index_stats().reach_bytes >= views.size() * test::small_camera().rays_h * test::small_camera().rays_v * 2);
  const auto free_voxel = [&](double x, double y, double z) {
    tree.setNodeValue(octomap::point3d(static_cast<float>(x), static_cast<float>(y), static_cast<float>(z)), -2.0f);
    world::Box3 b;
    b.min = Vector3d(x, y, z).array() - 0.05;
    b.max = Vector3d(x, y, z).array() + 0.05;
    return s.update(b);
  };
  const auto check_rebuild = [&] {
    ViewpointScorer full(tree, views, test::small_camera());
    full.build_index();
    for (std::size_t i = 0; i < views.size(); ++i) REQUIRE(s.visible_voxels(i) == full.visible_voxels(i));
    require_same_scores(s.score(back_wall_field(tree)), full.score(back_wall_field(tree)));
  };
  const auto behind = free_voxel(4.05, 0.05, 1.25);
  CHECK(behind.viewpoints_recast >= 1);  // the view facing it may see the box ...
  CHECK(behind.rays_cast == 0);          // ... but every ray towards it stops at the door
  check_rebuild();
  CHECK(s.score(back_wall_field(tree)).best == std::nullopt);
  // A hole in the door at the camera's height: the rays that hit those voxels go through.
  visibility::IndexUpdateStats door;
  for (double z = 1.05; z < 1.6; z += 0.1)
    for (double y = -0.45; y < 0.5; y += 0.1) {
      const auto st = free_voxel(2.05, y, z);
      door.rays_cast += st.rays_cast;
    }
  CHECK(door.rays_cast > 0);
  check_rebuild();
  CHECK(s.score(back_wall_field(tree)).best.has_value());
}

TEST_CASE("interest boxes: a field outside them and an invalid box are refused") {
  const auto tree = door_scene(false).tree();
  const auto views = views_at({{0.013, 0.021}}, 4);
  visibility::ScorerOptions o;
  o.interest.resize(1);
  o.interest[0].min = {3.9, -3.0, -1.0};
  o.interest[0].max = {4.2, 3.0, 3.0};
  ViewpointScorer s(tree, views, test::small_camera(), o);
  s.build_index();
  // The back wall lies in the box: the same scores as without it.
  require_same_scores(s.score(back_wall_field(tree)),
                      ViewpointScorer(tree, views, test::small_camera()).score(back_wall_field(tree)));
  // Only the view facing the back wall has rays into the box.
  CHECK(s.index_stats().rays_cast > 0);
  CHECK(s.index_stats().rays_cast <=
        static_cast<std::size_t>(test::small_camera().rays_h * test::small_camera().rays_v));
  world::InformationField floor;
  floor.voxels.push_back({tree.coordToKey(0.05, 0.05, -0.05), 1.0});
  floor.total_weight = 1;
  CHECK_THROWS_AS(s.score(floor), InvalidArgument);
  CHECK_THROWS_WITH(s.score(floor), Catch::Contains("interest"));
  o.interest[0].max.x() = 3.0;  // max below min
  CHECK_THROWS_WITH(ViewpointScorer(tree, views, test::small_camera(), o), Catch::Contains("interest[0]"));
  o.interest[0].max.x() = INFINITY;
  CHECK_THROWS_WITH(ViewpointScorer(tree, views, test::small_camera(), o), Catch::Contains("interest[0]"));
}
