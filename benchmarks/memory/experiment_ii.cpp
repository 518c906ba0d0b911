// Experiment II in simulation (the paper's Sec. V-C, Fig. 6): the robot passes a location for no
// question at all, recording the images of the viewpoints it passes; then a past-tense question
// is answered from the memory alone. The paper's four cases: two passes along the central
// corridor beside the breakout area in opposite directions, then "Was the breakout area
// occupied?"; two passes along the north corridor by the conference room's door, then "Was the
// conference room occupied?". Each retrieved image is judged from the truth by the judge of
// Experiment I (qaview/experiment/judge.hpp: a true "yes" is decisive from 40 pixels of the true
// target), against the best visited viewpoint on the truth (the best answer the memory held) and
// the viewpoint the robot would drive to now.
//
// Run: <build>/benchmarks/memory/experiment_ii [--out DIR] [--seed N]
// Writes DIR/world/ (the example building of the seed with a person forced into both rooms),
// DIR/case<k>.png (Fig. 6), DIR/case<k>_answer.png, DIR/results.json and prints the table
// (benchmarks/memory/README.md holds it).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>

#include <octomap/OcTree.h>
#include <nlohmann/json.hpp>

#include "building_generator.hpp"
#include "qaview/base/scene_field.hpp"
#include "qaview/core/atomic_file.hpp"
#include "qaview/core/stopwatch.hpp"
#include "qaview/experiment/judge.hpp"
#include "qaview/memory/patrol.hpp"
#include "qaview/memory/recall.hpp"
#include "qaview/render/image.hpp"
#include "qaview/sim/simulation.hpp"
#include "qaview/world/knowledge_base.hpp"
#include "simulated_world.hpp"

using namespace qaview;
using json = nlohmann::json;
namespace fs = std::filesystem;

namespace {

/// One case: a pass along a corridor's centre line from `from` to `to` (the robot starts at
/// `from` facing `to`), then `question` about `location`.
struct Case {
  std::string name, location, question;
  Eigen::Vector2d from, to;
};

std::vector<Case> paper_cases() {
  // The central corridor (x 18 .. 20.2) beside the breakout area (x 12.5 .. 18, y 6.6 .. 17.4), and
  // the north corridor (y 17.4 .. 19.6) past the conference room's door (x 5.6 .. 6.6).
  const Eigen::Vector2d south(19.1, 5.5), north(19.1, 18.5), west(1.5, 18.5), east(11.5, 18.5);
  return {
      {"breakout area, northbound", "breakout_area", "Was the breakout area occupied?", south, north},
      {"breakout area, southbound", "breakout_area", "Was the breakout area occupied?", north, south},
      {"conference room, eastbound", "conference_room", "Was the conference room occupied?", west, east},
      {"conference room, westbound", "conference_room", "Was the conference room occupied?", east, west},
  };
}

/// The example building of `seed` with a visitor at the breakout area's seat and one at the
/// conference table (so that both questions have a true "yes"), written to `dir`.
void write_world(const fs::path& dir, std::uint64_t seed) {
  const fs::path data = QAVIEW_EXAMPLE_DATA_DIR;
  const auto tables = world::read_knowledge_base_csv(data / "people.csv", data / "locations.csv", data / "targets.csv");
  examples::BuildingOptions options;
  options.seed = seed;
  auto b = examples::generate_building(tables, options);
  const auto has = [&](const std::string& location) {
    for (const auto& p : b.truth.people_present)
      if (p.location == location && p.doorway.empty()) return true;
    return false;
  };
  if (!has("breakout_area")) b.truth.people_present.push_back({"", "breakout_area", {14.8, 12.8}, 1.7, ""});
  if (!has("conference_room")) b.truth.people_present.push_back({"", "conference_room", {3.5, 13.6}, 1.7, ""});
  examples::write_building(b, dir);
}

/// The label instances of the people truth.json puts in `location`.
std::vector<sim::InstanceId> true_people(const json& truth, const sim::TrueWorld& world, const std::string& location) {
  std::vector<sim::InstanceId> ids;
  for (const auto& p : truth.at("people_present"))
    if (p.at("location") == location)
      if (const auto id = world.labels().find_instance(p.at("instance").get<std::string>())) ids.push_back(*id);
  return ids;
}

json verdict_json(const experiment::Verdict& v) {
  return {{"target_pixels", v.target_pixels},
          {"decisive", v.decisive},
          {"prior_mass_shown", v.prior_mass_shown},
          {"true_mass_shown", v.true_mass_shown}};
}

json viewpoint_json(const visibility::ViewpointScore& v, const experiment::Verdict& verdict) {
  return {{"viewpoint_id", v.viewpoint_id},  {"x", v.x}, {"y", v.y}, {"theta", v.theta}, {"score", v.score},
          {"verdict", verdict_json(verdict)}};
}

/// "412 px, decisive" for the table.
std::string cell(const experiment::Verdict& v) {
  return std::to_string(v.target_pixels) + " px" + (v.decisive ? ", decisive" : "");
}

}  // namespace

