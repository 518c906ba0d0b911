// Visibility benchmark on the workload: the real corridor model with the original
// system's topological map (191 places × 12 = 2292 viewpoints), location = the CSE491 region,
// target `any`. Prints figures and ratios to the castRay baseline measured in the same run, and
// writes JSON. Also: growth with building size on the example generator (1×, 4×, 16×).
#include <sys/resource.h>

#include <algorithm>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#include <nlohmann/json.hpp>

#include "bench_support.hpp"
#include "qaview/core/atomic_file.hpp"
#include "qaview/topology/topological_map.hpp"
#include "qaview/visibility/camera_rays.hpp"
#include "qaview/visibility/ray_caster.hpp"
#include "qaview/visibility/viewpoint_scorer.hpp"
#include "qaview/world/information_field.hpp"
#include "qaview/world/occupancy_map.hpp"
#include "qaview/world/semantic_map.hpp"
#include "qaview/world/voxel_map.hpp"

#if defined(QAVIEW_HAVE_EXAMPLE_BUILDING)
#include "building_generator.hpp"
#include "qaview/world/knowledge_base.hpp"
#include "qaview/world/prior.hpp"
#endif

namespace fs = std::filesystem;
using nlohmann::json;
using namespace qaview;

namespace {

using bench::load_average;
using bench::median;
using bench::peak_rss_mb;

/// Casts every viewpoint's camera rays with `caster` on `threads` threads (0 = all), through the
/// camera path the scorer uses (RayCaster::cast_from); returns seconds.
double cast_all(const visibility::RayCaster& caster, const std::vector<topology::Viewpoint>& views,
                const world::CameraParameters& camera, int threads, std::size_t every = 1,
                std::vector<std::vector<visibility::RayHit>>* keep = nullptr) {
  const visibility::CameraRayGrid grid(camera);
  std::vector<std::size_t> which;
  for (std::size_t i = 0; i < views.size(); i += every) which.push_back(i);
  if (keep) keep->assign(which.size(), {});
  const Stopwatch casting;
  tbb::task_arena arena(threads > 0 ? threads : tbb::task_arena::automatic);
  arena.execute([&] {
    tbb::parallel_for(std::size_t{0}, which.size(), [&](std::size_t k) {
      thread_local std::vector<Eigen::Vector3f> directions;
      thread_local std::vector<visibility::RayHit> hits;
      const auto& v = views[which[k]];
      grid.directions(v.theta, directions);
      hits.resize(directions.size());
      caster.cast_from(grid.origin(v.x, v.y), directions, camera.max_range_m, hits);
      if (keep) (*keep)[k] = hits;
    });
  });
  return casting.seconds();
}

struct Deviation {
  double within_1pct = 0, within_5pct = 0, median_rel = 0, p99_rel = 0, max_rel = 0;
  std::size_t compared = 0;
  bool same_best = false;
};

Deviation deviation(const visibility::ScoreResult& ref, const visibility::ScoreResult& other) {
  std::vector<double> by_id_ref, by_id_other;
  int max_id = 0;
  for (const auto& v : ref.ranked) max_id = std::max(max_id, v.viewpoint_id);
  by_id_ref.assign(static_cast<std::size_t>(max_id) + 1, 0);
  by_id_other = by_id_ref;
  for (const auto& v : ref.ranked) by_id_ref[static_cast<std::size_t>(v.viewpoint_id)] = v.score;
  for (const auto& v : other.ranked) by_id_other[static_cast<std::size_t>(v.viewpoint_id)] = v.score;
  Deviation d;
  std::vector<double> rel;
  for (std::size_t i = 0; i < by_id_ref.size(); ++i) {
    if (by_id_ref[i] <= 0 && by_id_other[i] <= 0) continue;
    const double r = std::abs(by_id_other[i] - by_id_ref[i]) / std::max(by_id_ref[i], by_id_other[i]);
    rel.push_back(r);
  }
  d.compared = rel.size();
  if (!rel.empty()) {
    d.within_1pct =
        static_cast<double>(std::count_if(rel.begin(), rel.end(), [](double r) { return r <= 0.01; })) / rel.size();
    d.within_5pct =
        static_cast<double>(std::count_if(rel.begin(), rel.end(), [](double r) { return r <= 0.05; })) / rel.size();
    std::sort(rel.begin(), rel.end());
    d.median_rel = rel[rel.size() / 2];
    d.p99_rel = rel[std::min(rel.size() - 1, rel.size() * 99 / 100)];
    d.max_rel = rel.back();
  }
  d.same_best = ref.best && other.best && ref.best->viewpoint_id == other.best->viewpoint_id;
  return d;
}

json deviation_json(const Deviation& d) {
  return {{"viewpoints_compared", d.compared}, {"within_1pct", d.within_1pct}, {"within_5pct", d.within_5pct},
          {"median_rel", d.median_rel},        {"p99_rel", d.p99_rel},         {"max_rel", d.max_rel},
          {"same_best", d.same_best}};
}

}  // namespace

