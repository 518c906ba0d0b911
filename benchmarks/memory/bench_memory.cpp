// Memory benchmark (issue 12): what recording adds per captured frame, how fast a recall answers
// over a large memory, and the bytes a stored image takes. Each against a baseline in the same
// run: the bare PNG write of the same frame (render::write_png) for recording; for recall, the
// scorer on every viewpoint from scratch (what qaview-score / the would-go costs).
//
//   bench_memory [--frames N] [--scale K] [--history H] [--repeats R] [--json OUT.json]
//
// Recording: N colour frames (640 × 480) of the example building's truth along its corridors,
// each recorded into a fresh memory (default options: PNG level 1, fsync) and, for comparison,
// without fsync; medians. Recall: the example building at scale K (default 2: enough places for
// 10 000 viewpoints), every viewpoint visited with H images in all (default 100 000, spread over
// the last six days), then "Was the breakout area occupied?" answered by recall() (the visited
// viewpoints scored from scratch) and by a Recaller (the visibility index built once).
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include <tbb/info.h>
#include <nlohmann/json.hpp>

#include "bench_support.hpp"
#include "building_generator.hpp"
#include "qaview/base/scene_field.hpp"
#include "qaview/core/atomic_file.hpp"
#include "qaview/memory/recall.hpp"
#include "qaview/memory/recorder.hpp"
#include "qaview/sim/rgb_camera.hpp"
#include "qaview/world/knowledge_base.hpp"

using nlohmann::json;
using namespace qaview;
using bench::median;
namespace fs = std::filesystem;

