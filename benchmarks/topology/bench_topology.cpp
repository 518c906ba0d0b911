// Benchmark of the topological map (issue 3): the library's Gibbs sampler against the naive
// reference sampler on real-floor4 with the original's parameters, the total time of a complete
// map, the quality side by side with the original system's map, and the growth of the time with
// the map's area on the example floor generator. Prints figures and writes JSON.
//
//   bench_topology [--naive-sweeps N] [--repeats N] [--json OUT.json] [--data DIR]

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "bench_support.hpp"
#include "naive_sampler.hpp"
#include "qaview/core/atomic_file.hpp"
#include "qaview/topology/topology_stats.hpp"
#include "qaview/topology/topomap_builder.hpp"
#include "qaview/world/occupancy_map.hpp"

#if defined(QAVIEW_HAVE_EXAMPLE_BUILDING)
#include "building_generator.hpp"
#include "qaview/world/knowledge_base.hpp"
#endif

namespace fs = std::filesystem;
using nlohmann::json;
using namespace qaview;

namespace {

using bench::cpu_now;
using bench::median;

json stats_json(const topology::TopologyStats& s) {
  return {{"places", s.places},
          {"min_nn_m", s.min_nn_distance_m},
          {"median_nn_m", s.median_nn_distance_m},
          {"coverage", s.coverage},
          {"covered_cells", s.covered_cells},
          {"coverable_cells", s.coverable_cells},
          {"violation_fraction", s.violation_fraction},
          {"clearance_violations", s.clearance_violations},
          {"spacing_violations", s.spacing_violations}};
}

void print_stats(const char* who, const topology::TopologyStats& s) {
  std::printf("  %-9s %6zu %10.3f %12.3f %10.4f %11.4f  (%zu clearance, %zu spacing)\n", who, s.places,
              s.min_nn_distance_m, s.median_nn_distance_m, s.coverage, s.violation_fraction, s.clearance_violations,
              s.spacing_violations);
}

/// Complete maps `repeats` times: wall seconds (min, median), CPU seconds (median) and the last result.
struct Timed {
  double wall_min = 0, wall_median = 0, cpu_median = 0;
  topology::TopomapResult last;
};
Timed time_complete(const world::OccupancyMap& map, const topology::TopomapOptions& o, int repeats) {
  Timed t;
  std::vector<double> wall, cpu;
  for (int k = 0; k < repeats; ++k) {
    const Stopwatch building;
    const double c0 = cpu_now();
    t.last = topology::build_topological_map(map, o);
    wall.push_back(building.seconds());
    cpu.push_back(cpu_now() - c0);
  }
  t.wall_min = *std::min_element(wall.begin(), wall.end());
  t.wall_median = median(wall);
  t.cpu_median = median(cpu);
  return t;
}

}  // namespace

