// The closed loop's speed (issue "Answer a question end to end"): on the example building with
// its Gibbs topological map, a question is answered by the simulated robot while every depth
// frame is recorded; the recorded frames are then replayed to time, per frame, the live
// integration (M3D insert + field update + incremental index update + re-estimating v*) against
// (a) a from-scratch re-score of the same M3D and (b) OctoMap's own insertPointCloud on the same
// frames (which must classify the same voxels). Also: the whole run's wall time and simulated
// seconds per wall second, and the per-frame cost at 4x and 16x the building's size.
//
// Run: <build>/benchmarks/execution/bench_execution [--json OUT.json] [--scratch-every N] [--group VOXELS]
//      [--all-rays] [--no-growth] [--verbose]   (--verbose: every replayed frame's breakdown on stderr)
// Reference result: reference.json beside this file; figures in README.md.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <octomap/OcTree.h>
#include <tbb/info.h>
#include <nlohmann/json.hpp>

#include "bench_support.hpp"
#include "building_generator.hpp"
#include "qaview/core/atomic_file.hpp"
#include "qaview/core/stopwatch.hpp"
#include "qaview/execution/live_scorer.hpp"
#include "qaview/pipeline/answer.hpp"
#include "qaview/session/session.hpp"

using nlohmann::json;
using namespace qaview;

namespace {

namespace fs = std::filesystem;

/// A depth sensor that passes on another's frames and keeps a copy of each.
class RecordingDepthSensor final : public execution::DepthSensor {
public:
  explicit RecordingDepthSensor(execution::DepthSensor& inner) : inner_(&inner) {}
  std::optional<execution::DepthFrame> poll() override {
    auto f = inner_->poll();
    if (f) frames.push_back(*f);
    return f;
  }
  std::vector<execution::DepthFrame> frames;

private:
  execution::DepthSensor* inner_;
};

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

/// The example building of `scale` written to `dir` (its prior with seed 1, as the main job).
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

/// Replays `frames` into a fresh M3D of `scene` with a LiveScorer for `query`; per frame the
/// integration and re-estimation times. With `scratch_every` > 0, every so many frames also the
/// from-scratch score of the same M3D (timed, and checked equal).
struct Replay {
  std::vector<double> live_s, insert_s, field_s, update_s, caster_s, cast_s, score_s, scratch_s;
  std::vector<double> rays, recast, flips, box_volume;  // per frame
  std::size_t flipped = 0, mismatches = 0;
  std::size_t candidates = 0, viewpoints = 0, index_bytes = 0, reach_bytes = 0;
};

Replay replay(const base::Scene& scene, const base::Query& query, const std::vector<execution::DepthFrame>& frames,
              int scratch_every, const execution::LiveScorerOptions& options, bool verbose = false) {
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
    if (verbose)
      std::fprintf(stderr,
                   "frame %zu: live %.1f ms (insert %.1f, field %.1f, caster %.1f, casting %.1f); %zu flips in %zu "
                   "groups, %zu viewpoints and %zu rays re-cast\n",
                   i, 1e3 * r.live_s.back(), 1e3 * fi.insert_s, 1e3 * fi.field_s, 1e3 * fi.index.caster_seconds,
                   1e3 * fi.index.cast_seconds, fi.voxels_flipped, fi.flip_groups, fi.index.viewpoints_recast,
                   fi.index.rays_cast);
    if (scratch_every > 0 && i % static_cast<std::size_t>(scratch_every) == 0) {
      const Stopwatch f;
      const auto fresh = execution::score_from_scratch(scene, m3d, live);
      r.scratch_s.push_back(f.seconds());
      if (!fresh.best != !scores.best || (fresh.best && fresh.best->viewpoint_id != scores.best->viewpoint_id))
        ++r.mismatches;
    }
  }
  return r;
}

