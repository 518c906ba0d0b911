#include "full_rate.hpp"

#include <algorithm>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include <octomap/OcTree.h>

#include "bench_support.hpp"
#include "qaview/core/stopwatch.hpp"
#include "qaview/session/session.hpp"
#include "qaview/sim/simulation.hpp"
#include "replay.hpp"

namespace qaview::bench {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

/// The per-frame insert of ours (`tracing`) and OctoMap's (discretize off and on) on the same
/// frames, each into its own copy of `prior`.
struct InsertTimes {
  std::vector<double> ours_s, exact_s, octomap_s, discretize_s;
};

InsertTimes time_inserts(const octomap::OcTree& prior, const std::vector<execution::DepthFrame>& frames,
                         world::RayTracing tracing) {
  InsertTimes t;
  world::VoxelMap ours(std::make_unique<octomap::OcTree>(prior)), exact(std::make_unique<octomap::OcTree>(prior));
  octomap::OcTree theirs(prior), discretized(prior);
  for (const execution::DepthFrame& f : frames) {
    octomap::Pointcloud cloud;
    octomap::point3d origin;
    to_octomap(f, cloud, origin);
    Stopwatch s;
    ours.insert_point_cloud(f.points, f.origin, f.max_range_m, {}, tracing);
    t.ours_s.push_back(s.restart());
    exact.insert_point_cloud(f.points, f.origin, f.max_range_m, {}, world::RayTracing::Exact);
    t.exact_s.push_back(s.restart());
    theirs.insertPointCloud(cloud, origin, f.max_range_m, false, false);
    t.octomap_s.push_back(s.restart());
    discretized.insertPointCloud(cloud, origin, f.max_range_m, false, true);
    t.discretize_s.push_back(s.seconds());
  }
  return t;
}

std::string tracing_name(world::RayTracing t) {
  return t == world::RayTracing::Exact ? "exact" : "per_end_voxel";
}

}  // namespace