int main(int argc, char** argv) {
  std::size_t castray_every = 25;
  int repeats = 5;
  bool scaling_run = true;
  std::string json_out;
  fs::path data = fs::path(QAVIEW_SOURCE_DIR).parent_path() / "shared" / "data" / "uw-cse";
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--castray-every" && i + 1 < argc)
      castray_every = std::stoul(argv[++i]);
    else if (a == "--repeats" && i + 1 < argc)
      repeats = std::stoi(argv[++i]);
    else if (a == "--json" && i + 1 < argc)
      json_out = argv[++i];
    else if (a == "--data" && i + 1 < argc)
      data = argv[++i];
    else if (a == "--no-scaling")
      scaling_run = false;
    else {
      std::fprintf(stderr,
                   "usage: bench_visibility [--castray-every N] [--repeats N] [--json OUT.json] [--data DIR] "
                   "[--no-scaling]\n");
      return 2;
    }
  }
  if (!fs::is_directory(data)) {
    std::fprintf(stderr, "bench_visibility: %s is absent\n", data.string().c_str());
    return 1;
  }
  json out;
  out["machine"] = {{"hardware_threads", std::thread::hardware_concurrency()}, {"load_average_start", load_average()}};
  const world::CameraParameters camera;
  const Stopwatch loading;
  world::VoxelMap voxels = world::VoxelMap::load(data / "real-floor4_corridor-model.bt");
  const auto topo = topology::load_topological_map(data / "real-floor4_corridor-topo.yaml");
  const auto views = topo.viewpoints();
  const auto region = world::load_region_yaml(data / "CSE491-region.yaml");
  const auto grid = world::load_occupancy_map(data / "real-floor4_corridor.yaml").geometry();
  const std::vector<double> uniform(grid.size(), 1.0 / static_cast<double>(grid.size()));
  const auto field = world::compute_information_field(voxels, grid, region, uniform);
  const double load_s = loading.seconds();
  const std::size_t rays_per_view = static_cast<std::size_t>(camera.rays_h) * camera.rays_v;
  const double all_rays = static_cast<double>(views.size() * rays_per_view);
  std::printf(
      "workload: real-floor4_corridor-model.bt (%zu occupied voxels), %zu viewpoints, %zu rays each, "
      "CSE491 (%zu voxels with P > 0), target any; load %.3f s; load average %.1f\n",
      voxels.occupied_count(), views.size(), rays_per_view, field.voxels.size(), load_s, load_average());
  out["workload"] = {{"octomap", "real-floor4_corridor-model.bt"},
                     {"topomap", "real-floor4_corridor-topo.yaml"},
                     {"viewpoints", views.size()},
                     {"rays_per_viewpoint", rays_per_view},
                     {"location", "CSE491"},
                     {"target", "any"},
                     {"field_voxels", field.voxels.size()},
                     {"load_s", load_s}};

  // Embree caster: mesh and BVH.
  std::vector<double> build_times;
  std::optional<visibility::EmbreeRayCaster> embree;
  for (int r = 0; r < 3; ++r) {
    const Stopwatch building;
    embree.emplace(voxels.octree());
    build_times.push_back(building.seconds());
  }
  const auto& ms = embree->stats();
  std::printf(
      "\nembree mesh: %zu occupied voxels, %zu exposed faces -> %zu rectangles = %zu triangles "
      "(%.1fx fewer than per-face); mesh %.3f s, BVH %.3f s, total %.3f s (median of 3); %.1f MB\n",
      ms.occupied_voxels, ms.exposed_faces, ms.rectangles, ms.triangles,
      2.0 * static_cast<double>(ms.exposed_faces) / static_cast<double>(ms.triangles), ms.mesh_seconds,
      ms.build_seconds, median(build_times), ms.memory_bytes / 1e6);
  out["embree_mesh"] = {{"occupied_voxels", ms.occupied_voxels},
                        {"exposed_faces", ms.exposed_faces},
                        {"rectangles", ms.rectangles},
                        {"triangles", ms.triangles},
                        {"mesh_s", ms.mesh_seconds},
                        {"bvh_s", ms.build_seconds},
                        {"total_s", median(build_times)},
                        {"memory_mb", ms.memory_bytes / 1e6}};

  // Baseline: castRay on a sample of viewpoints, one thread, extrapolated.
  const visibility::OctomapRayCaster octo(voxels.octree());
  std::vector<std::vector<visibility::RayHit>> octo_hits, embree_hits;
  const double octo_s = cast_all(octo, views, camera, 1, castray_every, &octo_hits);
  const std::size_t sample = octo_hits.size();
  const double octo_ms_per_view = 1e3 * octo_s / static_cast<double>(sample);
  const double octo_total = octo_ms_per_view * 1e-3 * static_cast<double>(views.size());
  const double octo_rays_s = static_cast<double>(sample * rays_per_view) / octo_s;
  std::printf(
      "\nbaseline castRay (1 thread, %zu of %zu viewpoints, extrapolated): %.2f ms/viewpoint, %.3f Mrays/s, "
      "all viewpoints %.1f s\n",
      sample, views.size(), octo_ms_per_view, octo_rays_s / 1e6, octo_total);
  // Agreement of the hit voxels on the sample.
  cast_all(*embree, views, camera, 0, castray_every, &embree_hits);
  std::size_t same = 0, total = 0;
  for (std::size_t k = 0; k < sample; ++k)
    for (std::size_t i = 0; i < octo_hits[k].size(); ++i) {
      const auto& a = octo_hits[k][i];
      const auto& b = embree_hits[k][i];
      ++total;
      same += a.hit == b.hit && (!a.hit || a.key == b.key);
    }
  const double agreement = static_cast<double>(same) / static_cast<double>(total);
  std::printf("embree vs castRay hit voxel: identical on %zu / %zu rays = %.4f %%\n", same, total, 100 * agreement);
  out["castray"] = {{"threads", 1},
                    {"sample_viewpoints", sample},
                    {"ms_per_viewpoint", octo_ms_per_view},
                    {"rays_per_s", octo_rays_s},
                    {"extrapolated_total_s", octo_total}};
  out["agreement"] = {{"rays", total}, {"identical", same}, {"fraction", agreement}};

  // Embree casting only.
  json cast_json = json::array();
  std::printf("\nembree casting only (camera rays of all %zu viewpoints)\n", views.size());
  for (int threads : {1, 2}) {
    std::vector<double> t;
    for (int r = 0; r < repeats; ++r) t.push_back(cast_all(*embree, views, camera, threads));
    const double s = median(t);
    std::printf("  %d thread(s): %.3f s, %.1f Mrays/s, %.3f ms/viewpoint, %.0fx castRay\n", threads, s,
                all_rays / s / 1e6, 1e3 * s / views.size(), octo_total / s);
    cast_json.push_back({{"threads", threads},
                         {"total_s", s},
                         {"rays_per_s", all_rays / s},
                         {"ms_per_viewpoint", 1e3 * s / views.size()},
                         {"ratio_to_castray", octo_total / s}});
  }
  out["embree_cast"] = cast_json;

  // The scorer from scratch (caster built), default and panoramic, without and with pruning.
  std::printf("\nscorer from scratch (caster already built; median of %d)\n", repeats);
  json scorer_json = json::array();
  std::optional<visibility::ScoreResult> reference, panoramic_result;
  for (bool panoramic : {false, true}) {
    for (bool prune : {false, true}) {
      visibility::ScorerOptions o;
      o.panoramic = panoramic;
      o.prune = prune;
      const Stopwatch constructing;
      visibility::ViewpointScorer scorer(voxels, views, camera, o);
      const double construct_s = constructing.seconds();
      std::vector<double> t;
      visibility::ScoreResult r;
      for (int k = 0; k < repeats; ++k) {
        r = scorer.score(field);
        t.push_back(r.stats.seconds);
      }
      const double s = median(t);
      std::printf(
          "  %-9s %-10s: %.3f s (%zu viewpoints cast, %zu rays, %.1f Mrays/s), %.0fx castRay; caster build %.3f s; "
          "v* = %d (score %.4g)\n",
          panoramic ? "panoramic" : "default", prune ? "pruned" : "all", s, r.stats.viewpoints_cast, r.stats.rays_cast,
          r.stats.rays_cast / s / 1e6, octo_total / s, construct_s, r.best ? r.best->viewpoint_id : -1,
          r.best ? r.best->score : 0.0);
      scorer_json.push_back({{"panoramic", panoramic},
                             {"prune", prune},
                             {"score_s", s},
                             {"viewpoints_cast", r.stats.viewpoints_cast},
                             {"rays_cast", r.stats.rays_cast},
                             {"rays_per_s", r.stats.rays_cast / s},
                             {"ratio_to_castray", octo_total / s},
                             {"caster_build_s", construct_s},
                             {"best", r.best ? r.best->viewpoint_id : -1}});
      if (!prune && !panoramic) reference = r;
      if (!prune && panoramic) panoramic_result = r;
    }
  }
  out["scorer"] = scorer_json;
  const Deviation dev = deviation(*reference, *panoramic_result);
  std::printf(
      "panoramic vs default scores (%zu viewpoints with a score): within 1 %%: %.1f %%, within 5 %%: %.1f %%, "
      "median %.2f %%, p99 %.2f %%, max %.2f %% relative; same v*: %s\n",
      dev.compared, 100 * dev.within_1pct, 100 * dev.within_5pct, 100 * dev.median_rel, 100 * dev.p99_rel,
      100 * dev.max_rel, dev.same_best ? "yes" : "no");
  out["panoramic_deviation"] = deviation_json(dev);

  // The visibility index: build, questions, incremental update.
  visibility::ViewpointScorer indexed(voxels, views, camera);
  const auto& is = indexed.build_index();
  std::vector<double> q;
  visibility::ScoreResult answer;
  for (int k = 0; k < 20; ++k) {
    answer = indexed.score(field);
    q.push_back(answer.stats.seconds);
  }
  const Deviation idx_dev = deviation(*reference, answer);
  std::printf(
      "\nvisibility index: build %.3f s (%zu rays), %zu entries over %zu voxels, %.1f MB; "
      "question %.3f ms (median of 20), identical to direct: %s\n",
      is.build_seconds, is.rays_cast, is.entries, is.voxels, is.memory_bytes / 1e6, 1e3 * median(q),
      idx_dev.max_rel == 0 && idx_dev.same_best ? "yes" : "no");
  out["index"] = {{"build_s", is.build_seconds},
                  {"entries", is.entries},
                  {"voxels", is.voxels},
                  {"memory_mb", is.memory_bytes / 1e6},
                  {"question_ms", 1e3 * median(q)},
                  {"identical_to_direct", idx_dev.max_rel == 0 && idx_dev.same_best}};

  // Incremental: a 1 m × 1 m × 2 m box appears in the corridor next to the region, then goes.
  const Eigen::Vector3d lo(8.0, 11.0, 0.0);
  world::Box3 box;
  box.min = lo;
  box.max = lo + Eigen::Vector3d(1.0, 1.0, 2.0);
  std::vector<double> up, up_caster, up_cast;
  std::size_t recast = 0, recast_rays = 0;
  bool identical = true;
  for (int k = 0; k < 4; ++k) {
    const bool add = k % 2 == 0;
    for (double x = lo.x() + 0.025; x < box.max.x(); x += 0.05)
      for (double y = lo.y() + 0.025; y < box.max.y(); y += 0.05)
        for (double z = 0.025; z < box.max.z(); z += 0.05) voxels.set_occupied({x, y, z}, add);
    const auto st = indexed.update(box);
    up.push_back(st.seconds);
    up_caster.push_back(st.caster_seconds);
    up_cast.push_back(st.cast_seconds);
    recast = st.viewpoints_recast;
    recast_rays = st.rays_cast;
    if (k == 0) {
      visibility::ViewpointScorer full(voxels, views, camera);
      const auto a = full.score(field), b = indexed.score(field);
      identical = deviation(a, b).max_rel == 0;
    }
  }
  std::printf(
      "incremental update, 1 x 1 x 2 m box: %.4f s (caster re-mesh + BVH %.4f s; %zu viewpoints see the box: %zu of "
      "their rays cast before and after the change, %.4f s), identical to a full rebuild: %s\n",
      median(up), median(up_caster), recast, recast_rays, median(up_cast), identical ? "yes" : "no");
  out["incremental"] = {{"box_m", {1.0, 1.0, 2.0}},      {"total_s", median(up)},       {"caster_s", median(up_caster)},
                        {"cast_s", median(up_cast)},     {"viewpoints_recast", recast}, {"rays_cast", recast_rays},
                        {"identical_to_full", identical}};

  // Growth with building size on the example generator.
  json scaling = json::array();
  std::printf("\nscaling on the example floor generator (prior M3D, places every 3 m on free cells, 12 yaws)\n");