int main(int argc, char** argv) {
  fs::path out = "experiment-ii";
  std::uint64_t seed = 1;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--out") && i + 1 < argc)
      out = argv[++i];
    else if (!std::strcmp(argv[i], "--seed") && i + 1 < argc)
      seed = std::stoull(argv[++i]);
    else {
      std::cerr << "usage: experiment_ii [--out DIR] [--seed N]\n";
      return 2;
    }
  }
  try {
    const Stopwatch wall;
    fs::create_directories(out);
    write_world(out / "world", seed);
    bench::SimulatedWorld simulated = bench::load_simulated_world(out / "world", seed);
    base::Scene& scene = simulated.scene;
    const auto& truth = simulated.truth;
    const json& truth_json = simulated.truth_json;
    const sim::SimulationOptions& sim_options = simulated.sim_options;

    json results = json::array();
    std::printf(
        "| case | visited viewpoints | retrieved viewpoint (score) | its image, judged | best visited viewpoint on the "
        "truth | would drive to now (score, judged) |\n|---|---|---|---|---|---|\n");
    int k = 0;
    for (const Case& c : paper_cases()) {
      ++k;
      const fs::path mem_path = out / ("case" + std::to_string(k) + ".sqlite");
      // A fresh memory: its database, WAL, lock, M3D and images from an earlier run go.
      for (const char* suffix : {"", "-wal", "-shm", ".lock", ".m3d.bt", ".new"})
        fs::remove(mem_path.string() + suffix);
      fs::remove_all(memory::images_dir_of(mem_path));
      const auto goals = memory::route_goals({c.from, c.to});
      sim::Simulation sim(*scene.world, truth, goals.front(), sim_options);
      memory::PatrolResult patrol;
      {
        auto writer = memory::ImageMemory::open_writer(mem_path, memory::map_identity(scene));
        memory::RecorderOptions ro;
        ro.source = "patrol";
        memory::Recorder recorder(writer, scene.topomap.viewpoints(), sim.camera(), ro);
        world::VoxelMap voxels(std::make_unique<octomap::OcTree>(scene.voxels.octree()));
        patrol = memory::patrol(sim.robot(), goals, recorder, &voxels);
        writer.save_m3d(voxels);
      }
      // Recall on the M3D the pass left (as qaview-recall loads it from beside the memory).
      const auto mem = memory::ImageMemory::open_reader(mem_path, memory::map_identity(scene).hash);
      world::VoxelMap prior = std::move(scene.voxels);
      scene.voxels = world::VoxelMap::load(mem.m3d_path());
      const memory::RecallResult r = memory::recall(scene, mem, base::Query::ask(c.question));
      const render::Image figure =
          r.visited.empty() ? render::Image() : memory::recall_figure(scene, r, memory::recorded_path(mem));
      scene.voxels = std::move(prior);

      // Judge every visited viewpoint's image (re-rendered with its labels at the pose it was
      // taken from: the simulated camera is deterministic), the retrieved one and would-go's,
      // with the judge of Experiment I against a true "yes" (a person in the location).
      const auto targets = true_people(truth_json, *truth, c.location);
      const world::Descriptor judged{c.location, "person"};
      const auto prior_field = base::scene_field(scene, scene.voxels, judged);
      const auto true_field = base::scene_field(scene, truth->voxels(), judged);
      const auto verdict = [&](const execution::Pose2D& pose) {
        return experiment::judge(sim.rgb_camera().render(pose), !targets.empty(), targets, prior_field, true_field,
                                 truth->resolution());
      };
      json row{{"case", c.name},
               {"question", c.question},
               {"status", memory::to_string(r.status)},
               {"visited", r.visited.size()},
               {"path_m", patrol.distance_m},
               {"truth", targets.empty() ? "no" : "yes"}};
      experiment::Verdict chosen, best_truth;
      int best_truth_id = -1;
      bool same_image = false;
      for (const auto& o : r.visited) {
        const experiment::Verdict v = verdict(o.pose);
        if (best_truth_id < 0 || v.target_pixels > best_truth.target_pixels ||
            (v.target_pixels == best_truth.target_pixels && v.true_mass_shown > best_truth.true_mass_shown)) {
          best_truth = v;
          best_truth_id = o.viewpoint_id;
        }
        if (r.observation && o.id == r.observation->id) {
          chosen = v;
          same_image = r.image && sim.rgb_camera().render(o.pose).camera.image.pixels() == r.image->pixels();
        }
      }
      experiment::Verdict would_go;
      if (r.would_go) would_go = verdict({r.would_go->x, r.would_go->y, r.would_go->theta});
      if (r.best) row["retrieved"] = viewpoint_json(*r.best, chosen);
      row["retrieved_image_matches_render"] = same_image;
      row["best_visited_on_truth"] = {{"viewpoint_id", best_truth_id}, {"verdict", verdict_json(best_truth)}};
      if (r.would_go) row["would_go"] = viewpoint_json(*r.would_go, would_go);
      row["time"] = r.observation ? json(memory::iso8601(r.observation->time)) : json(nullptr);
      row["recall_s"] = r.timing.total_s;
      results.push_back(row);
      if (figure.width() > 0) render::write_png(out / ("case" + std::to_string(k) + ".png"), figure);
      if (r.image) render::write_png(out / ("case" + std::to_string(k) + "_answer.png"), *r.image);
      std::printf("| %d. %s | %zu | ", k, c.name.c_str(), r.visited.size());
      if (r.best)
        std::printf("%d (%.3g) | %s | ", r.best->viewpoint_id, r.best->score, cell(chosen).c_str());
      else
        std::printf("none: %s | - | ", memory::to_string(r.status).c_str());
      std::printf("%d (%s) | ", best_truth_id, cell(best_truth).c_str());
      if (r.would_go)
        std::printf("%d (%.3g, %s) |\n", r.would_go->viewpoint_id, r.would_go->score, cell(would_go).c_str());
      else
        std::printf("- |\n");
      std::fflush(stdout);
    }
    json report{{"seed", seed}, {"cases", results}, {"wall_s", wall.seconds()}};
    write_text_file(out / "results.json", report.dump(2) + "\n");
    std::printf("\n%s written in %.1f s\n", (out / "results.json").string().c_str(), wall.seconds());
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "experiment_ii: " << e.what() << "\n";
    return 1;
  }
}