namespace {

/// A scratch folder removed at exit.
struct Scratch {
  fs::path path = fs::temp_directory_path() / ("qaview-bench-memory-" + std::to_string(::getpid()));
  Scratch() { fs::create_directories(path); }
  ~Scratch() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

/// Poses along the example building's corridors, every metre, looking along and across them.
std::vector<execution::Pose2D> corridor_poses(std::size_t n) {
  const double pi = std::numbers::pi;
  std::vector<execution::Pose2D> out;
  for (std::size_t i = 0; out.size() < n; ++i) {
    const double t = static_cast<double>(i % 36);
    const double yaw = (i % 4) * pi / 2;
    switch ((i / 36) % 3) {
      case 0:
        out.push_back({1.5 + t, 5.5, yaw});
        break;
      case 1:
        out.push_back({1.5 + t, 18.5, yaw});
        break;
      default:
        out.push_back({19.1, 5.0 + 0.4 * t, yaw});
    }
  }
  return out;
}

world::KnowledgeBaseContents tables() {
  const fs::path data = QAVIEW_EXAMPLE_DATA_DIR;
  return world::read_knowledge_base_csv(data / "people.csv", data / "locations.csv", data / "targets.csv");
}

double ms(double s) {
  return 1e3 * s;
}

}  // namespace

int main(int argc, char** argv) {
  std::size_t frames = 200, history = 100000, visited_n = 10000;
  int scale = 2, repeats = 5;
  std::string json_out;
  for (int i = 1; i < argc; ++i) {
    const auto next = [&] { return i + 1 < argc ? argv[++i] : nullptr; };
    const char* a = argv[i];
    const char* v = nullptr;
    if (!std::strcmp(a, "--frames") && (v = next()))
      frames = std::stoul(v);
    else if (!std::strcmp(a, "--history") && (v = next()))
      history = std::stoul(v);
    else if (!std::strcmp(a, "--visited") && (v = next()))
      visited_n = std::stoul(v);
    else if (!std::strcmp(a, "--scale") && (v = next()))
      scale = std::stoi(v);
    else if (!std::strcmp(a, "--repeats") && (v = next()))
      repeats = std::stoi(v);
    else if (!std::strcmp(a, "--json") && (v = next()))
      json_out = v;
    else {
      std::fprintf(
          stderr,
          "usage: bench_memory [--frames N] [--scale K] [--visited V] [--history H] [--repeats R] [--json OUT.json]\n");
      return 2;
    }
  }
  try {
    Scratch scratch;
    json out;
    out["machine"] = {{"threads", tbb::info::default_concurrency()}, {"load_average_start", bench::load_average()}};

    // --- Recording: the cost per captured frame against the bare PNG write of it.
    const auto building = examples::generate_building(tables());
    auto labelled = examples::build_labelled_truth(building);
    const sim::TrueWorld truth(std::move(labelled.voxels), labelled.labels);
    const sim::RgbCamera camera(truth);
    std::vector<render::Image> images;
    std::vector<double> render_s;
    for (const auto& pose : corridor_poses(frames)) {
      const Stopwatch w;
      images.push_back(camera.render(pose).camera.image);
      render_s.push_back(w.seconds());
    }
    const memory::MapIdentity map{std::string(64, '0'), "bench"};
    std::vector<double> png_s, png_cpu, record_s, record_cpu, record_nosync_s;
    for (std::size_t i = 0; i < images.size(); ++i) {
      const Stopwatch w;
      const double c0 = bench::cpu_now();
      render::write_png(scratch.path / ("frame" + std::to_string(i) + ".png"), images[i]);
      png_cpu.push_back(bench::cpu_now() - c0);
      png_s.push_back(w.seconds());
    }
    memory::MemoryStats recorded;
    for (const bool sync : {true, false}) {
      memory::MemoryOptions mo;
      mo.sync_images = sync;
      const fs::path path = scratch.path / (sync ? "rec.sqlite" : "rec-nosync.sqlite");
      auto mem = memory::ImageMemory::open_writer(path, map, mo);
      const double t0 = memory::unix_now() - 3600;
      for (std::size_t i = 0; i < images.size(); ++i) {
        memory::Observation o;
        o.viewpoint_id = static_cast<int>(i);
        o.time = t0 + static_cast<double>(i);
        o.source = "bench";
        const Stopwatch w;
        const double c0 = bench::cpu_now();
        mem.record(o, images[i]);
        if (sync) record_cpu.push_back(bench::cpu_now() - c0);
        (sync ? record_s : record_nosync_s).push_back(w.seconds());
      }
      if (sync) recorded = mem.stats();
    }
    std::size_t png_bytes = 0;
    for (std::size_t i = 0; i < images.size(); ++i)
      png_bytes += fs::file_size(scratch.path / ("frame" + std::to_string(i) + ".png"));
    const double png_ms = ms(median(png_s)), rec_ms = ms(median(record_s)), nosync_ms = ms(median(record_nosync_s));
    const double png_cpu_ms = ms(median(png_cpu)), rec_cpu_ms = ms(median(record_cpu));
    out["recording"] = {{"frames", images.size()},
                        {"png_write_cpu_median_ms", png_cpu_ms},
                        {"record_cpu_median_ms", rec_cpu_ms},
                        {"render_median_ms", ms(median(render_s))},
                        {"png_write_median_ms", png_ms},
                        {"record_median_ms", rec_ms},
                        {"record_no_fsync_median_ms", nosync_ms},
                        {"record_over_png_write", rec_ms / png_ms},
                        {"bytes_per_image", static_cast<double>(recorded.image_bytes) / recorded.images},
                        {"png_write_bytes_per_image", static_cast<double>(png_bytes) / images.size()},
                        {"database_bytes_per_record", static_cast<double>(recorded.database_bytes) / recorded.records}};
    std::printf("recording, %zu frames of 640 x 480 (camera render %.1f ms median, not part of it):\n", images.size(),
                ms(median(render_s)));
    std::printf("  bare PNG write (render::write_png)  %7.2f ms median wall, %.2f ms CPU  (baseline)\n", png_ms,
                png_cpu_ms);
    std::printf(
        "  ImageMemory::record, fsync          %7.2f ms median wall, %.2f ms CPU  %.2f x the PNG write  (target <= 5 "
        "ms)\n",
        rec_ms, rec_cpu_ms, rec_ms / png_ms);
    std::printf("  ImageMemory::record, no fsync       %7.2f ms median  %.2f x\n", nosync_ms, nosync_ms / png_ms);
    std::printf("  %.0f bytes per stored image (PNG level 1; write_png: %.0f), %.0f database bytes per record\n",
                static_cast<double>(recorded.image_bytes) / recorded.images,
                static_cast<double>(png_bytes) / images.size(),
                static_cast<double>(recorded.database_bytes) / recorded.records);
    std::fflush(stdout);

    // --- Recall over a large memory.
    examples::BuildingOptions bo;
    bo.scale = scale;
    const auto big = examples::generate_building(tables(), bo);
    examples::write_building(big, scratch.path / "big");
    base::SceneSources in;
    in.world = scratch.path / "big" / "world.yaml";
    Stopwatch stage;
    const base::Scene scene = base::load_scene(in);
    const double load_s = stage.restart();
    const auto& viewpoints = scene.topomap.viewpoints();
    memory::MemoryOptions mo;
    mo.sync_images = false;  // filling only; recall does not write
    const fs::path big_mem = scratch.path / "big.sqlite";
    {
      auto mem = memory::ImageMemory::open_writer(big_mem, memory::map_identity(scene), mo);
      const double now = memory::unix_now();
      std::mt19937_64 rng(1);
      std::uniform_real_distribution<double> age(0, 6 * 86400.0);
      // One small picture per viewpoint (its history repeats it: the records differ, the files
      // are shared by content), so the folder stays small; recall reads one image.
      for (std::size_t k = 0; k < history; ++k) {
        const auto& v = viewpoints[k % std::min(visited_n, viewpoints.size())];
        render::Image img(32, 24, {static_cast<std::uint8_t>(v.id), static_cast<std::uint8_t>(v.id >> 8), 7});
        memory::Observation o = memory::observation_at(v, {v.x, v.y, v.theta});
        o.time = now - age(rng);
        o.source = "bench";
        mem.record(o, img);
      }
    }
    const double fill_s = stage.restart();
    const auto mem = memory::ImageMemory::open_reader(big_mem, memory::map_identity(scene).hash);
    const auto stats = mem.stats();
    std::printf(
        "recall: scale %d building, %zu viewpoints (loaded in %.1f s); memory of %zu records, %zu visited "
        "viewpoints, %zu image files (filled in %.1f s)\n",
        scale, viewpoints.size(), load_s, stats.records, stats.viewpoints, stats.images, fill_s);
    const auto query = base::Query::ask("Was the breakout area occupied?");
    std::vector<double> latest_s, oneshot_s, recaller_s, baseline_s;
    memory::RecallOptions ro;
    ro.would_go = false;  // one-shot: the visited viewpoints only
    std::size_t scored = 0;
    int best = -1;
    for (int r = 0; r < repeats; ++r) {
      Stopwatch w;
      scored = mem.latest().size();
      latest_s.push_back(w.restart());
      const auto a = memory::recall(scene, mem, query, ro);
      oneshot_s.push_back(w.restart());
      best = a.best ? a.best->viewpoint_id : -1;
      // Baseline: the scorer on every viewpoint from scratch (the work of qaview-score).
      const visibility::ViewpointScorer all(scene.voxels, viewpoints, scene.camera);
      for (const auto& d : a.descriptors) (void)all.score(base::scene_field(scene, scene.voxels, d.descriptor()));
      baseline_s.push_back(w.restart());
    }
    stage.restart();
    const memory::Recaller recaller(scene);
    const double index_s = stage.restart();
    int recaller_best = -1;
    std::vector<double> part_memory, part_score_all, part_image, recaller_cpu;
    double cold_ms = 0;
    for (int r = 0; r <= repeats; ++r) {  // the first is cold (the fields not yet computed)
      const Stopwatch w;
      const double c0 = bench::cpu_now();
      const auto b = recaller.recall(mem, query);  // would-go included
      if (r == 0) {
        cold_ms = ms(w.seconds());
        continue;
      }
      recaller_cpu.push_back(bench::cpu_now() - c0);
      recaller_s.push_back(w.seconds());
      recaller_best = b.best ? b.best->viewpoint_id : -1;
      part_memory.push_back(b.timing.memory_s);
      part_score_all.push_back(b.timing.would_go_s + b.timing.score_s);
      part_image.push_back(b.timing.image_s);
    }
    const double base_ms = ms(median(baseline_s));
    out["recall"] = {{"scale", scale},
                     {"viewpoints", viewpoints.size()},
                     {"visited", scored},
                     {"records", stats.records},
                     {"latest_query_median_ms", ms(median(latest_s))},
                     {"recall_one_shot_median_ms", ms(median(oneshot_s))},
                     {"recaller_index_build_s", index_s},
                     {"recaller_first_recall_ms", cold_ms},
                     {"recaller_recall_median_ms", ms(median(recaller_s))},
                     {"recaller_recall_cpu_median_ms", ms(median(recaller_cpu))},
                     {"recaller_parts_median_ms",
                      {{"memory_latest", ms(median(part_memory))},
                       {"fields_and_index_sums", ms(median(part_score_all))},
                       {"image", ms(median(part_image))}}},
                     {"database_bytes_per_record", static_cast<double>(stats.database_bytes) / stats.records},
                     {"baseline_score_all_from_scratch_median_ms", base_ms},
                     {"one_shot_over_baseline", ms(median(oneshot_s)) / base_ms},
                     {"recaller_over_baseline", ms(median(recaller_s)) / base_ms},
                     {"same_best", best == recaller_best},
                     {"best_viewpoint", best}};
    std::printf("  memory.latest() (%zu of %zu records)     %8.2f ms median\n", scored, stats.records,
                ms(median(latest_s)));
    std::printf("  baseline: scorer on all %zu viewpoints   %8.2f ms median\n", viewpoints.size(), base_ms);
    std::printf("  recall(), visited from scratch           %8.2f ms median  %.3f x the baseline\n",
                ms(median(oneshot_s)), ms(median(oneshot_s)) / base_ms);
    std::printf(
        "  Recaller (index built once in %.2f s)     %8.2f ms median  %.4f x the baseline  (target <= 50 ms), again\n",
        index_s, ms(median(recaller_s)), ms(median(recaller_s)) / base_ms);
    std::printf("    the first recall (its fields computed): %.2f ms\n", cold_ms);
    std::printf("    its parts: memory.latest() %.2f ms, fields and index sums %.2f ms, image %.2f ms; CPU %.2f ms\n",
                ms(median(part_memory)), ms(median(part_score_all)), ms(median(part_image)), ms(median(recaller_cpu)));
    std::printf("  best viewpoint %d (Recaller: %d); %.0f database bytes per record\n", best, recaller_best,
                static_cast<double>(stats.database_bytes) / stats.records);
    out["machine"]["load_average_end"] = bench::load_average();
    out["machine"]["peak_rss_mb"] = bench::peak_rss_mb();
    std::printf("load average %.2f, peak RSS %.0f MB\n", bench::load_average(), bench::peak_rss_mb());
    if (!json_out.empty()) write_text_file(json_out, out.dump(2) + "\n");
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_memory: %s\n", e.what());
    return 1;
  }
}
