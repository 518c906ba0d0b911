#include "replay.hpp"

#include <algorithm>
#include <cstdio>

#include "bench_support.hpp"
#include "building_generator.hpp"
#include "qaview/core/stopwatch.hpp"
#include "qaview/world/knowledge_base.hpp"

namespace qaview::bench {

using nlohmann::json;

namespace fs = std::filesystem;

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const std::size_t i = std::min(v.size() - 1, static_cast<std::size_t>(p * static_cast<double>(v.size() - 1) + 0.5));
  return v[i];
}

json stats_ms(const std::vector<double>& seconds) {
  std::vector<double> ms;
  for (double s : seconds) ms.push_back(1e3 * s);
  return {{"median_ms", bench::median(ms)}, {"p95_ms", percentile(ms, 0.95)}, {"max_ms", percentile(ms, 1.0)}};
}

fs::path write_example(const fs::path& dir, int scale) {
  const fs::path data = QAVIEW_EXAMPLE_DATA_DIR;
  const auto tables = world::read_knowledge_base_csv(data / "people.csv", data / "locations.csv", data / "targets.csv");
  examples::BuildingOptions o;
  o.scale = scale;
  world::PriorOptions prior;
  prior.seed = 1;
  examples::write_building(examples::generate_building(tables, o), dir, prior);
  return dir / "world.yaml";
}

session::SessionOptions seeded(std::uint64_t seed) {
  session::SessionOptions o;
  o.scene.prior.seed = seed;
  o.scene.topomap.gibbs.seed = seed;
  return o;
}

RecordedRun record_run(const fs::path& world, const base::Query& query, const execution::LiveScorerOptions& live,
                       const std::function<void(sim::SimulationOptions&)>& adjust) {
  const Stopwatch whole;
  // What Session::simulated does, with a depth sensor in between that records the frames.
  session::SimulatedSources in;
  in.scene.world = world;
  const auto files = session::resolve_truth(in);
  base::Scene scene = base::load_scene(in.scene, seeded(1).scene);
  auto truth = std::make_shared<const sim::TrueWorld>(sim::TrueWorld::load(files.truth, files.labels));
  auto sim_options = sim::SimulationOptions::from_manifest(scene.world->manifest);
  sim_options.seed = 1;
  if (adjust) adjust(sim_options);
  sim::Simulation simulation(*scene.world, truth, {21.0, 5.5, 0.0}, sim_options);
  auto robot = simulation.robot();
  RecordingDepthSensor recorder(robot.depth);
  session::SessionOptions options = seeded(1);
  options.executor.live = live;
  session::Session session(std::move(scene), {robot.navigator, recorder, robot.camera, robot.clock}, options);
  RecordedRun out;
  out.load_s = whole.seconds();
  out.result = session.ask(query);
  out.wall_s = whole.seconds();
  out.frames = std::move(recorder.frames);
  out.frames_rendered = simulation.frames_rendered();
  return out;
}

void to_octomap(const execution::DepthFrame& frame, octomap::Pointcloud& cloud, octomap::point3d& origin) {
  cloud.clear();
  cloud.reserve(frame.points.size());
  for (const Eigen::Vector3f& p : frame.points) cloud.push_back(p.x(), p.y(), p.z());
  origin = octomap::point3d(static_cast<float>(frame.origin.x()), static_cast<float>(frame.origin.y()),
                            static_cast<float>(frame.origin.z()));
}

