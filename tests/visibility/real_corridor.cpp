// Real-data checks on the corridor model: Embree against castRay (hit voxels, scores, v*), the
// panoramic option's deviation, the index against direct scoring. Subsampled to stay fast (also
// under AddressSanitizer); the full workload is in benchmarks/visibility.
#include <catch2/catch.hpp>

#include <algorithm>
#include <map>

#include "qaview/topology/topological_map.hpp"
#include "qaview/visibility/camera_rays.hpp"
#include "qaview/visibility/viewpoint_scorer.hpp"
#include "qaview/world/information_field.hpp"
#include "qaview/world/occupancy_map.hpp"
#include "qaview/world/semantic_map.hpp"
#include "test_support.hpp"

using namespace qaview;

namespace {

struct Corridor {
  world::VoxelMap voxels;
  std::vector<topology::Viewpoint> views;
  world::InformationField field;
};

const Corridor& corridor() {
  static const Corridor c = [] {
    const auto dir = test::uw_cse();
    Corridor k{world::VoxelMap::load(dir / "real-floor4_corridor-model.bt"), {}, {}};
    k.views = topology::load_topological_map(dir / "real-floor4_corridor-topo.yaml").viewpoints();
    const auto grid = world::load_occupancy_map(dir / "real-floor4_corridor.yaml").geometry();
    const auto region = world::load_region_yaml(dir / "CSE491-region.yaml");
    k.field = world::compute_information_field(k.voxels, grid, region, std::vector<double>(grid.size(), 1.0));
    return k;
  }();
  return c;
}

std::map<int, double> by_id(const visibility::ScoreResult& r) {
  std::map<int, double> m;
  for (const auto& v : r.ranked) m[v.viewpoint_id] = v.score;
  return m;
}

}  // namespace

TEST_CASE("corridor: Embree hits the same voxel as castRay on >= 99.99 % of rays") {
  const auto& c = corridor();
  REQUIRE(c.views.size() == 2292);
  const world::CameraParameters cam;
  const visibility::CameraRayGrid grid(cam);
  const visibility::EmbreeRayCaster embree(c.voxels.octree());
  const visibility::OctomapRayCaster octo(c.voxels.octree());
  // The mesh: far fewer triangles than two per exposed face.
  CHECK(embree.stats().triangles * 10 < 2 * embree.stats().exposed_faces);
  std::size_t same = 0, total = 0, hits = 0;
  std::vector<visibility::Ray> rays;
  for (std::size_t i = 0; i < c.views.size(); i += 191) {  // 12 viewpoints, all yaws mixed
    grid.rays(c.views[i].x, c.views[i].y, c.views[i].theta, rays);
    std::vector<visibility::RayHit> a(rays.size()), b(rays.size());
    embree.cast(rays, cam.max_range_m, a);
    octo.cast(rays, cam.max_range_m, b);
    for (std::size_t k = 0; k < rays.size(); ++k) {
      ++total;
      hits += b[k].hit;
      same += a[k].hit == b[k].hit && (!a[k].hit || a[k].key == b[k].key);
    }
  }
  INFO(same << " / " << total << " identical");
  CHECK(hits > total / 4);
  CHECK(static_cast<double>(same) >= 0.9999 * static_cast<double>(total));
}

TEST_CASE("corridor: Embree and castRay scores agree within 1 % and give the same v*") {
  const auto& c = corridor();
  const world::CameraParameters cam;
  const auto embree = visibility::ViewpointScorer(c.voxels, c.views, cam).score(c.field);
  REQUIRE(embree.status == visibility::ScoreStatus::Ok);
  REQUIRE(embree.best);
  // castRay on a subset: the 12 best viewpoints by Embree and 12 others that see the region
  // (44 viewpoints of 2292 see a voxel of CSE491).
  std::vector<topology::Viewpoint> subset;
  std::vector<int> ids;
  for (std::size_t k = 0; k < embree.ranked.size() && ids.size() < 12; ++k)
    ids.push_back(embree.ranked[k].viewpoint_id);
  for (std::size_t k = 13; k < embree.ranked.size() && ids.size() < 24; k += 2)
    if (embree.ranked[k].score > 0) ids.push_back(embree.ranked[k].viewpoint_id);
  for (const auto& v : c.views)
    if (std::find(ids.begin(), ids.end(), v.id) != ids.end()) subset.push_back(v);
  REQUIRE(subset.size() >= 20);
  visibility::ScorerOptions o;
  o.backend = visibility::RayCasterBackend::Octomap;
  const auto octo = visibility::ViewpointScorer(c.voxels, subset, cam, o).score(c.field);
  REQUIRE(octo.best);
  CHECK(octo.best->viewpoint_id == embree.best->viewpoint_id);
  const auto e = by_id(embree);
  std::size_t within = 0;
  for (const auto& v : octo.ranked) {
    INFO("viewpoint " << v.viewpoint_id << ": castRay " << v.score << ", Embree " << e.at(v.viewpoint_id));
    within += std::abs(v.score - e.at(v.viewpoint_id)) <= 0.01 * v.score;
  }
  CHECK(static_cast<double>(within) >= 0.99 * static_cast<double>(octo.ranked.size()));
}

TEST_CASE("corridor: the index answers exactly as direct casting") {
  const auto& c = corridor();
  const world::CameraParameters cam;
  visibility::ViewpointScorer s(c.voxels, c.views, cam);
  const auto direct = s.score(c.field);
  s.build_index();
  const auto indexed = s.score(c.field);
  CHECK(indexed.stats.used_index);
  REQUIRE(direct.ranked.size() == indexed.ranked.size());
  for (std::size_t i = 0; i < direct.ranked.size(); ++i) {
    REQUIRE(direct.ranked[i].viewpoint_id == indexed.ranked[i].viewpoint_id);
    REQUIRE(direct.ranked[i].score == indexed.ranked[i].score);
  }
  CHECK(s.index_stats().memory_bytes < 100'000'000);
}

TEST_CASE("corridor: the panoramic option stays close to the default grid") {
  const auto& c = corridor();
  const world::CameraParameters cam;
  visibility::ScorerOptions pano;
  pano.panoramic = true;
  const auto a = visibility::ViewpointScorer(c.voxels, c.views, cam).score(c.field);
  const auto b = visibility::ViewpointScorer(c.voxels, c.views, cam, pano).score(c.field);
  REQUIRE(a.best);
  REQUIRE(b.best);
  CHECK(b.stats.rays_cast * 3 < a.stats.rays_cast);
  const auto pa = by_id(a), pb = by_id(b);
  std::vector<double> rel;
  double total = 0, moved = 0;
  for (const auto& [id, s] : pa) {
    if (s <= 0 && pb.at(id) <= 0) continue;
    rel.push_back(std::abs(pb.at(id) - s) / std::max(s, pb.at(id)));
    total += s;
    moved += std::abs(pb.at(id) - s);
  }
  std::sort(rel.begin(), rel.end());
  REQUIRE(rel.size() >= 30);  // 44 viewpoints see CSE491
  const double median = rel[rel.size() / 2];
  INFO("median relative deviation " << median << ", score-weighted " << moved / total);
  // Bounds from the measured deviation (benchmarks/visibility/README.md): the same v*, a median
  // deviation under 2 %, and under 15 % of the total score moved. The panoramic rays differ (101
  // columns 0.968° apart instead of 100 at 0.980°), which matters most for viewpoints that see
  // only a few voxels of the region.
  CHECK(b.best->viewpoint_id == a.best->viewpoint_id);
  CHECK(median <= 0.02);
  CHECK(moved / total <= 0.15);
}