int main(int argc, char** argv) {
  int naive_sweeps = 2, repeats = 5;
  std::string json_path = "bench_topology.json";
  fs::path data = fs::path(QAVIEW_SOURCE_DIR).parent_path() / "shared" / "data" / "uw-cse";
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--naive-sweeps" && i + 1 < argc)
      naive_sweeps = std::max(1, std::atoi(argv[++i]));
    else if (a == "--repeats" && i + 1 < argc)
      repeats = std::max(1, std::atoi(argv[++i]));
    else if (a == "--json" && i + 1 < argc)
      json_path = argv[++i];
    else if (a == "--data" && i + 1 < argc)
      data = argv[++i];
    else {
      std::fprintf(stderr, "usage: bench_topology [--naive-sweeps N] [--repeats N] [--json OUT.json] [--data DIR]\n");
      return 2;
    }
  }
  json out;
  std::printf("qaview topology benchmark (%u hardware threads; load average at start: ",
              std::thread::hardware_concurrency());
  out["load_average_1min_at_start"] = bench::load_average();
  std::printf("%.2f", bench::load_average());
  std::printf(")\n\n");

  const fs::path map_yaml = data / "real-floor4.yaml";
  const fs::path params = data / "real-floor4-topo-params.yaml";
  const fs::path original = data / "real-floor4-topo.yaml";
  if (!fs::exists(map_yaml) || !fs::exists(params)) {
    std::printf("real-floor4: skipped (%s not found)\n\n", map_yaml.string().c_str());
    out["real_floor4"] = "skipped: data not found";
  } else {
    const world::OccupancyMap map = world::load_occupancy_map(map_yaml);
    topology::TopomapOptions o;
    o.gibbs = topology::load_gibbs_params(params);
    o.gibbs.start_point = Eigen::Vector2d(0, 0);  // as the original's run
    o.id = "real-floor4";
    std::printf("real-floor4: %d x %d = %zu cells, original's parameters, start point (0, 0), seed %llu\n", map.width(),
                map.height(), map.geometry().size(), static_cast<unsigned long long>(o.gibbs.seed));

    // Fields and potentials once, then the two samplers on the same candidates, seed and model.
    const auto fields = topology::compute_distance_fields(map, o.gibbs.skeleton);
    const auto potentials = topology::compute_potentials(fields, o.gibbs.potentials);
    const auto region = topology::candidate_region(fields, potentials, o.gibbs);
    const bench::NaiveResult naive = bench::naive_sample(potentials, region, o.gibbs, naive_sweeps);
    std::vector<double> lib_sweep;
    topology::SampleResult sample;
    for (int k = 0; k < repeats; ++k) {
      const Stopwatch sampling;
      sample = topology::sample_places(potentials, region, o.gibbs);
      lib_sweep.push_back(sampling.seconds() / o.gibbs.sweeps);
    }
    topology::GibbsOptions one = o.gibbs;
    one.threads = 1;
    std::vector<double> lib_sweep_1;
    for (int k = 0; k < repeats; ++k) {
      const Stopwatch sampling;
      const auto s1 = topology::sample_places(potentials, region, one);
      lib_sweep_1.push_back(sampling.seconds() / one.sweeps);
      if (s1.places != sample.places) std::printf("  ERROR: 1-thread and all-thread samples differ\n");
    }
    const double lib = median(lib_sweep), lib1 = median(lib_sweep_1);
    std::printf("\nseconds per sweep (candidate cells %zu of %zu)\n", sample.candidate_cells, map.geometry().size());
    std::printf("  naive reference sampler   %.4f s  (%d sweeps, full 41x41 scan per cell, full posterior per sweep)\n",
                naive.seconds_per_sweep, naive_sweeps);
    std::printf("  library, all threads      %.6f s  (median of %d runs of %d sweeps)  ratio %.0fx\n", lib, repeats,
                o.gibbs.sweeps, naive.seconds_per_sweep / lib);
    std::printf("  library, 1 thread         %.6f s  ratio %.0fx\n", lib1, naive.seconds_per_sweep / lib1);
    out["real_floor4"]["sweep"] = {{"naive_s", naive.seconds_per_sweep},
                                   {"naive_sweeps", naive_sweeps},
                                   {"library_s", lib},
                                   {"library_1thread_s", lib1},
                                   {"ratio", naive.seconds_per_sweep / lib},
                                   {"ratio_1thread", naive.seconds_per_sweep / lib1},
                                   {"sweeps", o.gibbs.sweeps},
                                   {"candidate_cells", sample.candidate_cells},
                                   {"cells", map.geometry().size()}};

    const Timed t = time_complete(map, o, repeats);
    const auto& tm = t.last.timings;
    std::printf("\ncomplete map (fields + skeleton + potentials + %d sweeps + viewpoints + adjacency), %d runs\n",
                o.gibbs.sweeps, repeats);
    std::printf(
        "  wall %.3f s median, %.3f s min; CPU %.3f s median (last run: fields %.3f, potentials %.3f, "
        "sampling %.3f, map %.3f)\n",
        t.wall_median, t.wall_min, t.cpu_median, tm.fields_s, tm.potentials_s, tm.sampling_s, tm.map_s);
    out["real_floor4"]["complete"] = {{"wall_median_s", t.wall_median},
                                      {"wall_min_s", t.wall_min},
                                      {"cpu_median_s", t.cpu_median},
                                      {"fields_s", tm.fields_s},
                                      {"potentials_s", tm.potentials_s},
                                      {"sampling_s", tm.sampling_s},
                                      {"map_s", tm.map_s},
                                      {"edges", t.last.map.edges.size()}};

    topology::StatsOptions so;
    so.robot_radius_m = o.gibbs.potentials.robot_radius_m;
    so.min_spacing_m = o.gibbs.neighbourhood_radius_m;
    const auto ours = topology::compute_stats(t.last.map, map, so);
    std::printf("\nquality        places  min NN (m)  median NN (m)  coverage  violations\n");
    print_stats("qaview", ours);
    out["real_floor4"]["quality"]["qaview"] = stats_json(ours);
    out["real_floor4"]["quality"]["qaview"]["log_posterior"] = t.last.sample.log_posterior;
    if (fs::exists(original)) {
      const auto theirs = topology::compute_stats(topology::load_topological_map(original), map, so);
      print_stats("original", theirs);
      out["real_floor4"]["quality"]["original"] = stats_json(theirs);
    }
    topology::TopologicalMap naive_map = topology::make_places(map.geometry(), naive.places, 12, "naive");
    const auto naive_stats = topology::compute_stats(naive_map, map, so);
    print_stats("naive", naive_stats);
    std::printf("  (naive: its best of %d sweeps, for reference)\n", naive_sweeps);
    std::printf("  log-posterior relative to the empty map: qaview %.1f (best sweep %d), naive %.1f\n",
                t.last.sample.log_posterior, t.last.sample.best_sweep + 1, naive.log_posterior);
    out["real_floor4"]["quality"]["naive"] = stats_json(naive_stats);
    out["real_floor4"]["quality"]["naive"]["log_posterior"] = naive.log_posterior;
  }

  // Growth with area on the example floor (1x, 4x, 16x).
  std::printf("\nscaling on the example floor generator (complete map, default parameters, %d runs)\n", repeats);
  std::printf("  scale        cells   free cells  candidates  places   wall (s)  CPU (s)  wall us/free cell\n");
  json scaling = json::array();
