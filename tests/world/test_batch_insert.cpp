// The batched depth-frame insert gives exactly octomap's insertPointCloud result: the same
// classified state for every voxel, on empty and on pruned (prior-like) trees, with and without a
// range limit, and reports exactly the voxels whose state and occupancy changed.
#include <catch2/catch.hpp>

#include <random>
#include <set>

#include "qaview/core/error.hpp"
#include "qaview/world/voxel_map.hpp"

using namespace qaview::world;
using Eigen::Vector3d;
using Eigen::Vector3f;

namespace {

/// A room-like tree: saturated occupied walls and a table, pruned as build_prior leaves it.
std::unique_ptr<octomap::OcTree> room(double res) {
  auto tree = std::make_unique<octomap::OcTree>(res);
  const auto set = [&](double x, double y, double z) {
    auto* n = tree->updateNode(octomap::point3d(x, y, z), true);
    n->setLogOdds(tree->getClampingThresMaxLog());
  };
  for (double z = res / 2; z < 2.0; z += res)
    for (double t = res / 2; t < 4.0; t += res) {
      set(t, 0.025, z);
      set(t, 3.975, z);
      set(0.025, t, z);
      set(3.975, t, z);
    }
  for (double x = 1.5 + res / 2; x < 2.3; x += res)
    for (double y = 1.5 + res / 2; y < 2.3; y += res) set(x, y, 0.725);
  tree->updateInnerOccupancy();
  tree->prune();
  return tree;
}

/// The state of every finest voxel in the box [-m, 4 + m] x [-m, 4 + m] x [1.25 - m, 1.25 + m]:
/// every voxel a ray of at most `margin` metres from an origin in the room can reach.
std::vector<VoxelState> states(const VoxelMap& m, double margin) {
  std::vector<VoxelState> out;
  const double r = m.resolution();
  for (double x = -margin + r / 2; x < 4 + margin; x += r)
    for (double y = -margin + r / 2; y < 4 + margin; y += r)
      for (double z = 1.25 - margin + r / 2; z < 1.25 + margin; z += r) out.push_back(m.state({x, y, z}));
  return out;
}

std::vector<Vector3f> random_frame(std::mt19937& rng, const Vector3d& origin, int n, float longest) {
  std::uniform_real_distribution<float> az(-0.6f, 0.6f), el(-0.5f, 0.4f), range(0.2f, longest);
  const float yaw = std::uniform_real_distribution<float>(-3.1f, 3.1f)(rng);
  std::vector<Vector3f> pts;
  for (int i = 0; i < n; ++i) {
    const float a = yaw + az(rng), e = el(rng), d = range(rng);
    pts.push_back(origin.cast<float>() +
                  d * Vector3f(std::cos(e) * std::cos(a), std::cos(e) * std::sin(a), std::sin(e)));
  }
  return pts;
}

/// Inserts one frame into `ours` with insert_point_cloud and into `ref` with insertPointCloud and
/// requires the same state for every voxel within `margin` and exactly the reported changes.
void check_frame(VoxelMap& ours, octomap::OcTree& ref, const std::vector<Vector3f>& pts, const Vector3d& origin,
                 double max_range, double margin) {
  // The voxels the frame can touch: octomap's own update sets.
  octomap::Pointcloud cloud;
  for (const auto& p : pts) cloud.push_back(p.x(), p.y(), p.z());
  const octomap::point3d o(origin.x(), origin.y(), origin.z());
  octomap::KeySet free_keys, occupied_keys;
  ref.computeUpdate(cloud, o, free_keys, occupied_keys, max_range);
  std::vector<octomap::OcTreeKey> touched(free_keys.begin(), free_keys.end());
  touched.insert(touched.end(), occupied_keys.begin(), occupied_keys.end());
  std::vector<VoxelState> before;
  for (const auto& k : touched) before.push_back(ours.key_state(k));

  const VoxelUpdate u = ours.insert_point_cloud(pts, origin, max_range);
  ref.insertPointCloud(cloud, o, max_range);
  VoxelMap ref_view(std::make_unique<octomap::OcTree>(ref));
  REQUIRE(states(ours, margin) == states(ref_view, margin));
  CHECK(ours.occupied_count() == ref_view.occupied_count());
  // The reported changes are exactly the voxels whose state changed.
  std::size_t changed = 0, flipped = 0;
  for (std::size_t i = 0; i < touched.size(); ++i) {
    const VoxelState after = ours.key_state(touched[i]);
    REQUIRE(after == ref_view.key_state(touched[i]));
    changed += before[i] != after;
    flipped += (before[i] == VoxelState::Occupied) != (after == VoxelState::Occupied);
  }
  CHECK(u.voxels_changed == changed);
  CHECK(u.flipped.size() == flipped);
  if (flipped > 0) {
    CHECK_FALSE(u.occupancy_changed.empty());
    for (const auto& k : u.flipped) {
      const Vector3d c = ours.center(k);
      CHECK((c.array() >= u.occupancy_changed.min.array()).all());
      CHECK((c.array() <= u.occupancy_changed.max.array()).all());
    }
  }
}

/// Random frames from origins in the room (points up to `longest` metres away), inserted both ways.
void check_frames(std::unique_ptr<octomap::OcTree> start, double max_range, float longest, unsigned seed) {
  // Every voxel a ray reaches lies within the reach of the origin.
  const double margin = (max_range > 0 ? std::min<double>(max_range, longest) : longest) + 0.1;
  auto copy = std::make_unique<octomap::OcTree>(*start);
  VoxelMap ours(std::move(start));
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> pos(0.5, 3.5);
  for (int frame = 0; frame < 12; ++frame) {
    const Vector3d origin(pos(rng), pos(rng), 1.25);
    check_frame(ours, *copy, random_frame(rng, origin, 400, longest), origin, max_range, margin);
  }
}

}  // namespace

