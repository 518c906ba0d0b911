// Simulator benchmark on the example building (seed 1) and its labelled ground truth: a depth
// frame (160 × 120, and a real RGB-D camera's 640 × 480 with and without labels), a colour image
// with labels (640 × 480), a path plan across the floor, and simulated seconds per wall second of
// a robot driving across the floor with its cameras running. Each against a baseline in the same
// run (OctoMap castRay for the frames, Dijkstra for A*, the castRay depth camera for the drive),
// with the ratios; JSON with --json.
//
//   bench_sim [--repeats N] [--json OUT.json]
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <numbers>
#include <string>
#include <vector>

#include <tbb/global_control.h>
#include <tbb/info.h>
#include <nlohmann/json.hpp>

#include "bench_support.hpp"
#include "building_generator.hpp"
#include "qaview/core/atomic_file.hpp"
#include "qaview/core/stopwatch.hpp"
#include "qaview/sim/depth_camera.hpp"
#include "qaview/sim/grid_planner.hpp"
#include "qaview/sim/rgb_camera.hpp"
#include "qaview/sim/simulation.hpp"

using nlohmann::json;
using namespace qaview;
using bench::median;
using execution::Pose2D;

namespace {

constexpr double kPi = std::numbers::pi;

/// Poses in the public space: corridors, the breakout area, facing rooms, doors and windows.
const std::vector<Pose2D> kPoses = {{2.0, 5.5, kPi / 2},   {8.2, 5.6, -1.86},      {12.0, 5.5, 0.0},
                                    {19.1, 8.0, kPi / 2},  {19.1, 12.0, kPi},      {15.0, 12.0, -1.0},
                                    {23.0, 5.5, -kPi / 2}, {30.0, 5.5, kPi},       {35.0, 18.5, 0.0},
                                    {8.0, 18.5, kPi / 2},  {19.1, 16.0, -kPi / 2}, {28.0, 18.5, -2.5}};

/// Wall time (median and best of the repeats) and process CPU time (all threads, median): on a
/// shared machine the wall time depends on the load, the CPU time much less.
struct Timing {
  double median_ms = 0, min_ms = 0, cpu_ms = 0;
};

template <class F>
Timing time_it(int repeats, F&& f) {
  std::vector<double> ms, cpu;
  for (int r = 0; r < repeats; ++r) {
    const Stopwatch wall;
    const double c0 = bench::cpu_now();
    f();
    ms.push_back(1e3 * wall.seconds());
    cpu.push_back(1e3 * (bench::cpu_now() - c0));
  }
  return {median(ms), *std::min_element(ms.begin(), ms.end()), median(cpu)};
}

/// A timing of `n` items per repeat, per item, as JSON.
json per(const Timing& t, std::size_t n) {
  const double k = 1.0 / static_cast<double>(n);
  return {{"median_ms", t.median_ms * k}, {"best_ms", t.min_ms * k}, {"cpu_ms", t.cpu_ms * k}};
}

/// "1.23 ms (best 1.10, CPU 2.05 ms)" per item.
std::string describe(const Timing& t, std::size_t n) {
  const double k = 1.0 / static_cast<double>(n);
  char buf[128];
  std::snprintf(buf, sizeof buf, "%.2f ms (best %.2f, CPU %.2f ms)", t.median_ms * k, t.min_ms * k, t.cpu_ms * k);
  return buf;
}

/// Drives from one end of the floor to the other (and back to the middle) with the depth camera
/// at its rate and, when `rgb_hz` > 0, colour images at that rate; returns simulated / wall seconds.
json drive(const examples::Building& b, std::shared_ptr<const sim::TrueWorld> truth, double rgb_hz) {
  sim::Simulation s(b.map, b.semantics, std::move(truth), {1.0, 5.5, 0.0});
  auto robot = s.robot();
  const Stopwatch timer;
  std::size_t frames = 0, images = 0, points = 0;
  double next_image = 0;
  for (const Pose2D goal : {Pose2D{39.0, 18.5, 0.0}, Pose2D{19.1, 12.0, kPi}}) {
    robot.navigator.send_goal(goal);
    while (robot.navigator.state().status == execution::NavigationStatus::Active && robot.clock.now() < 600) {
      robot.clock.sleep_until(robot.clock.now() + 0.1);
      while (auto f = robot.depth.poll()) ++frames, points += f->points.size();
      if (rgb_hz > 0 && robot.clock.now() >= next_image) {
        (void)robot.camera.capture();
        ++images;
        next_image += 1.0 / rgb_hz;
      }
    }
  }
  const double wall = timer.seconds(), simulated = robot.clock.now();
  return {{"status", execution::to_string(robot.navigator.state().status)},
          {"sim_s", simulated},
          {"wall_s", wall},
          {"sim_s_per_wall_s", simulated / wall},
          {"distance_m", s.navigator().stats().distance_m},
          {"replans", s.navigator().stats().replans},
          {"depth_frames", frames},
          {"depth_points", points},
          {"rgb_images", images}};
}

}  // namespace

