// A simulated day beyond the paper (the image memory's issue): the robot runs errands through the
// example building's public space for no question at all, recording every viewpoint it passes;
// at each checkpoint, for every location with a person prior, is there a decisive past answer
// to "Was <location> occupied?" — does some stored image answer it (judged from the truth by
// the judge of Experiment I), and does a recall from the memory retrieve such an image?
//
// Run: <build>/benchmarks/memory/simulated_day [--out DIR] [--seed N] [--hours H] [--every MINUTES]
//      <build>/benchmarks/memory/simulated_day --replot DIR/results.json   (only redraws DIR/coverage.png)
// Writes DIR/world/ (the example building of the seed), DIR/day.sqlite (the memory),
// DIR/results.json, DIR/coverage.png (the fractions over patrol time) and prints the table
// (benchmarks/memory/README.md holds it).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <random>
#include <string>

#include <octomap/OcTree.h>
#include <nlohmann/json.hpp>

#include "building_generator.hpp"
#include "qaview/base/scene_field.hpp"
#include "qaview/core/atomic_file.hpp"
#include "qaview/core/error.hpp"
#include "qaview/core/stopwatch.hpp"
#include "qaview/experiment/judge.hpp"
#include "qaview/memory/patrol.hpp"
#include "qaview/memory/recall.hpp"
#include "qaview/render/map_render.hpp"
#include "qaview/session/session.hpp"
#include "qaview/sim/simulation.hpp"
#include "qaview/world/knowledge_base.hpp"
#include "qaview/world/rasterize.hpp"
#include "simulated_world.hpp"

using namespace qaview;
using json = nlohmann::json;
namespace fs = std::filesystem;

namespace {

/// A location asked about: its person prior and truth, judged as in Experiment I.
struct Asked {
  std::string id;
  world::BoundingBox box;
  std::vector<sim::InstanceId> targets;  // the true people in it (empty: the truth is "no")
  world::InformationField prior_field, true_field;
  double first_decisive_min = -1;   // when a stored image first answered it
  double first_retrieved_min = -1;  // when a recall first retrieved a decisive image
  bool open = false;                // open to view from public space: accessible, a door open or blinds up
};

/// One checkpoint of the day.
struct Checkpoint {
  double minutes = 0, distance_m = 0;
  std::size_t visited = 0, records = 0;
  int answerable = 0, retrieved = 0;
};

/// Horizontal distance from p to a box (0 inside).
double distance_to(const world::BoundingBox& b, double x, double y) {
  return std::hypot(std::max({b.min.x() - x, 0.0, x - b.max.x()}), std::max({b.min.y() - y, 0.0, y - b.max.y()}));
}

/// A line of `thickness` pixels from (x0, y0) to (x1, y1).
void line(render::Image& img, int x0, int y0, int x1, int y1, render::Rgb c, int thickness = 2) {
  const int n = std::max({std::abs(x1 - x0), std::abs(y1 - y0), 1});
  for (int i = 0; i <= n; ++i) {
    const int x = x0 + (x1 - x0) * i / n, y = y0 + (y1 - y0) * i / n;
    for (int dy = 0; dy < thickness; ++dy)
      for (int dx = 0; dx < thickness; ++dx)
        if (x + dx >= 0 && x + dx < img.width() && y + dy >= 0 && y + dy < img.height()) img.set(x + dx, y + dy, c);
  }
}

/// The fractions over patrol time: a decisive stored image exists (green), a recall retrieves
/// one (blue), as steps from checkpoint to checkpoint; dashed grey, the locations open to view
/// from where the robot may go.
render::Image coverage_figure(const std::vector<Checkpoint>& points, int locations, int open, double hours) {
  const int left = 60, right = 20, top = 50, bottom = 50, w = 640, h = 300;
  render::Image img(left + w + right, top + h + bottom + 10, {255, 255, 255});
  const render::Rgb black{0, 0, 0}, grid{210, 210, 210}, green{40, 160, 60}, blue{40, 90, 200};
  const double span_min = std::max(1.0, hours * 60);
  const auto px = [&](double minutes) { return left + static_cast<int>(std::lround(w * minutes / span_min)); };
  const auto py = [&](double fraction) { return top + h - static_cast<int>(std::lround(h * fraction)); };
  for (int p = 0; p <= 100; p += 25) {
    for (int x = left; x <= left + w; x += 3) img.set(x, py(p / 100.0), grid);
    render::draw_text(img, 8, py(p / 100.0) - 5, std::to_string(p), black, 2);
  }
  const int step = span_min > 240 ? 60 : span_min > 60 ? 30 : 10;
  for (int m = 0; m <= span_min + 1e-9; m += step) {
    line(img, px(m), top + h, px(m), top + h + 5, black, 1);
    render::draw_text(img, px(m) - 6, top + h + 10, std::to_string(m), black, 2);
  }
  render::draw_text(img, left + w / 2 - 110, top + h + 30, "PATROL TIME IN SIMULATED MINUTES", black, 2);
  render::draw_text(img, 8, 8, "PERCENT OF THE LOCATIONS", black, 2);
  line(img, left, top + h, left + w, top + h, black, 1);
  line(img, left, top, left, top + h, black, 1);
  // `dy` pixels lower, so that equal steps of the two lines both show.
  const auto steps = [&](auto value, render::Rgb c, int dy) {
    double x0 = 0, y0 = 0;
    for (const Checkpoint& p : points) {
      const double y = locations > 0 ? static_cast<double>(value(p)) / locations : 0;
      line(img, px(x0), py(y0) + dy, px(p.minutes), py(y0) + dy, c);
      line(img, px(p.minutes), py(y0) + dy, px(p.minutes), py(y) + dy, c);
      x0 = p.minutes;
      y0 = y;
    }
  };
  const double open_y = locations > 0 ? static_cast<double>(open) / locations : 0;
  for (int x = left; x < left + w; x += 12) line(img, x, py(open_y), x + 6, py(open_y), {120, 120, 120});
  steps([](const Checkpoint& p) { return p.answerable; }, green, -2);
  steps([](const Checkpoint& p) { return p.retrieved; }, blue, 2);
  int lx = left + 10;
  for (const auto& [text, colour] : {std::pair<const char*, render::Rgb>{"A STORED IMAGE ANSWERS IT", green},
                                     {"THE RECALL RETRIEVES ONE", blue},
                                     {"OPEN TO VIEW", {120, 120, 120}}}) {
    render::draw_text(img, lx, h + top + bottom - 2, text, colour, 2);
    lx += render::text_width(text, 2) + 30;
  }
  return img;
}

}  // namespace