TEST_CASE("batched insert equals insertPointCloud on an empty tree") {
  check_frames(std::make_unique<octomap::OcTree>(0.05), -1.0, 2.0f, 1);
  check_frames(std::make_unique<octomap::OcTree>(0.1), 2.5, 4.0f, 2);
}

TEST_CASE("batched insert equals insertPointCloud on a pruned, saturated room") {
  check_frames(room(0.05), 1.5, 2.5f, 3);
  check_frames(room(0.05), -1.0, 2.0f, 4);
}

TEST_CASE("batched insert equals insertPointCloud for rays along the axes and the diagonals") {
  // Direction components that are exactly 0 (no step on that axis) and exact ties between the
  // axes' next voxel borders (diagonals from a voxel centre or a voxel corner).
  for (const Vector3d& origin : {Vector3d(2.025, 2.025, 1.275), Vector3d(2.0, 2.0, 1.25)}) {
    auto start = room(0.05);
    auto copy = std::make_unique<octomap::OcTree>(*start);
    VoxelMap ours(std::move(start));
    std::vector<Vector3f> pts;
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz)
          if (dx || dy || dz) pts.push_back((origin + 0.8 * Vector3d(dx, dy, dz)).cast<float>());
    check_frame(ours, *copy, pts, origin, 4.5, 1.5);
  }
}

TEST_CASE("batched insert equals insertPointCloud for a frame whose key box is too large for the mark grids") {
  // Rays without a range limit spanning 50 x 50 x 50 m at 0.1 m: 125 M cells, more than the 64 M
  // of the grids, so the keys are collected, sorted and merged instead.
  auto start = std::make_unique<octomap::OcTree>(0.1);
  auto copy = std::make_unique<octomap::OcTree>(*start);
  VoxelMap ours(std::move(start));
  const Vector3d origin(0.05, 0.05, 1.05);
  const std::vector<Vector3f> pts = {Vector3f(25.0f, 25.0f, 25.0f), Vector3f(-25.0f, -25.0f, -25.0f),
                                     Vector3f(3.0f, -1.0f, 1.05f), Vector3f(0.05f, 0.05f, 1.95f)};
  check_frame(ours, *copy, pts, origin, -1.0, 0.5);
  CHECK(ours.state({25.0, 25.0, 25.0}) == VoxelState::Occupied);
  CHECK(ours.state({-12.475, -12.475, -11.975}) == VoxelState::Free);  // half way along the second ray
}