/// VoxelMap::insert_point_cloud against OctoMap's insertPointCloud (discretize off, the same
/// range) frame by frame into two copies of `prior`; then every leaf of either tree is looked up
/// in the other and their occupancy classes (unknown, free, occupied) compared.
struct InsertComparison {
  std::vector<double> ours_s, octomap_s, points;
  std::size_t compared = 0, mismatches = 0;
};

InsertComparison compare_insert(const octomap::OcTree& prior, const std::vector<execution::DepthFrame>& frames) {
  InsertComparison c;
  world::VoxelMap ours(std::make_unique<octomap::OcTree>(prior));
  octomap::OcTree theirs(prior);
  for (const execution::DepthFrame& f : frames) {
    octomap::Pointcloud cloud;
    cloud.reserve(f.points.size());
    for (const Eigen::Vector3f& p : f.points) cloud.push_back(p.x(), p.y(), p.z());
    const octomap::point3d origin(static_cast<float>(f.origin.x()), static_cast<float>(f.origin.y()),
                                  static_cast<float>(f.origin.z()));
    Stopwatch t;
    ours.insert_point_cloud(f.points, f.origin, f.max_range_m);
    c.ours_s.push_back(t.restart());
    theirs.insertPointCloud(cloud, origin, f.max_range_m, false, false);
    c.octomap_s.push_back(t.seconds());
    c.points.push_back(static_cast<double>(f.points.size()));
  }
  const auto cls = [](const octomap::OcTree& tree, const octomap::OcTreeKey& key) {
    const octomap::OcTreeNode* n = tree.search(key);
    return n == nullptr ? 0 : tree.isNodeOccupied(n) ? 2 : 1;
  };
  const auto check = [&](const octomap::OcTree& a, const octomap::OcTree& b) {
    for (auto it = a.begin_leafs(), end = a.end_leafs(); it != end; ++it) {
      ++c.compared;
      if (cls(a, it.getKey()) != cls(b, it.getKey())) ++c.mismatches;
    }
  };
  check(ours.octree(), theirs);
  check(theirs, ours.octree());
  return c;
}

}  // namespace

