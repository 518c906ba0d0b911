// qaview-score: score the viewpoints of a saved map for a descriptor (location, target).
//
//   qaview-score --world W.yaml (--location L [--target T] | --question "Q") [--topomap T.yaml] [--top K]
//                [--json OUT.json] [--png OUT.png] [--panoramic] [--backend embree|octomap]
//   qaview-score --octomap M.bt --region REGION.yaml|REGION.geojson --topomap T.yaml [--map M2D.yaml] ...
//
// Exit codes: 0 = scored (including "all scores are 0" statuses, said on stderr), 1 = error or no
// usable viewpoint (nothing written), 2 = bad usage, 3 = --question is not a question one viewpoint
// can answer (nothing written).
#include <chrono>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "qaview/core/atomic_file.hpp"
#include "qaview/core/error.hpp"
#include "qaview/language/question_parser.hpp"
#include "qaview/render/image.hpp"
#include "qaview/topology/topological_map.hpp"
#include "qaview/topology/topomap_builder.hpp"
#include "qaview/topology/topomap_io.hpp"
#include "qaview/visibility/score_figure.hpp"
#include "qaview/visibility/viewpoint_scorer.hpp"
#include "qaview/world/information_field.hpp"
#include "qaview/world/prior.hpp"
#include "qaview/world/rasterize.hpp"
#include "qaview/world/world.hpp"
#include "tool_support.hpp"

namespace po = boost::program_options;
namespace fs = std::filesystem;
using namespace qaview;
using Clock = std::chrono::steady_clock;