TEST_CASE("a hit on a saturated wall changes nothing, a saturated object needs several misses to clear") {
  VoxelMap m(room(0.05));
  // A ray that ends in the wall (already saturated occupied): the unknown space it crosses becomes
  // free (59 voxels), the wall does not change, no occupancy flips.
  const std::vector<Vector3f> wall = {Vector3f(3.975f, 1.025f, 1.275f)};
  const auto w = m.insert_point_cloud(wall, Vector3d(1.025, 1.025, 1.275), 4.5);
  CHECK(w.voxels_changed == 59);
  CHECK(w.flipped.empty());
  CHECK(w.occupancy_changed.empty());
  CHECK(m.state({3.975, 1.025, 1.275}) == VoxelState::Occupied);
  // A ray down through the table top, ending under it: its end point becomes occupied (a flip
  // from unknown); the saturated table voxel it crosses needs several misses before it is free.
  const std::vector<Vector3f> through = {Vector3f(1.925f, 1.925f, 0.325f)};
  const auto v = m.insert_point_cloud(through, Vector3d(1.925, 1.925, 1.275), 4.5);
  REQUIRE(v.flipped.size() == 1);
  CHECK(m.state({1.925, 1.925, 0.325}) == VoxelState::Occupied);
  REQUIRE(m.state({1.925, 1.925, 0.725}) == VoxelState::Occupied);
  int misses = 1;
  while (m.state({1.925, 1.925, 0.725}) == VoxelState::Occupied && misses < 20) {
    m.insert_point_cloud(through, Vector3d(1.925, 1.925, 1.275), 4.5);
    ++misses;
  }
  CHECK(misses > 1);
  CHECK(misses < 20);
  CHECK(m.state({1.925, 1.925, 0.725}) == VoxelState::Free);
}

TEST_CASE("ground points clear space up to and including the point, unless another ray ends there") {
  VoxelMap m(0.05);
  const Vector3d origin(0.025, 0.025, 1.275);
  const std::vector<Vector3f> ground = {Vector3f(1.025f, 0.025f, 0.025f)};
  const auto u = m.insert_point_cloud({}, origin, 4.5, ground);
  CHECK(u.flipped.empty());
  CHECK(m.state({1.025, 0.025, 0.025}) == VoxelState::Free);
  CHECK(m.state({0.525, 0.025, 0.65}) == VoxelState::Free);  // on the ray
  // The same voxel as an obstacle end point in the same frame: occupied wins.
  VoxelMap both(0.05);
  const std::vector<Vector3f> hit = {Vector3f(1.03f, 0.03f, 0.03f)};
  const auto v = both.insert_point_cloud(hit, origin, 4.5, ground);
  CHECK(v.flipped.size() == 1);
  CHECK(both.state({1.025, 0.025, 0.025}) == VoxelState::Occupied);
  const std::vector<Vector3f> nan = {Vector3f(std::nanf(""), 0, 0)};
  CHECK_THROWS_AS(m.insert_point_cloud({}, origin, 4.5, nan), qaview::InvalidArgument);
}