#if defined(QAVIEW_HAVE_EXAMPLE_BUILDING)
  const fs::path tables_dir(QAVIEW_EXAMPLE_DATA_DIR);
  const auto tables = world::read_knowledge_base_csv(tables_dir / "people.csv", tables_dir / "locations.csv",
                                                     tables_dir / "targets.csv");
  std::printf(
      "  scale  occupied voxels  triangles  viewpoints  caster (s)  score all (s)  ms/viewpoint  index (s)  question "
      "(ms)\n");
  for (int scale : {1, 4, 16}) {
    if (!scaling_run) break;
    examples::BuildingOptions bo;
    bo.scale = scale;
    const auto building = examples::generate_building(tables, bo);
    const world::VoxelMap prior = world::build_prior(building.map, building.semantics);
    const auto& g = building.map.geometry();
    std::vector<topology::Viewpoint> vs;
    const int step = std::max(1, static_cast<int>(std::lround(3.0 / g.resolution)));
    const int clear = static_cast<int>(std::ceil(0.3 / g.resolution));
    int id = 1, place = 1;
    for (int cy = clear; cy < g.height - clear; cy += step)
      for (int cx = clear; cx < g.width - clear; cx += step) {
        bool ok = true;
        for (int dy = -clear; dy <= clear && ok; ++dy)
          for (int dx = -clear; dx <= clear && ok; ++dx)
            ok = building.map.state(cx + dx, cy + dy) == world::CellState::Free;
        if (!ok) continue;
        const auto c = g.cell_center(cx, cy);
        for (int k = 0; k < 12; ++k) vs.push_back({id++, place, c.x(), c.y(), k * 3.14159265358979 / 6});
        ++place;
      }
    const auto& loc = building.semantics.locations.front();
    const std::vector<double> u(g.size(), 1.0 / static_cast<double>(g.size()));
    const auto f = world::compute_information_field(prior, g, loc, u);
    visibility::ScorerOptions o;
    o.prune = false;
    const Stopwatch constructing;
    visibility::ViewpointScorer s(prior, vs, camera, o);
    const double caster_s = constructing.seconds();
    const auto r = s.score(f);
    const auto& st = s.build_index();
    std::vector<double> qq;
    for (int k = 0; k < 5; ++k) qq.push_back(s.score(f).stats.seconds);
    std::printf("  %4dx  %15zu  %9zu  %10zu  %10.3f  %13.3f  %12.3f  %9.3f  %13.3f\n", scale, prior.occupied_count(),
                dynamic_cast<const visibility::EmbreeRayCaster&>(s.caster()).stats().triangles, vs.size(), caster_s,
                r.stats.seconds, 1e3 * r.stats.seconds / static_cast<double>(vs.size()), st.build_seconds,
                1e3 * median(qq));
    scaling.push_back({{"scale", scale},
                       {"occupied_voxels", prior.occupied_count()},
                       {"viewpoints", vs.size()},
                       {"caster_s", caster_s},
                       {"score_all_s", r.stats.seconds},
                       {"index_s", st.build_seconds},
                       {"question_ms", 1e3 * median(qq)}});
  }
#else
  std::printf("  (skipped: the example building generator is not built)\n");
#endif
  out["scaling"] = scaling;

  out["peak_rss_mb"] = peak_rss_mb();
  out["machine"]["load_average_end"] = load_average();
  std::printf("\npeak RSS %.1f MB; load average at the end %.1f (2 cores shared: re-run when quiet)\n", peak_rss_mb(),
              load_average());
  if (!json_out.empty()) write_text_atomically(json_out, out.dump(1) + "\n");
  return 0;
}