int main(int argc, char** argv) {
  int repeats = 5;
  std::string json_path;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--repeats") && i + 1 < argc)
      repeats = std::max(1, std::atoi(argv[++i]));
    else if (!std::strcmp(argv[i], "--json") && i + 1 < argc)
      json_path = argv[++i];
    else {
      std::fprintf(stderr, "usage: bench_sim [--repeats N] [--json OUT.json]\n");
      return 2;
    }
  }
  json out;
  out["machine"] = {{"threads", tbb::info::default_concurrency()}, {"load_average", bench::load_average()}};

  // The example building and its truth, with both casters.
  Stopwatch stage;
  const std::filesystem::path data = QAVIEW_EXAMPLE_DATA_DIR;
  const auto tables = world::read_knowledge_base_csv(data / "people.csv", data / "locations.csv", data / "targets.csv");
  const auto building = examples::generate_building(tables);
  world::PriorOptions prior;
  prior.seed = 1;
  auto labelled = examples::build_labelled_truth(building, prior);
  const double truth_s = stage.restart();
  std::ostringstream bytes;
  labelled.voxels.octree().writeBinaryConst(bytes);
  const std::size_t voxels = labelled.voxels.occupied_count();
  stage.restart();
  auto embree = std::make_shared<const sim::TrueWorld>(std::move(labelled.voxels), labelled.labels);
  const double embree_s = stage.seconds();
  auto castray = std::make_shared<const sim::TrueWorld>(world::VoxelMap::parse(bytes.str()), labelled.labels,
                                                        visibility::RayCasterBackend::Octomap);
  out["truth"] = {{"occupied_voxels", voxels},
                  {"instances", labelled.labels.instances().size() - 1},
                  {"build_truth_and_labels_s", truth_s},
                  {"embree_scene_s", embree_s}};
  std::printf("truth: %zu voxels, %zu instances (built in %.2f s), Embree scene %.2f s; %d threads, load %.2f\n",
              voxels, labelled.labels.instances().size() - 1, truth_s, embree_s, tbb::info::default_concurrency(),
              bench::load_average());

  // 1. Depth frames: Embree against castRay, and the same depths.
  {
    const sim::DepthCamera fast(*embree), slow(*castray);
    std::size_t differ = 0, pixels = 0;
    for (const auto& p : kPoses) {
      const auto a = fast.render(p, 0, std::nullopt), b = slow.render(p, 0, std::nullopt);
      for (std::size_t i = 0; i < a.depth_m.size(); ++i) differ += std::abs(a.depth_m[i] - b.depth_m[i]) > 1e-4f;
      pixels += a.depth_m.size();
    }
    const Timing te = time_it(repeats, [&] {
      for (std::size_t i = 0; i < kPoses.size(); ++i) (void)fast.render(kPoses[i], 0, i);
    });
    const Timing tc = time_it(std::max(1, repeats / 2), [&] {
      for (std::size_t i = 0; i < kPoses.size(); ++i) (void)slow.render(kPoses[i], 0, i);
    });
    const double e = te.median_ms / kPoses.size(), c = tc.median_ms / kPoses.size();
    out["depth_frame"] = {{"width", 160},
                          {"height", 120},
                          {"embree", per(te, kPoses.size())},
                          {"castray", per(tc, kPoses.size())},
                          {"ratio", c / e},
                          {"target_ms", 5.0},
                          {"met", e <= 5.0},
                          {"pixels_compared", pixels},
                          {"pixels_differing", differ}};
    std::printf("depth frame 160 x 120: %s (castRay %.2f ms, %.0fx); %zu of %zu pixels differ; target <= 5 ms: %s\n",
                describe(te, kPoses.size()).c_str(), c, c / e, differ, pixels, e <= 5.0 ? "met" : "NOT met");
  }

  // 1b. Depth frames at a real RGB-D camera's 640 × 480: render + to_frame (the frame the
  // simulated robot queues), all threads and one thread, against castRay on a few poses (its
  // noise-free depths compared pixel by pixel).
  {
    sim::DepthCameraOptions full;
    full.width = 640;
    full.height = 480;
    const sim::DepthCamera fast(*embree, full), slow(*castray, full);
    const std::size_t few = 3;
    std::size_t differ = 0, pixels = 0, points = 0;
    const Timing tc = time_it(1, [&] {
      for (std::size_t i = 0; i < few; ++i) (void)slow.to_frame(slow.render(kPoses[i], 0, i));
    });
    for (std::size_t i = 0; i < few; ++i) {
      const auto a = fast.render(kPoses[i], 0, std::nullopt), b = slow.render(kPoses[i], 0, std::nullopt);
      for (std::size_t k = 0; k < a.depth_m.size(); ++k) differ += a.depth_m[k] != b.depth_m[k];
      pixels += a.depth_m.size();
    }
    const Timing te = time_it(repeats, [&] {
      for (std::size_t i = 0; i < kPoses.size(); ++i)
        points += fast.to_frame(fast.render(kPoses[i], 0, i)).points.size();
    });
    Timing one;
    {
      tbb::global_control single(tbb::global_control::max_allowed_parallelism, 1);
      one = time_it(std::max(1, repeats / 2), [&] {
        for (std::size_t i = 0; i < kPoses.size(); ++i) (void)fast.to_frame(fast.render(kPoses[i], 0, i));
      });
    }
    const Timing tl = time_it(repeats, [&] {
      for (std::size_t i = 0; i < kPoses.size(); ++i) {
        sim::LabelImage labels;
        (void)fast.to_frame(fast.render(kPoses[i], 0, i, &labels));
      }
    });
    const double e = te.median_ms / kPoses.size(), c = tc.median_ms / few, l = tl.median_ms / kPoses.size();
    out["depth_frame_full"] = {{"width", 640},
                               {"height", 480},
                               {"what", "DepthCamera::render + to_frame, noisy"},
                               {"embree", per(te, kPoses.size())},
                               {"embree_one_thread", per(one, kPoses.size())},
                               {"embree_with_labels", per(tl, kPoses.size())},
                               {"castray_ms", c},
                               {"castray_poses", few},
                               {"ratio", c / e},
                               {"mean_points", points / (kPoses.size() * static_cast<std::size_t>(repeats))},
                               {"target_ms", 10.0},
                               {"met", l <= 10.0},
                               {"pixels_compared", pixels},
                               {"pixels_differing", differ}};
    std::printf(
        "depth frame 640 x 480 (render + to_frame): %s (one thread: %s; with labels: %s; castRay %.0f ms, %.0fx); "
        "%zu of %zu pixels differ; depth + labels target <= 10 ms: %s\n",
        describe(te, kPoses.size()).c_str(), describe(one, kPoses.size()).c_str(), describe(tl, kPoses.size()).c_str(),
        c, c / e, differ, pixels, l <= 10.0 ? "met" : "NOT met");
  }

  // 2. Colour images with labels: all threads, one thread, and castRay on a few poses.
  {
    const sim::RgbCamera fast(*embree), slow(*castray);
    const Timing all = time_it(repeats, [&] {
      for (const auto& p : kPoses) (void)fast.render(p);
    });
    Timing one;
    {
      tbb::global_control single(tbb::global_control::max_allowed_parallelism, 1);
      one = time_it(std::max(1, repeats / 2), [&] {
        for (const auto& p : kPoses) (void)fast.render(p);
      });
    }
    const std::size_t few = 3;
    std::size_t differ = 0;
    const Timing tc = time_it(1, [&] {
      for (std::size_t i = 0; i < few; ++i) {
        const auto a = slow.render(kPoses[i]), b = fast.render(kPoses[i]);
        for (std::size_t k = 0; k < a.labels.instance.size(); ++k)
          differ += a.labels.instance[k] != b.labels.instance[k];
      }
    });
    const double e = all.median_ms / kPoses.size();
    const double c = (tc.median_ms - e * few) / few;  // the loop also rendered the Embree images
    out["rgb_image"] = {{"width", 640},
                        {"height", 480},
                        {"embree", per(all, kPoses.size())},
                        {"embree_one_thread", per(one, kPoses.size())},
                        {"castray_ms", c},
                        {"ratio", c / e},
                        {"target_ms", 30.0},
                        {"met", e <= 30.0},
                        {"castray_poses", few},
                        {"label_pixels_differing", differ}};
    std::printf(
        "rgb image + labels 640 x 480: %s (one thread: %s; castRay %.0f ms, %.0fx); %zu label pixels "
        "differ; target <= 30 ms: %s\n",
        describe(all, kPoses.size()).c_str(), describe(one, kPoses.size()).c_str(), c, c / e, differ,
        e <= 30.0 ? "met" : "NOT met");
  }

  // 3. Path plans across the floor: A* against Dijkstra.
  {
    const std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>> pairs = {{{0.6, 5.5}, {39.4, 18.5}},
                                                                            {{39.4, 5.5}, {0.6, 18.5}},
                                                                            {{19.1, 0.6}, {19.1, 23.4}},
                                                                            {{0.6, 18.5}, {30.7, 2.6}}};
    sim::GridPlannerOptions dijkstra_options;
    dijkstra_options.heuristic_weight = 0;
    sim::GridPlanner astar(building.map, building.semantics),
        dijkstra(building.map, building.semantics, dijkstra_options);
    std::size_t ea = 0, ed = 0;
    double la = 0, ld = 0;
    for (const auto& [a, b] : pairs) {
      const auto pa = astar.plan(a, b), pd = dijkstra.plan(a, b);
      ea += pa.expanded, ed += pd.expanded, la += pa.length_m, ld += pd.length_m;
      if (!pa.ok() || !pd.ok()) std::printf("  plan failed: %s / %s\n", pa.reason.c_str(), pd.reason.c_str());
    }
    const Timing ta = time_it(repeats, [&] {
      for (const auto& [a, b] : pairs) (void)astar.plan(a, b);
    });
    const Timing td = time_it(repeats, [&] {
      for (const auto& [a, b] : pairs) (void)dijkstra.plan(a, b);
    });
    const double a = ta.median_ms / pairs.size(), d = td.median_ms / pairs.size();
    out["path_plan"] = {{"plans", pairs.size()},
                        {"astar", per(ta, pairs.size())},
                        {"dijkstra", per(td, pairs.size())},
                        {"ratio", d / a},
                        {"astar_expanded", ea / pairs.size()},
                        {"dijkstra_expanded", ed / pairs.size()},
                        {"mean_length_m", la / pairs.size()},
                        {"dijkstra_mean_length_m", ld / pairs.size()},
                        {"target_ms", 20.0},
                        {"met", a <= 20.0}};
    std::printf(
        "path plan across the floor (%zu plans, %.1f m mean): A* %s (%zu cells), Dijkstra %.2f ms (%zu cells), "
        "%.1fx; target <= 20 ms: %s\n",
        pairs.size(), la / pairs.size(), describe(ta, pairs.size()).c_str(), ea / pairs.size(), d, ed / pairs.size(),
        d / a, a <= 20.0 ? "met" : "NOT met");
  }

  // 4. Simulated seconds per wall second, driving across the floor.
  {
    const json with_rgb = drive(building, embree, 1.0);
    const json depth_only = drive(building, embree, 0.0);
    const json baseline = drive(building, castray, 0.0);
    out["drive"] = {{"depth_rate_hz", sim::SimulationOptions{}.depth_rate_hz},
                    {"rgb_rate_hz", 1.0},
                    {"embree_depth_and_rgb", with_rgb},
                    {"embree_depth_only", depth_only},
                    {"castray_depth_only", baseline},
                    {"ratio_depth_only",
                     depth_only["sim_s_per_wall_s"].get<double>() / baseline["sim_s_per_wall_s"].get<double>()}};
    std::printf(
        "drive across the floor (%.1f m, %.1f s simulated, %s): %.1f sim s / wall s with depth at 2 Hz and "
        "colour at 1 Hz; %.1f with depth only (castRay depth only: %.1f, %.1fx)\n",
        with_rgb["distance_m"].get<double>(), with_rgb["sim_s"].get<double>(),
        with_rgb["status"].get<std::string>().c_str(), with_rgb["sim_s_per_wall_s"].get<double>(),
        depth_only["sim_s_per_wall_s"].get<double>(), baseline["sim_s_per_wall_s"].get<double>(),
        out["drive"]["ratio_depth_only"].get<double>());
  }
  out["peak_rss_mb"] = bench::peak_rss_mb();
  if (!json_path.empty()) write_text_atomically(json_path, out.dump(1) + "\n");
  return 0;
}
