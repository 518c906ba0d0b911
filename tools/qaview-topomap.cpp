// qaview-topomap: builds the topological map (places and viewpoints) of an occupancy map by Gibbs
// sampling, writes it as YAML (and JSON, nav2 route GeoJSON, a PNG), and prints its statistics.
// With --topomap it checks an existing map instead.
#include <cstdio>
#include <iostream>
#include <optional>
#include <string>

#include "qaview/core/error.hpp"
#include "qaview/core/output_set.hpp"
#include "qaview/render/image.hpp"
#include "qaview/topology/gibbs_sampler.hpp"
#include "qaview/topology/topology_stats.hpp"
#include "qaview/topology/topomap_builder.hpp"
#include "qaview/topology/topomap_io.hpp"
#include "qaview/topology/topomap_render.hpp"
#include "qaview/world/occupancy_map.hpp"
#include "tool_support.hpp"

namespace po = boost::program_options;
using namespace qaview;

int main(int argc, char** argv) {
  return tools::run("qaview-topomap", [&] {
    std::string map_path, params_path, out, json, geojson, png, topomap_path, start;
    topology::TopomapOptions options;
    int png_scale = 1;
    bool stats = false, progress = false, no_skeleton = false, png_edges = false;
    po::options_description desc(
        "qaview-topomap --map MAP.yaml [--params P.yaml] [--seed N] [--sweeps N] --out TOPO.yaml\n"
        "               [--json F.json] [--geojson F.geojson] [--png F.png] [--stats] [--progress]\n"
        "qaview-topomap --map MAP.yaml --topomap TOPO.yaml --stats [--params P.yaml]\n"
        "Builds the topological map of an occupancy map by Gibbs sampling (or checks an existing one).\nOptions");
    desc.add_options()("help,h", "show this help")("map", po::value(&map_path)->required(),
                                                   "occupancy map (map_server YAML)")(
        "params", po::value(&params_path), "parameter file (the original system's keys, e.g. min_obstacle_dist)")(
        "seed", po::value<tools::Seed>(), "random seed (default 1)")("sweeps", po::value<int>(),
                                                                     "Gibbs sweeps (default 100)")(
        "burn-in", po::value<int>(), "sweeps before the best sample is tracked (default 10)")(
        "start", po::value(&start),
        "robot start X,Y in map-frame metres: only the free space connected to it gets places "
        "(default: the largest free-space component)")(
        "threads", po::value<int>(), "worker threads (default: all cores; the result does not depend on it)")(
        "views", po::value<int>(), "viewpoints per place (default 12, yaw every 30 degrees)")(
        "id", po::value(&options.id), "map id written to the output (default: the map file's stem)")(
        "out", po::value(&out), "output topological map (YAML)")("json", po::value(&json), "also write JSON")(
        "geojson", po::value(&geojson), "also write the adjacency as a nav2 route-server GeoJSON graph")(
        "png", po::value(&png), "also write the picture: goodness over the map with the places")(
        "png-scale", po::value(&png_scale)->default_value(png_scale), "pixels per map cell in the PNG")(
        "no-skeleton", po::bool_switch(&no_skeleton), "do not draw the Voronoi skeleton in the PNG")(
        "png-edges", po::bool_switch(&png_edges), "draw the adjacency in the PNG")(
        "topomap", po::value(&topomap_path),
        "check this existing topological map instead of building one (with --stats)")(
        "stats", po::bool_switch(&stats), "print place count, nearest-neighbour distances, coverage and violations")(
        "progress", po::bool_switch(&progress), "show progress on stderr even when it is not a terminal");
    po::variables_map vm;
    if (!tools::parse_command_line(argc, argv, desc, vm)) return tools::kOk;

    topology::GibbsOptions& gibbs = options.gibbs;
    if (!params_path.empty()) gibbs = topology::load_gibbs_params(params_path, gibbs);
    if (vm.count("seed")) gibbs.seed = vm["seed"].as<tools::Seed>().value;
    if (vm.count("sweeps")) gibbs.sweeps = vm["sweeps"].as<int>();
    if (vm.count("burn-in")) gibbs.burn_in = vm["burn-in"].as<int>();
    if (vm.count("threads")) gibbs.threads = vm["threads"].as<int>();
    if (vm.count("views")) options.views_per_place = vm["views"].as<int>();
    if (!start.empty()) {
      const auto xy = tools::parse_numbers(start, 2, "start");
      gibbs.start_point = Eigen::Vector2d(xy[0], xy[1]);
    }
    if (options.id.empty()) options.id = std::filesystem::path(map_path).stem().string();
    // The parameter file was validated when read: what is invalid now was set by an option.
    const std::vector<tools::OptionName> given = {{"gibbs.sweeps", "sweeps"},
                                                  {"gibbs.burn_in", "burn-in"},
                                                  {"gibbs.threads", "threads"},
                                                  {"views_per_place", "views"},
                                                  {"id", "id"},
                                                  {"gibbs.start_point", "start"}};
    tools::throw_if_invalid_option(options.validate(), given, "TopomapOptions");

    // The outputs are checked against the inputs and the output policy before any work.
    std::optional<topology::TopomapResult> r;
    OutputSet outputs;
    outputs.add_inputs(world::occupancy_map_files(map_path));
    outputs.add_inputs({params_path, topomap_path});
    outputs.add(out, [&](const std::filesystem::path& p) { topology::save_topological_map(r->map, p); },
                {".yaml", ".yml"});
    outputs.add(json, [&](const std::filesystem::path& p) { topology::save_topological_map_json(r->map, p); },
                {".json"});
    outputs.add(geojson, [&](const std::filesystem::path& p) { topology::save_route_geojson(r->map, p); },
                {".geojson", ".json"});
    const world::OccupancyMap map = world::load_occupancy_map(map_path);
    outputs.add(png,
                [&](const std::filesystem::path& p) {
                  topology::RenderOptions ro;
                  ro.scale = png_scale;
                  ro.draw_skeleton = !no_skeleton;
                  ro.draw_edges = png_edges;
                  render::write_png(p, topology::render_topology(map, r->potentials, r->map, &r->fields, ro));
                },
                {".png"});
    outputs.check();
    if (!png.empty()) render::check_image_size("--png-scale", map.width(), map.height(), png_scale);
    topology::StatsOptions stats_options;
    stats_options.robot_radius_m = gibbs.potentials.robot_radius_m;
    stats_options.min_spacing_m = gibbs.neighbourhood_radius_m;

    if (!topomap_path.empty()) {
      if (!stats || !out.empty() || !json.empty() || !geojson.empty() || !png.empty())
        throw po::error("--topomap only checks an existing map: use it with --stats and without outputs");
      const topology::TopologicalMap t = topology::load_topological_map(topomap_path);
      std::cout << topology::format_stats(topology::compute_stats(t, map, stats_options));
      return tools::kOk;
    }
    if (out.empty()) throw po::error("the option '--out' is required when building a map");

    const Progress report = tools::tool_progress(progress);
    r.emplace(topology::build_topological_map(map, options, report));
    if (r->map.places.empty())
      throw InvalidArgument("--params",
                            "no place was sampled (empty_potential or the radii leave none): nothing written");
    report.throw_if_cancelled();
    outputs.commit();
    for (const auto& p : outputs.paths()) std::cerr << "qaview-topomap: wrote " << p.string() << "\n";

    std::fprintf(stderr,
                 "qaview-topomap: %zu places, %zu edges, %zu candidate cells, best sweep %d, %.3f s "
                 "(fields %.3f, potentials %.3f, sampling %.3f, map %.3f)\n",
                 r->map.places.size(), r->map.edges.size(), r->sample.candidate_cells, r->sample.best_sweep + 1,
                 r->timings.total_s(), r->timings.fields_s, r->timings.potentials_s, r->timings.sampling_s,
                 r->timings.map_s);
    if (stats) std::cout << topology::format_stats(topology::compute_stats(r->map, map, stats_options));
    return tools::kOk;
  });
}