int main(int argc, char** argv) {
  std::string json_path;
  int scratch_every = 10;
  bool growth = true, verbose = false;
  execution::LiveScorerOptions live_options;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--json") && i + 1 < argc)
      json_path = argv[++i];
    else if (!std::strcmp(argv[i], "--scratch-every") && i + 1 < argc)
      scratch_every = std::max(1, std::atoi(argv[++i]));
    else if (!std::strcmp(argv[i], "--group") && i + 1 < argc)
      live_options.flip_group_voxels = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--no-growth"))
      growth = false;
    else if (!std::strcmp(argv[i], "--all-rays"))
      live_options.index_locations_only = false;
    else if (!std::strcmp(argv[i], "--verbose"))
      verbose = true;
    else {
      std::fprintf(
          stderr,
          "usage: bench_execution [--json OUT.json] [--scratch-every N] [--group VOXELS] [--all-rays] [--no-growth] "
          "[--verbose]\n");
      return 2;
    }
  }
  json out;
  out["machine"] = {{"threads", tbb::info::default_concurrency()}, {"load_average", bench::load_average()}};
  const fs::path tmp = fs::temp_directory_path() / ("qaview-bench-execution-" + std::to_string(::getpid()));
  fs::create_directories(tmp);
  const auto query = base::Query::ask("Is there food in the kitchen?");

  // 1. The whole run, as qaview-ask does it, recording the frames.
  const fs::path world1 = write_example(tmp / "x1", 1);
  std::vector<execution::DepthFrame> frames;
  {
    const Stopwatch whole;
    // What Session::simulated does, with a depth sensor in between that records the frames.
    session::SimulatedSources in;
    in.scene.world = world1;
    const auto files = session::resolve_truth(in);
    base::Scene scene = base::load_scene(in.scene, seeded(1).scene);
    auto truth = std::make_shared<const sim::TrueWorld>(sim::TrueWorld::load(files.truth, files.labels));
    auto sim_options = sim::SimulationOptions::from_manifest(scene.world->manifest);
    sim_options.seed = 1;
    sim::Simulation simulation(*scene.world, truth, {21.0, 5.5, 0.0}, sim_options);
    auto robot = simulation.robot();
    RecordingDepthSensor recorder(robot.depth);
    session::Session recording(std::move(scene), {robot.navigator, recorder, robot.camera, robot.clock});
    const double load_s = whole.seconds();
    const auto r = recording.ask(query);
    const double wall = whole.seconds();
    frames = recorder.frames;
    out["run"] = {{"question", query.question},
                  {"status", execution::to_string(r.status)},
                  {"sim_s", r.sim_time_s},
                  {"distance_m", r.distance_m},
                  {"frames", frames.size()},
                  {"load_s", load_s},
                  {"wall_s", wall},
                  {"sim_s_per_wall_s", r.sim_time_s / wall},
                  {"target_wall_s", 10.0},
                  {"met", wall <= 10.0}};
    std::printf(
        "run: %s in %.1f simulated s, %.1f m, %zu frames; wall %.2f s (load %.2f s), %.1f sim s per wall s; "
        "target <= 10 s: %s\n",
        execution::to_string(r.status).c_str(), r.sim_time_s, r.distance_m, frames.size(), wall, load_s,
        r.sim_time_s / wall, wall <= 10.0 ? "met" : "NOT met");
  }
  std::fflush(stdout);

  // 2. The recorded frames replayed: live integration against a from-scratch re-score.
  {
    base::SceneSources in;
    in.world = world1;
    const base::Scene scene = base::load_scene(in, seeded(1).scene);
    const Replay r = replay(scene, query, frames, scratch_every, live_options, verbose);
    const double live = bench::median(r.live_s), scratch = bench::median(r.scratch_s);
    out["per_frame"] = {{"frames", frames.size()},
                        {"viewpoints", r.viewpoints},
                        {"candidates", r.candidates},
                        {"voxels_flipped", r.flipped},
                        {"flip_group_voxels", live_options.flip_group_voxels},
                        {"index_locations_only", live_options.index_locations_only},
                        {"index_mb", 1e-6 * static_cast<double>(r.index_bytes)},
                        {"hit_records_mb", 1e-6 * static_cast<double>(r.reach_bytes)},
                        {"live", stats_ms(r.live_s)},
                        {"insert", stats_ms(r.insert_s)},
                        {"field", stats_ms(r.field_s)},
                        {"index_update", stats_ms(r.update_s)},
                        {"index_caster_update", stats_ms(r.caster_s)},
                        {"index_casting", stats_ms(r.cast_s)},
                        {"re_estimate", stats_ms(r.score_s)},
                        {"from_scratch", stats_ms(r.scratch_s)},
                        {"scratch_over_live", scratch / live},
                        {"best_mismatches", r.mismatches},
                        {"median_flipped_voxels", bench::median(r.flips)},
                        {"median_flipped_box_m3", bench::median(r.box_volume)},
                        {"median_viewpoints_recast", bench::median(r.recast)},
                        {"median_rays_cast", bench::median(r.rays)}};
    std::printf(
        "  median per frame: %.0f voxels flipped, their box %.1f m3, %.0f viewpoints and %.0f rays re-cast; "
        "index update = caster %.1f ms + casting %.1f ms; index %.0f MB + hit records %.0f MB\n",
        bench::median(r.flips), bench::median(r.box_volume), bench::median(r.recast), bench::median(r.rays),
        1e3 * bench::median(r.caster_s), 1e3 * bench::median(r.cast_s), 1e-6 * static_cast<double>(r.index_bytes),
        1e-6 * static_cast<double>(r.reach_bytes));
    std::printf(
        "per frame (%zu frames, %zu of %zu viewpoints cast): live median %.1f ms, p95 %.1f ms "
        "(insert %.1f, field %.1f, index %.1f, re-estimate %.1f ms medians); from scratch %.0f ms: %.1fx; "
        "targets <= 30 / 80 ms and >= 10x: %s; v* mismatches %zu\n",
        frames.size(), r.candidates, r.viewpoints, 1e3 * live, 1e3 * percentile(r.live_s, 0.95),
        1e3 * bench::median(r.insert_s), 1e3 * bench::median(r.field_s), 1e3 * bench::median(r.update_s),
        1e3 * bench::median(r.score_s), 1e3 * scratch, scratch / live,
        live <= 0.030 && percentile(r.live_s, 0.95) <= 0.080 && scratch / live >= 10 ? "met" : "NOT met", r.mismatches);
  }
  std::fflush(stdout);

  // 3. OctoMap's own insertPointCloud on the same frames, into a copy of the same prior.
  {
    base::SceneSources in;
    in.world = world1;
    const base::Scene scene = base::load_scene(in, seeded(1).scene);
    const InsertComparison c = compare_insert(scene.voxels.octree(), frames);
    const double ours = bench::median(c.ours_s), theirs = bench::median(c.octomap_s);
    out["insert_vs_octomap"] = {{"frames", frames.size()},
                                {"median_points", bench::median(c.points)},
                                {"voxel_map", stats_ms(c.ours_s)},
                                {"octomap_insertPointCloud", stats_ms(c.octomap_s)},
                                {"octomap_over_ours", theirs / ours},
                                {"leaves_compared", c.compared},
                                {"classification_mismatches", c.mismatches}};
    std::printf(
        "insert (median %.0f points per frame): VoxelMap::insert_point_cloud %.1f ms, OctoMap insertPointCloud "
        "%.1f ms: %.1fx; %zu leaves compared, %zu classified differently\n",
        bench::median(c.points), 1e3 * ours, 1e3 * theirs, theirs / ours, c.compared, c.mismatches);
  }
  std::fflush(stdout);

  // 4. The per-frame cost as the building grows (the same frames replayed in the first tile).
  if (growth)
    for (const int scale : {4, 16}) {
      const fs::path w = write_example(tmp / ("x" + std::to_string(scale)), scale);
      base::SceneSources in;
      in.world = w;
      const Stopwatch load;
      const base::Scene scene = base::load_scene(in, seeded(1).scene);
      const double load_s = load.seconds();
      const std::size_t n = std::min<std::size_t>(frames.size(), 40);
      const std::vector<execution::DepthFrame> some(frames.begin(), frames.begin() + static_cast<long>(n));
      const Replay r = replay(scene, query, some, static_cast<int>(n), live_options);
      const double live = bench::median(r.live_s), scratch = bench::median(r.scratch_s);
      out["growth"].push_back({{"scale", scale},
                               {"viewpoints", r.viewpoints},
                               {"candidates", r.candidates},
                               {"frames", n},
                               {"load_s", load_s},
                               {"live", stats_ms(r.live_s)},
                               {"index_update", stats_ms(r.update_s)},
                               {"from_scratch", stats_ms(r.scratch_s)},
                               {"scratch_over_live", scratch / live}});
      std::printf(
          "%dx building (%zu viewpoints, %zu cast; scene %.1f s): live median %.1f ms, p95 %.1f ms (index %.1f ms); "
          "from scratch %.0f ms: %.1fx\n",
          scale, r.viewpoints, r.candidates, load_s, 1e3 * live, 1e3 * percentile(r.live_s, 0.95),
          1e3 * bench::median(r.update_s), 1e3 * scratch, scratch / live);
      std::fflush(stdout);
    }
  if (!json_path.empty()) write_text_file(json_path, out.dump(1) + "\n");
  fs::remove_all(tmp);
  return 0;
}