Replay replay(const base::Scene& scene, const base::Query& query, const std::vector<execution::DepthFrame>& frames,
              int scratch_every, const execution::LiveScorerOptions& options, bool verbose) {
  Replay r;
  world::VoxelMap m3d(std::make_unique<octomap::OcTree>(scene.voxels.octree()));
  const auto descriptors = base::query_descriptors(base::parse_query(scene, query));
  execution::LiveScorer live(scene, m3d, descriptors, options);
  r.index_bytes = live.index_stats().memory_bytes;
  r.reach_bytes = live.index_stats().reach_bytes;
  r.candidates = live.candidates().size();
  r.viewpoints = scene.topomap.viewpoints().size();
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const Stopwatch t;
    const auto fi = live.integrate(frames[i]);
    const Stopwatch s;
    const auto scores = live.scores();
    r.score_s.push_back(s.seconds());
    r.live_s.push_back(t.seconds());
    r.insert_s.push_back(fi.insert_s);
    r.field_s.push_back(fi.field_s);
    r.update_s.push_back(fi.update_s);
    r.caster_s.push_back(fi.index.caster_seconds);
    r.cast_s.push_back(fi.index.cast_seconds);
    r.rays.push_back(static_cast<double>(fi.index.rays_cast));
    r.recast.push_back(static_cast<double>(fi.index.viewpoints_recast));
    r.flips.push_back(static_cast<double>(fi.voxels_flipped));
    r.box_volume.push_back(fi.flipped.empty() ? 0.0 : (fi.flipped.max - fi.flipped.min).prod());
    r.flipped += fi.voxels_flipped;
    r.best.push_back(scores.best ? scores.best->viewpoint_id : -1);
    if (verbose)
      std::fprintf(stderr,
                   "frame %zu: live %.1f ms (insert %.1f, field %.1f, caster %.1f, casting %.1f); %zu flips in %zu "
                   "groups, %zu viewpoints and %zu rays re-cast\n",
                   i, 1e3 * r.live_s.back(), 1e3 * fi.insert_s, 1e3 * fi.field_s, 1e3 * fi.index.caster_seconds,
                   1e3 * fi.index.cast_seconds, fi.voxels_flipped, fi.flip_groups, fi.index.viewpoints_recast,
                   fi.index.rays_cast);
    const bool last = i + 1 == frames.size();
    if ((scratch_every > 0 && i % static_cast<std::size_t>(scratch_every) == 0) || last) {
      const Stopwatch f;
      const auto fresh = execution::score_from_scratch(scene, m3d, live);
      r.scratch_s.push_back(f.seconds());
      const bool equal =
          !fresh.best == !scores.best && (!fresh.best || fresh.best->viewpoint_id == scores.best->viewpoint_id);
      if (!equal) ++r.mismatches;
      if (last) r.final_equal_from_scratch = equal;
    }
  }
  r.m3d_bytes = m3d.octree().memoryUsage();
  r.m3d = std::make_unique<octomap::OcTree>(m3d.octree());
  return r;
}

InsertComparison compare_insert(const octomap::OcTree& prior, const std::vector<execution::DepthFrame>& frames) {
  InsertComparison c;
  world::VoxelMap ours(std::make_unique<octomap::OcTree>(prior));
  octomap::OcTree theirs(prior);
  for (const execution::DepthFrame& f : frames) {
    octomap::Pointcloud cloud;
    octomap::point3d origin;
    to_octomap(f, cloud, origin);
    Stopwatch t;
    ours.insert_point_cloud(f.points, f.origin, f.max_range_m);
    c.ours_s.push_back(t.restart());
    theirs.insertPointCloud(cloud, origin, f.max_range_m, false, false);
    c.octomap_s.push_back(t.seconds());
    c.points.push_back(static_cast<double>(f.points.size()));
  }
  const TreeDifference d = compare_trees(ours.octree(), theirs);
  c.compared = d.compared;
  c.mismatches = d.differ;
  return c;
}

TreeDifference compare_trees(const octomap::OcTree& a, const octomap::OcTree& b) {
  TreeDifference d;
  const auto cls = [](const octomap::OcTree& tree, const octomap::OcTreeKey& key) {
    const octomap::OcTreeNode* n = tree.search(key);
    return n == nullptr ? 0 : tree.isNodeOccupied(n) ? 2 : 1;
  };
  const auto check = [&](const octomap::OcTree& x, const octomap::OcTree& y) {
    for (auto it = x.begin_leafs(), end = x.end_leafs(); it != end; ++it) {
      ++d.compared;
      const int cx = cls(x, it.getKey()), cy = cls(y, it.getKey());
      d.differ += cx != cy;
      d.occupancy_differ += (cx == 2) != (cy == 2);
    }
  };
  check(a, b);
  check(b, a);
  return d;
}

}  // namespace qaview::bench