int main(int argc, char** argv) {
  fs::path out = "simulated-day";
  std::uint64_t seed = 1;
  double hours = 1.0, every_min = 10;
  fs::path replot;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--out") && i + 1 < argc)
      out = argv[++i];
    else if (!std::strcmp(argv[i], "--seed") && i + 1 < argc)
      seed = std::stoull(argv[++i]);
    else if (!std::strcmp(argv[i], "--hours") && i + 1 < argc)
      hours = std::stod(argv[++i]);
    else if (!std::strcmp(argv[i], "--every") && i + 1 < argc)
      every_min = std::stod(argv[++i]);
    else if (!std::strcmp(argv[i], "--replot") && i + 1 < argc)
      replot = argv[++i];
    else {
      std::cerr
          << "usage: simulated_day [--out DIR] [--seed N] [--hours H] [--every MINUTES] | --replot RESULTS.json\n";
      return 2;
    }
  }
  if (!(hours > 0 && hours <= 24 && every_min > 0)) {
    std::cerr << "simulated_day: --hours must be in (0, 24] and --every > 0\n";
    return 2;
  }
  try {
    if (!replot.empty()) {
      const json r = json::parse(std::ifstream(replot));
      std::vector<Checkpoint> points;
      for (const auto& c : r.at("checkpoints")) {
        Checkpoint p;
        p.minutes = c.at("minutes");
        p.answerable = c.at("answerable");
        p.retrieved = c.at("retrieved");
        points.push_back(p);
      }
      const fs::path png = replot.parent_path() / "coverage.png";
      render::write_png(png, coverage_figure(points, r.at("locations"), r.at("open_to_view"), r.at("hours")));
      std::printf("%s redrawn\n", png.string().c_str());
      return 0;
    }
    const Stopwatch wall;
    fs::create_directories(out);
    {
      const fs::path data = QAVIEW_EXAMPLE_DATA_DIR;
      examples::BuildingOptions options;
      options.seed = seed;
      examples::write_building(
          examples::generate_building(
              world::read_knowledge_base_csv(data / "people.csv", data / "locations.csv", data / "targets.csv"),
              options),
          out / "world");
    }
    bench::SimulatedWorld simulated = bench::load_simulated_world(out / "world", seed);
    base::Scene& scene = simulated.scene;
    const auto& truth = simulated.truth;
    const json& truth_json = simulated.truth_json;
    const sim::SimulationOptions& sim_options = simulated.sim_options;
    const double range = scene.camera.max_range_m;

    // The locations asked about: every one with a person prior.
    std::vector<Asked> asked;
    for (const auto& l : scene.world->semantics.locations) {
      const world::Descriptor z{l.id, "person"};
      Asked a;
      a.id = l.id;
      a.box = world::bounding_box(l.area);
      try {
        a.prior_field = base::scene_field(scene, scene.voxels, z);
      } catch (const InvalidArgument&) {
        continue;  // no person prior here
      }
      if (a.prior_field.voxels.empty()) continue;
      a.true_field = base::scene_field(scene, truth->voxels(), z);
      a.open = l.accessible;
      for (const auto& d : truth_json.at("doors"))
        a.open = a.open || (d.at("location") == l.id && d.at("state") == "open");
      for (const auto& wdw : truth_json.at("windows"))
        a.open = a.open || (wdw.at("location") == l.id && wdw.at("blinds") == "up");
      for (const auto& p : truth_json.at("people_present"))
        if (p.at("location") == l.id)
          if (const auto id = truth->labels().find_instance(p.at("instance").get<std::string>()))
            a.targets.push_back(*id);
      asked.push_back(std::move(a));
    }
    // Errand goals: places the robot may drive to (outside the `accessible: false` locations).
    std::vector<Eigen::Vector2d> pool;
    for (const auto& p : scene.topomap.places) {
      bool closed = false;
      for (const auto& l : scene.world->semantics.locations)
        closed = closed || (!l.accessible && world::contains(l.area, p.position));
      if (!closed) pool.push_back(p.position);
    }

    const fs::path mem_path = out / "day.sqlite";
    for (const char* suffix : {"", "-wal", "-shm", ".lock", ".m3d.bt", ".new"}) fs::remove(mem_path.string() + suffix);
    fs::remove_all(memory::images_dir_of(mem_path));
    const memory::MapIdentity identity = memory::map_identity(scene);
    auto writer = memory::ImageMemory::open_writer(mem_path, identity);
    // The robot starts at the first default start (nearest the reception) where it fits the truth.
    std::optional<sim::Simulation> simulation;
    for (const execution::Pose2D& start : session::default_starts(scene)) {
      try {
        simulation.emplace(*scene.world, truth, start, sim_options);
        break;
      } catch (const InvalidArgument&) {
      }
    }
    if (!simulation) throw Error("no default start where the robot fits the truth");
    sim::Simulation& sim = *simulation;
    memory::RecorderOptions ro;
    ro.source = "patrol";
    memory::Recorder recorder(writer, scene.topomap.viewpoints(), sim.camera(), ro);
    world::VoxelMap voxels(std::make_unique<octomap::OcTree>(scene.voxels.octree()));

    std::map<std::pair<std::int64_t, std::size_t>, experiment::Verdict> verdicts;  // (record, location)
    const auto judge_all = [&](const memory::Observation& o) {
      // Renders a record's image with its labels (the simulated camera is deterministic) once and
      // judges it for every asked location within the camera's range.
      std::optional<sim::RgbFrame> frame;
      for (std::size_t k = 0; k < asked.size(); ++k) {
        if (verdicts.count({o.id, k})) continue;
        experiment::Verdict v;
        if (distance_to(asked[k].box, o.pose.x, o.pose.y) <= range) {
          if (!frame) frame = sim.rgb_camera().render(o.pose);
          v = experiment::judge(*frame, !asked[k].targets.empty(), asked[k].targets, asked[k].prior_field,
                                asked[k].true_field, truth->resolution());
        }
        verdicts[{o.id, k}] = v;
      }
    };

    if (pool.empty()) throw Error("no place outside the inaccessible locations to run errands to");
    std::vector<Checkpoint> points;
    std::mt19937_64 rng(seed);
    std::uniform_int_distribution<std::size_t> pick(0, pool.size() - 1);
    double t = 0, distance = 0, next = every_min * 60;
    int errands = 0, stalled = 0;
    std::printf(
        "| patrol time | distance | viewpoints visited | a stored image answers | the recall retrieves one |\n");
    std::printf("|---|---|---|---|---|\n");
    while (t < hours * 3600) {
      // An errand: three places at random, each facing the next.
      const execution::Pose2D at = sim.navigator().pose();
      std::vector<Eigen::Vector2d> stops{{at.x, at.y}};
      for (int k = 0; k < 3; ++k) stops.push_back(pool[pick(rng)]);
      auto goals = memory::route_goals(stops);
      goals.erase(goals.begin());
      memory::PatrolOptions po;
      po.max_time_s = std::min(hours * 3600 - t, next - t);
      const memory::PatrolResult r = memory::patrol(sim.robot(), goals, recorder, &voxels, po);
      t += r.time_s;
      distance += r.distance_m;
      ++errands;
      // Errands whose every goal fails at once take no time: give up rather than loop.
      stalled = r.time_s > 0 ? 0 : stalled + 1;
      if (stalled > 20) throw Error("20 errands in a row took no time: the robot cannot move");
      if (t + 1e-6 < next && t < hours * 3600) continue;
      next += every_min * 60;
      // Checkpoint: the memory as a reader sees it, recalled on the M3D the day has built.
      writer.save_m3d(voxels);
      const auto reader = memory::ImageMemory::open_reader(mem_path, identity.hash);
      const auto latest = reader.latest();
      Checkpoint c;
      c.minutes = t / 60;
      c.distance_m = distance;
      c.visited = latest.size();
      c.records = reader.stats().records;
      for (const auto& o : latest) judge_all(o);
      world::VoxelMap prior = std::move(scene.voxels);
      scene.voxels = world::VoxelMap(std::make_unique<octomap::OcTree>(voxels.octree()));
      {
        const memory::Recaller recaller(scene);
        for (std::size_t k = 0; k < asked.size(); ++k) {
          const bool exists = std::any_of(latest.begin(), latest.end(), [&](const memory::Observation& o) {
            return verdicts.at({o.id, k}).decisive;
          });
          const memory::RecallResult rr = recaller.recall(reader, base::Query::about({asked[k].id, "person"}));
          const bool got = rr.observation && verdicts.count({rr.observation->id, k}) &&
                           verdicts.at({rr.observation->id, k}).decisive;
          c.answerable += exists;
          c.retrieved += got;
          if (exists && asked[k].first_decisive_min < 0) asked[k].first_decisive_min = c.minutes;
          if (got && asked[k].first_retrieved_min < 0) asked[k].first_retrieved_min = c.minutes;
        }
      }
      scene.voxels = std::move(prior);
      points.push_back(c);
      std::printf("| %.0f min | %.0f m | %zu | %d of %zu | %d of %zu |\n", c.minutes, c.distance_m, c.visited,
                  c.answerable, asked.size(), c.retrieved, asked.size());
      std::fflush(stdout);
    }

    json per_location = json::array();
    for (const Asked& a : asked)
      per_location.push_back(
          {{"location", a.id},
           {"truth", a.targets.empty() ? "no" : "yes"},
           {"open_to_view", a.open},
           {"first_decisive_min", a.first_decisive_min < 0 ? json(nullptr) : json(a.first_decisive_min)},
           {"first_retrieved_min", a.first_retrieved_min < 0 ? json(nullptr) : json(a.first_retrieved_min)}});
    const int open = static_cast<int>(std::count_if(asked.begin(), asked.end(), [](const Asked& a) { return a.open; }));
    json checkpoints = json::array();
    for (const Checkpoint& c : points)
      checkpoints.push_back({{"minutes", c.minutes},
                             {"distance_m", c.distance_m},
                             {"visited_viewpoints", c.visited},
                             {"records", c.records},
                             {"answerable", c.answerable},
                             {"retrieved", c.retrieved},
                             {"locations", asked.size()}});
    const json report{{"seed", seed},
                      {"hours", hours},
                      {"errands", errands},
                      {"locations", asked.size()},
                      {"open_to_view", open},
                      {"checkpoints", checkpoints},
                      {"per_location", per_location},
                      {"wall_s", wall.seconds()}};
    write_text_file(out / "results.json", report.dump(2) + "\n");
    render::write_png(out / "coverage.png", coverage_figure(points, static_cast<int>(asked.size()), open, hours));
    std::printf("\n%d errands; %s and %s written in %.1f s wall\n", errands, (out / "results.json").string().c_str(),
                (out / "coverage.png").string().c_str(), wall.seconds());
    for (const Asked& a : asked)
      std::printf(
          "  %-18s truth %-3s %-13s first answerable %s, first retrieved %s\n", a.id.c_str(),
          a.targets.empty() ? "no" : "yes", a.open ? "open to view" : "closed",
          a.first_decisive_min < 0 ? "never" : (std::to_string(std::lround(a.first_decisive_min)) + " min").c_str(),
          a.first_retrieved_min < 0 ? "never" : (std::to_string(std::lround(a.first_retrieved_min)) + " min").c_str());
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "simulated_day: " << e.what() << "\n";
    return 1;
  }
}