#if defined(QAVIEW_HAVE_EXAMPLE_BUILDING)
  const fs::path tables_dir(QAVIEW_EXAMPLE_DATA_DIR);
  const auto tables = world::read_knowledge_base_csv(tables_dir / "people.csv", tables_dir / "locations.csv",
                                                     tables_dir / "targets.csv");
  out["scaling_source"] = "examples/building generator (qaview-make-building --scale K)";
#else
  out["scaling_source"] = "not available: examples/building not built";
  std::printf("  (skipped: the example building generator is not built)\n");
#endif
  for (const int scale : {1, 4, 16}) {
#if defined(QAVIEW_HAVE_EXAMPLE_BUILDING)
    examples::BuildingOptions bo;
    bo.scale = scale;
    const world::OccupancyMap map = examples::generate_building(tables, bo).map;
#else
    (void)scale;
    break;
    const world::OccupancyMap map;
#endif
    std::size_t free = 0;
    for (int y = 0; y < map.height(); ++y)
      for (int x = 0; x < map.width(); ++x) free += map.state(x, y) == world::CellState::Free;
    topology::TopomapOptions o;
    o.id = "example";
    const Timed t = time_complete(map, o, std::max(1, repeats / (scale > 4 ? 2 : 1)));
    std::printf("  %5dx %12zu %12zu %11zu %7zu %10.3f %8.3f %10.3f\n", scale, map.geometry().size(), free,
                t.last.sample.candidate_cells, t.last.map.places.size(), t.wall_median, t.cpu_median,
                1e6 * t.wall_median / double(free));
    scaling.push_back({{"scale", scale},
                       {"cells", map.geometry().size()},
                       {"free_cells", free},
                       {"candidate_cells", t.last.sample.candidate_cells},
                       {"places", t.last.map.places.size()},
                       {"wall_median_s", t.wall_median},
                       {"cpu_median_s", t.cpu_median},
                       {"sampling_s", t.last.timings.sampling_s},
                       {"fields_s", t.last.timings.fields_s}});
  }
  out["scaling"] = scaling;
  write_text_atomically(json_path, out.dump(2) + "\n");
  std::printf("\nwrote %s\n", json_path.c_str());
  return 0;
}
