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
#include "full_rate.hpp"
#include "qaview/core/atomic_file.hpp"
#include "qaview/core/stopwatch.hpp"
#include "qaview/execution/live_scorer.hpp"
#include "qaview/pipeline/answer.hpp"
#include "qaview/session/session.hpp"
#include "replay.hpp"

using nlohmann::json;
using namespace qaview;
using namespace qaview::bench;

namespace {

namespace fs = std::filesystem;

bool parse_tracing(const char* s, world::RayTracing& out) {
  if (!std::strcmp(s, "exact"))
    out = world::RayTracing::Exact;
  else if (!std::strcmp(s, "per-end-voxel"))
    out = world::RayTracing::PerEndVoxel;
  else
    return false;
  return true;
}

/// WxH@HZ, e.g. 640x480@30.
bool parse_rate(const char* s, FullRateOptions& out) {
  FullRateOptions o = out;
  char tail = 0;
  if (std::sscanf(s, "%dx%d@%lf%c", &o.width, &o.height, &o.hz, &tail) != 3 || o.width < 1 || o.height < 1 ||
      !(o.hz > 0))
    return false;
  out = o;
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  std::string json_path;
  int scratch_every = 10;
  bool growth = true, verbose = false;
  bool full = true, only_full = false;
  FullRateOptions full_options;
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
    else if (!std::strcmp(argv[i], "--tracing") && i + 1 < argc && parse_tracing(argv[i + 1], live_options.ray_tracing))
      ++i;
    else if (!std::strcmp(argv[i], "--full-rate") && i + 1 < argc && parse_rate(argv[i + 1], full_options))
      ++i;
    else if (!std::strcmp(argv[i], "--no-full-rate"))
      full = false;
    else if (!std::strcmp(argv[i], "--only-full-rate"))
      only_full = true;
    else {
      std::fprintf(
          stderr,
          "usage: bench_execution [--json OUT.json] [--scratch-every N] [--group VOXELS] [--all-rays] [--no-growth] "
          "[--verbose] [--tracing exact|per-end-voxel] [--full-rate WxH@HZ] [--no-full-rate] [--only-full-rate]\n");
      return 2;
    }
  }
  json out;
  out["machine"] = {{"threads", tbb::info::default_concurrency()}, {"load_average", bench::load_average()}};
  const fs::path tmp = fs::temp_directory_path() / ("qaview-bench-execution-" + std::to_string(::getpid()));
  fs::create_directories(tmp);
  const auto query = base::Query::ask("Is there food in the kitchen?");

  const fs::path world1 = write_example(tmp / "x1", 1);
  if (!only_full) {
    // 1. The whole run, as qaview-ask does it, recording the frames.
    std::vector<execution::DepthFrame> frames;
    {
      const RecordedRun rec = record_run(world1, query, live_options);
      const execution::ExecutorResult& r = rec.result;
      const double load_s = rec.load_s, wall = rec.wall_s;
      frames = rec.frames;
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
          live <= 0.030 && percentile(r.live_s, 0.95) <= 0.080 && scratch / live >= 10 ? "met" : "NOT met",
          r.mismatches);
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
  }
  // 5. A real depth camera's resolution and rate.
  if (!growth) full_options.floor_frames = 0;
  if (full) out["full_rate"] = full_rate(world1, tmp, query, full_options, live_options);
  if (!json_path.empty()) write_text_file(json_path, out.dump(1) + "\n");
  fs::remove_all(tmp);
  return 0;
}