namespace {

double since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

nlohmann::json viewpoint_json(const visibility::ViewpointScore& v) {
  return {{"viewpoint_id", v.viewpoint_id},
          {"place_id", v.place_id},
          {"x", v.x},
          {"y", v.y},
          {"theta", v.theta},
          {"score", v.score},
          {"visible", v.visible},
          {"reachable", v.reachable},
          {"inside_map", v.inside_map},
          {"pruned", v.pruned}};
}

topology::TopologicalMap read_topomap(const fs::path& path) {
  if (path.extension() == ".json") {
    std::ifstream in(path);
    if (!in) throw IoError(path.string(), "cannot open");
    std::stringstream s;
    s << in.rdbuf();
    return topology::from_json(s.str(), path.string());
  }
  return topology::load_topological_map(path);
}

world::Location read_region(const fs::path& path, const std::string& location_id) {
  const auto ext = path.extension().string();
  if (ext == ".geojson" || ext == ".json") {
    const auto semantics = world::load_semantic_map(path);
    if (!location_id.empty()) {
      if (const auto* l = semantics.find_location(location_id)) return *l;
      throw InvalidArgument("--location", "no location '" + location_id + "' in " + path.string());
    }
    if (semantics.locations.size() != 1)
      throw InvalidArgument("--location", path.string() + " has " + std::to_string(semantics.locations.size()) +
                                              " locations: name one with --location");
    return semantics.locations.front();
  }
  return world::load_region_yaml(path, location_id);
}

int score_main(int argc, char** argv) {
  po::options_description options(
      "qaview-score: score the viewpoints of a saved map for a descriptor (location, target)");
  std::string world_path, octomap_path, region_path, topomap_path, map_path, location, target, json_out, png_out,
      backend, question;
  int top = 10, threads = 0;
  bool panoramic = false, progress = false, ignore_unknown = true;
  options.add_options()("help,h", "show this help")(
      "world", po::value(&world_path), "world manifest (map, semantics, knowledge base; its octomap or the prior)")(
      "octomap", po::value(&octomap_path), "an OctoMap (.bt/.ot) to score on (with --region for the location)")(
      "region", po::value(&region_path), "the location: the original's coordinates YAML or a GeoJSON semantic map")(
      "map", po::value(&map_path),
      "2D map YAML for the picture and the columns (default: the world's, or projected from the octomap)")(
      "topomap", po::value(&topomap_path),
      "topological map (YAML, or qaview JSON); default: the world's, else generated")(
      "location", po::value(&location), "location symbol l (with --world), or the region's id")(
      "target", po::value(&target)->default_value("any"), "target symbol t ('any' = uniform)")(
      "question", po::value(&question), "a question (with --world): its best descriptor replaces --location/--target")(
      "top", po::value(&top)->default_value(10), "print the K best viewpoints")(
      "json", po::value(&json_out), "write every viewpoint's score, v*, timing and ray counts as JSON")(
      "png", po::value(&png_out), "write the picture: map, arrows coloured by score, v*'s field of view, region")(
      "panoramic", po::bool_switch(&panoramic),
      "cast one panoramic ray set per place (faster, slightly different rays)")(
      "backend", po::value(&backend)->default_value("embree"),
      "ray caster: embree (fast) or octomap (castRay reference)")(
      "ignore-unknown", po::value(&ignore_unknown)->default_value(true),
      "unknown space is transparent (false needs --backend octomap)")("threads", po::value(&threads)->default_value(0),
                                                                      "worker threads, 0 = all cores")(
      "progress", po::bool_switch(&progress), "show progress on stderr");
  po::variables_map vm;
  if (!tools::parse_command_line(argc, argv, options, vm)) return tools::kOk;
  if (world_path.empty() && octomap_path.empty()) throw po::error("give --world or --octomap");
  if (world_path.empty() && region_path.empty()) throw po::error("--octomap needs --region");
  if (!question.empty() && world_path.empty()) throw po::error("--question needs --world (its knowledge base)");
  if (!question.empty() && (!location.empty() || !region_path.empty()))
    throw po::error("--question replaces --location/--region: give one or the other");
  if (!world_path.empty() && region_path.empty() && location.empty() && question.empty())
    throw po::error("--world needs --location, --region or --question");
  if (top < 0) throw po::error("--top must be >= 0");
  if (backend != "embree" && backend != "octomap") throw po::error("--backend must be embree or octomap");
  const Progress report = tools::stderr_progress(tools::progress_wanted(progress));

  const auto t0 = Clock::now();
  std::optional<world::World> w;
  world::CameraParameters camera;
  if (!world_path.empty()) {
    w = world::load_world(world_path);
    camera = w->manifest.camera;
  }
  if (!question.empty()) {
    const auto parsed = language::QuestionParser(w->knowledge).parse(question);
    if (!parsed.valid) {
      std::cerr << "qaview-score: not a question one viewpoint can answer (" << language::to_string(parsed.verdict)
                << "): " << parsed.reason << " (nothing written)\n";
      return tools::kNotAQuestion;
    }
    location = parsed.descriptors.front().location;
    target = parsed.descriptors.front().target;
    std::cerr << "qaview-score: \"" << question << "\" -> (" << location << ", " << target
              << "), P = " << parsed.descriptors.front().score << (parsed.retrospective() ? ", past tense" : "")
              << "\n";
  }
  // M3D.
  std::optional<world::VoxelMap> voxels;
  if (!octomap_path.empty())
    voxels = world::VoxelMap::load(octomap_path);
  else if (w->manifest.octomap)
    voxels = world::VoxelMap::load(*w->manifest.octomap);
  else
    voxels = world::build_prior(*w);
  // M2D (picture, columns of the field).
  world::OccupancyMap map;
  if (!map_path.empty())
    map = world::load_occupancy_map(map_path);
  else if (w)
    map = w->map;
  else
    map = visibility::project_octree(voxels->octree());
  if (map.width() == 0) throw FormatError(octomap_path, "octree", "the OctoMap is empty");
  // The location and the field P(I|x,z).
  world::InformationField field;
  std::optional<world::Location> region;
  if (!region_path.empty()) {
    region = read_region(region_path, location);
    std::vector<double> cells;
    if (target == "any")
      cells.assign(map.geometry().size(), 1.0 / static_cast<double>(map.geometry().size()));
    else if (w)
      cells = world::target_distribution(map.geometry(), w->semantics, target);
    else
      throw InvalidArgument("--target", "a target other than 'any' needs --world (its target priors)");
    field = world::compute_information_field(*voxels, map.geometry(), *region, cells);
  } else {
    const auto* l = w->semantics.find_location(location);
    if (!l) throw InvalidArgument("--location", "no location '" + location + "' in the world's semantic map");
    region = *l;
    field = world::compute_information_field(*voxels, map.geometry(), w->semantics, {location, target});
  }
  // Viewpoints.
  topology::TopologicalMap topo;
  if (!topomap_path.empty())
    topo = read_topomap(topomap_path);
  else if (w && w->manifest.topomap)
    topo = read_topomap(*w->manifest.topomap);
  else {
    topology::TopomapOptions t;
    t.views_per_place = camera.yaws;
    topo = topology::build_topological_map(map, t, report).map;
  }
  const double load_s = since(t0);

  const auto t1 = Clock::now();
  visibility::ScorerOptions so;
  so.backend = backend == "octomap" ? visibility::RayCasterBackend::Octomap : visibility::RayCasterBackend::Embree;
  so.ignore_unknown = ignore_unknown;
  so.panoramic = panoramic;
  so.threads = threads;
  visibility::ViewpointScorer scorer(*voxels, topo.viewpoints(), camera, so);
  const double caster_s = since(t1);
  const auto result = scorer.score(field, report);
  const double total_s = since(t0);

  if (result.status == visibility::ScoreStatus::NoViewpoints ||
      result.status == visibility::ScoreStatus::NoViewpointInsideMap) {
    std::cerr << "qaview-score: " << visibility::to_string(result.status) << ": " << result.message
              << " (nothing written)\n";
    return tools::kError;
  }
  if (result.status != visibility::ScoreStatus::Ok)
    std::cerr << "qaview-score: " << visibility::to_string(result.status) << ": " << result.message << "\n";

  std::cout << std::fixed << std::setprecision(4);
  std::cout << "location " << region->id << ", target " << target << ": " << field.voxels.size()
            << " voxels with P > 0; " << result.ranked.size() << " viewpoints, " << result.stats.viewpoints_cast
            << " cast, " << result.stats.viewpoints_pruned << " pruned, " << result.stats.rays_cast << " rays\n";
  std::cout << "time: load " << load_s << " s, caster " << caster_s << " s, score " << result.stats.seconds
            << " s, total " << total_s << " s\n";
  for (int k = 0; k < top && k < static_cast<int>(result.ranked.size()); ++k) {
    const auto& v = result.ranked[static_cast<std::size_t>(k)];
    std::cout << std::setw(3) << k + 1 << ". viewpoint " << v.viewpoint_id << " (place " << v.place_id << ") x " << v.x
              << " y " << v.y << " theta " << v.theta << ": score " << std::defaultfloat << std::setprecision(6)
              << v.score << std::fixed << std::setprecision(4) << ", " << v.visible << " voxels\n";
  }

  if (!json_out.empty()) {
    nlohmann::json j;
    j["status"] = visibility::to_string(result.status);
    j["message"] = result.message;
    j["location"] = region->id;
    j["target"] = target;
    j["best"] = result.best ? viewpoint_json(*result.best) : nlohmann::json(nullptr);
    j["viewpoints"] = nlohmann::json::array();
    for (const auto& v : result.ranked) j["viewpoints"].push_back(viewpoint_json(v));
    j["places"] = nlohmann::json::array();
    for (const auto& p : result.places)
      j["places"].push_back({{"place_id", p.place_id},
                             {"best_viewpoint_id", p.best_viewpoint_id},
                             {"best_score", p.best_score},
                             {"total_score", p.total_score},
                             {"viewpoints", p.viewpoints}});
    j["field"] = {{"voxels", field.voxels.size()}, {"total_weight", field.total_weight}};
    j["rays"] = {{"cast", result.stats.rays_cast},
                 {"per_viewpoint", static_cast<std::size_t>(camera.rays_h) * static_cast<std::size_t>(camera.rays_v)},
                 {"viewpoints_cast", result.stats.viewpoints_cast},
                 {"viewpoints_pruned", result.stats.viewpoints_pruned}};
    j["timing"] = {{"load_s", load_s},
                   {"caster_s", caster_s},
                   {"score_s", result.stats.seconds},
                   {"cast_s", result.stats.cast_seconds},
                   {"total_s", total_s}};
    j["options"] = {{"backend", backend}, {"panoramic", panoramic}, {"ignore_unknown", ignore_unknown}};
    write_text_atomically(json_out, j.dump(1) + "\n");
  }
  if (!png_out.empty()) {
    const world::MultiPolygon area = region->area;
    render::write_png(png_out, visibility::render_score_figure(map, result, camera, &area));
  }
  return tools::kOk;
}

}  // namespace

int main(int argc, char** argv) {
  return tools::run("qaview-score", [&] { return score_main(argc, argv); });
}