TEST_CASE("per end voxel tracing traces the first ray of each end voxel and marks every end point") {
  // Two rays from row y = 1 (0.05..0.1) end in the same voxel of row y = 0 at x = 1.0: A (to
  // y = 0.049) stays in row 1 until x ~ 0.96, B (to y = 0.001) drops to row 0 at x ~ 0.35.
  const Vector3d origin(0.025, 0.075, 0.025);
  const Vector3f a(1.01f, 0.049f, 0.025f), b(1.01f, 0.001f, 0.025f);
  const Vector3d row1(0.525, 0.075, 0.025), row0(0.525, 0.025, 0.025);
  const auto insert = [&](std::vector<Vector3f> pts, RayTracing tracing) {
    VoxelMap m(0.05);
    m.insert_point_cloud(pts, origin, 4.5, {}, tracing);
    return m;
  };
  const VoxelMap exact = insert({a, b}, RayTracing::Exact);
  CHECK(exact.state(row1) == VoxelState::Free);
  CHECK(exact.state(row0) == VoxelState::Free);
  const VoxelMap first_a = insert({a, b}, RayTracing::PerEndVoxel);
  CHECK(first_a.state(row1) == VoxelState::Free);
  CHECK(first_a.state(row0) == VoxelState::Unknown);
  const VoxelMap first_b = insert({b, a}, RayTracing::PerEndVoxel);
  CHECK(first_b.state(row1) == VoxelState::Unknown);
  CHECK(first_b.state(row0) == VoxelState::Free);
  for (const VoxelMap* m : {&exact, &first_a, &first_b}) CHECK(m->state(a.cast<double>()) == VoxelState::Occupied);
  // A ground point whose voxel another ray already reaches is still cleared.
  VoxelMap g(0.05);
  g.insert_point_cloud({}, origin, 4.5, std::vector<Vector3f>{a, b}, RayTracing::PerEndVoxel);
  CHECK(g.state(a.cast<double>()) == VoxelState::Free);
}

TEST_CASE("per end voxel tracing of a dense frame: the same occupied voxels, free space within 5 % of exact") {
  // 40 000 rays ending on the room's walls (the inner faces at 0.05 and 3.95 m), floor and
  // ceiling from inside it, as a depth camera's: many rays per end voxel.
  std::mt19937 rng(5);
  const Vector3d origin(1.0, 1.2, 1.25);
  VoxelMap exact(room(0.05)), merged(room(0.05));
  std::vector<Vector3f> pts;
  std::uniform_real_distribution<double> az(-0.5, 0.5), el(-0.4, 0.4);
  for (int i = 0; i < 40000; ++i) {
    const double a = 0.3 + az(rng), e = el(rng);
    const Vector3d d(std::cos(e) * std::cos(a), std::cos(e) * std::sin(a), std::sin(e));
    double t = 1e9;
    for (int k = 0; k < 3; ++k) {
      const double lo = k < 2 ? 0.05 : 0.0, hi = k < 2 ? 3.95 : 2.5;
      if (d[k] > 0) t = std::min(t, (hi - origin[k]) / d[k]);
      if (d[k] < 0) t = std::min(t, (lo - origin[k]) / d[k]);
    }
    pts.push_back((origin + (t - 1e-4) * d).cast<float>());
  }
  exact.insert_point_cloud(pts, origin, 4.5);
  merged.insert_point_cloud(pts, origin, 4.5, {}, RayTracing::PerEndVoxel);
  const auto e = states(exact, 3.1), m = states(merged, 3.1);
  std::size_t exact_free = 0, merged_free = 0, occupied_differ = 0, free_only_merged = 0;
  for (std::size_t i = 0; i < e.size(); ++i) {
    exact_free += e[i] == VoxelState::Free;
    merged_free += m[i] == VoxelState::Free;
    occupied_differ += (e[i] == VoxelState::Occupied) != (m[i] == VoxelState::Occupied);
    free_only_merged += m[i] == VoxelState::Free && e[i] != VoxelState::Free;
  }
  CHECK(occupied_differ == 0);
  CHECK(free_only_merged == 0);
  REQUIRE(exact_free > 10000);
  CHECK(merged_free < exact_free);  // some free space was only on the other rays
  // Measured: 75 036 of 77 768 (96.5 %); docs/design/m3d-updates.md.
  CHECK(static_cast<double>(merged_free) >= 0.95 * static_cast<double>(exact_free));
}