json full_rate(const fs::path& world1, const fs::path& tmp, const base::Query& query, const FullRateOptions& o,
               const execution::LiveScorerOptions& live) {
  json out = {{"width", o.width}, {"height", o.height}, {"hz", o.hz}, {"ray_tracing", tracing_name(live.ray_tracing)}};
  // The run, paced in real time: a loop too slow for the camera drops frames.
  const RecordedRun rec = record_run(world1, query, live, [&](sim::SimulationOptions& s) {
    s.depth.width = o.width;
    s.depth.height = o.height;
    s.depth_rate_hz = o.hz;
    s.real_time = true;
  });
  const execution::ExecutorTiming& timing = rec.result.timing;
  out["run"] = {{"status", execution::to_string(rec.result.status)},
                {"sim_s", rec.result.sim_time_s},
                {"wall_s", rec.wall_s - rec.load_s},
                {"frames_rendered", rec.frames_rendered},
                {"frames_polled", rec.frames.size()},
                {"frames_integrated", timing.frames},
                {"dropped_frames", timing.frames_dropped},
                {"max_frame_lag_s", timing.max_frame_lag_s}};
  out["dropped_frames"] = timing.frames_dropped;
  std::printf(
      "full rate %dx%d @ %.0f Hz, paced in real time: %s in %.1f simulated s (%.1f s wall); %zu frames rendered, "
      "%zu integrated, %zu dropped by the loop (target 0: %s), largest lag %.0f ms\n",
      o.width, o.height, o.hz, execution::to_string(rec.result.status).c_str(), rec.result.sim_time_s,
      rec.wall_s - rec.load_s, rec.frames_rendered, timing.frames, timing.frames_dropped,
      timing.frames_dropped == 0 ? "met" : "NOT met", 1e3 * timing.max_frame_lag_s);
  std::fflush(stdout);

  base::SceneSources in;
  in.world = world1;
  const base::Scene scene = base::load_scene(in, seeded(1).scene);
  // The frames replayed with the loop's options, and with the other ray tracing for comparison.
  const Replay r = replay(scene, query, rec.frames, 0, live);
  execution::LiveScorerOptions other = live;
  other.ray_tracing =
      live.ray_tracing == world::RayTracing::Exact ? world::RayTracing::PerEndVoxel : world::RayTracing::Exact;
  const Replay x = replay(scene, query, rec.frames, 0, other);
  std::size_t vstar_differ = 0;
  for (std::size_t i = 0; i < std::min(r.best.size(), x.best.size()); ++i) vstar_differ += r.best[i] != x.best[i];
  const TreeDifference diff = compare_trees(*r.m3d, *x.m3d);
  const double median = 1e3 * bench::median(r.live_s), p95 = 1e3 * percentile(r.live_s, 0.95);
  const bool met = median <= 33 && p95 <= 66;
  out["median_ms"] = median;
  out["p95_ms"] = p95;
  out["frames"] = rec.frames.size();
  out["live"] = stats_ms(r.live_s);
  out["integrate"] = stats_ms(r.insert_s);
  out["field"] = stats_ms(r.field_s);
  out["index_update"] = stats_ms(r.update_s);
  out["re_estimate"] = stats_ms(r.score_s);
  out["vstar_equal_from_scratch"] = r.final_equal_from_scratch;
  out["m3d_mb"] = 1e-6 * static_cast<double>(r.m3d_bytes);
  out["index_mb"] = 1e-6 * static_cast<double>(r.index_bytes + r.reach_bytes);
  out["other_tracing"] = {{"ray_tracing", tracing_name(other.ray_tracing)},
                          {"live", stats_ms(x.live_s)},
                          {"integrate", stats_ms(x.insert_s)},
                          {"frames_vstar_differs", vstar_differ},
                          {"final_vstar_equal", !r.best.empty() && !x.best.empty() && r.best.back() == x.best.back()},
                          {"leaves_compared", diff.compared},
                          {"leaves_classified_differently", diff.differ},
                          {"leaves_occupancy_differs", diff.occupancy_differ}};
  std::printf(
      "  per frame (%zu frames, %s): integrate %.1f / %.1f ms, index update %.1f / %.1f ms, re-estimate %.1f / %.1f "
      "ms, total %.1f / %.1f ms (median / p95); targets <= 33 / 66 ms: %s; final v* = from scratch: %s\n",
      rec.frames.size(), tracing_name(live.ray_tracing).c_str(), 1e3 * bench::median(r.insert_s),
      1e3 * percentile(r.insert_s, 0.95), 1e3 * bench::median(r.update_s), 1e3 * percentile(r.update_s, 0.95),
      1e3 * bench::median(r.score_s), 1e3 * percentile(r.score_s, 0.95), median, p95, met ? "met" : "NOT met",
      r.final_equal_from_scratch ? "yes" : "NO");
  std::printf(
      "  %s tracing instead: total %.1f / %.1f ms, integrate %.1f ms; v* differs on %zu of %zu frames; final M3D: "
      "%zu of %zu leaves classified differently, %zu of them in occupancy\n",
      tracing_name(other.ray_tracing).c_str(), 1e3 * bench::median(x.live_s), 1e3 * percentile(x.live_s, 0.95),
      1e3 * bench::median(x.insert_s), vstar_differ, r.best.size(), diff.differ, diff.compared, diff.occupancy_differ);
  std::fflush(stdout);

  // OctoMap's insert on evenly spaced frames (it is slow: not on every one).
  std::vector<execution::DepthFrame> some;
  const std::size_t every = std::max<std::size_t>(1, rec.frames.size() / std::max<std::size_t>(1, o.octomap_frames));
  for (std::size_t i = 0; i < rec.frames.size(); i += every) some.push_back(rec.frames[i]);
  const InsertTimes t = time_inserts(scene.voxels.octree(), some, live.ray_tracing);
  const double ours = 1e3 * bench::median(t.ours_s), octo = 1e3 * bench::median(t.octomap_s),
               disc = 1e3 * bench::median(t.discretize_s), exact = 1e3 * bench::median(t.exact_s);
  out["insert_frames"] = some.size();
  out["insert_ms"] = ours;
  out["exact_insert_ms"] = exact;
  out["octomap_insert_ms"] = octo;
  out["octomap_discretize_ms"] = disc;
  out["speedup_vs_octomap"] = octo / ours;
  out["speedup_vs_octomap_discretize"] = disc / ours;
  std::printf(
      "  insert (%zu frames): ours %.1f ms (%s), exact %.1f ms; OctoMap insertPointCloud %.1f ms (%.1fx), with "
      "discretize %.1f ms (%.1fx); target >= 10x: %s\n",
      some.size(), ours, tracing_name(live.ray_tracing).c_str(), exact, octo, octo / ours, disc, disc / ours,
      octo / ours >= 10 ? "met" : "NOT met");
  std::fflush(stdout);

  // The same frames in the larger floors (the first tile is the 1x floor).
  if (o.floor_frames > 0)
    for (const int scale : {4, 16}) {
      if (scale > o.floors_up_to) break;
      const fs::path w = write_example(tmp / ("full-x" + std::to_string(scale)), scale);
      base::SceneSources big;
      big.world = w;
      const base::Scene s = base::load_scene(big, seeded(1).scene);
      const std::size_t n = std::min(rec.frames.size(), o.floor_frames);
      const std::vector<execution::DepthFrame> first(rec.frames.begin(), rec.frames.begin() + static_cast<long>(n));
      const Replay g = replay(s, query, first, 0, live);
      const double mb = 1e-6 * static_cast<double>(g.m3d_bytes + g.index_bytes + g.reach_bytes);
      out["floors"].push_back({{"scale", scale},
                               {"viewpoints", g.viewpoints},
                               {"candidates", g.candidates},
                               {"frames", n},
                               {"live", stats_ms(g.live_s)},
                               {"integrate", stats_ms(g.insert_s)},
                               {"index_update", stats_ms(g.update_s)},
                               {"re_estimate", stats_ms(g.score_s)},
                               {"m3d_mb", 1e-6 * static_cast<double>(g.m3d_bytes)},
                               {"index_mb", 1e-6 * static_cast<double>(g.index_bytes + g.reach_bytes)},
                               {"vstar_equal_from_scratch", g.final_equal_from_scratch}});
      std::printf(
          "  %dx floor (%zu viewpoints, %zu cast), first %zu frames: total %.1f / %.1f ms (integrate %.1f, index "
          "%.1f, re-estimate %.1f ms medians); M3D + index %.0f MB%s; final v* = from scratch: %s\n",
          scale, g.viewpoints, g.candidates, n, 1e3 * bench::median(g.live_s), 1e3 * percentile(g.live_s, 0.95),
          1e3 * bench::median(g.insert_s), 1e3 * bench::median(g.update_s), 1e3 * bench::median(g.score_s), mb,
          scale == 16 ? (mb <= 1000 ? " (target <= 1 GB: met)" : " (target <= 1 GB: NOT met)") : "",
          g.final_equal_from_scratch ? "yes" : "NO");
      std::fflush(stdout);
    }
  return out;
}

}  // namespace qaview::bench
