// qaview-score: score the viewpoints of a scene for a question or a descriptor (location, target).
//
//   qaview-score --world W.yaml (--location L [--target T] | --question "Q") [--topomap T.yaml] [--top K]
//                [--json OUT.json] [--png OUT.png] [--panoramic] [--backend embree|octomap] [--combine best|max|sum]
//   qaview-score --octomap M.bt --region REGION.yaml|REGION.geojson [--topomap T.yaml] [--map M2D.yaml]
//                [--start X,Y] ...
//
// Exit codes: 0 = scored (including "all scores are 0" statuses, said on stderr), 1 = error or no
// usable viewpoint (nothing written), 2 = bad usage, 3 = --question is not a question one viewpoint
// can answer (nothing written).
#include <iostream>
#include <optional>
#include <string>

#include "qaview/core/atomic_file.hpp"
#include "qaview/core/output_set.hpp"
#include "qaview/pipeline/answer.hpp"
#include "qaview/render/image.hpp"
#include "tool_support.hpp"

namespace po = boost::program_options;
using namespace qaview;

namespace {

int score_main(int argc, char** argv) {
  po::options_description options("qaview-score: score the viewpoints of a scene for a question or a descriptor");
  base::SceneSources in;
  std::string world, octomap, region, topomap, map, location, target, question, asker, json_out, png_out, backend,
      combine, start;
  int top = 10, threads = 0;
  base::SceneOptions scene_options;
  bool panoramic = false, progress = false, ignore_unknown = true;
  // clang-format off
  options.add_options()("help,h", "show this help")
      ("world", po::value(&world), "world manifest (map, semantics, knowledge base; its octomap or the prior)")
      ("octomap", po::value(&octomap), "an OctoMap (.bt/.ot) to score on (with --region for the location)")
      ("region", po::value(&region), "the location: the original's coordinates YAML or a GeoJSON semantic map")
      ("map", po::value(&map), "2D map YAML for the picture and the columns (default: the world's, or projected from the octomap)")
      ("topomap", po::value(&topomap), "topological map (YAML, or qaview JSON); default: the world's, else generated")
      ("start", po::value(&start), "robot start X,Y (map-frame metres): a generated topological map keeps to the free space reachable from it")
      ("location", po::value(&location), "location symbol l (with --world), or the region's id")
      ("target", po::value(&target)->default_value("any"), "target symbol t ('any' = uniform)")
      ("question", po::value(&question), "a question (with --world): its descriptors replace --location/--target")
      ("asker", po::value(&asker), "who asks the question (a person of the knowledge base), for 'my office'")
      ("combine", po::value(&combine)->default_value("best"),
       "with --question: best (the most probable descriptor), max (Eq. 3: max over z of P(I|v,z) P(z|q)) or sum (Eq. 2)")
      ("top", po::value(&top)->default_value(10), "print the K best viewpoints")
      ("json", po::value(&json_out), "write every viewpoint's score, v*, timing and ray counts as JSON")
      ("png", po::value(&png_out), "write the picture: map, arrows coloured by score, v*'s field of view, region")
      ("panoramic", po::bool_switch(&panoramic), "cast one panoramic ray set per place (faster, slightly different rays)")
      ("backend", po::value(&backend)->default_value("embree"), "ray caster: embree (fast) or octomap (castRay reference)")
      ("ignore-unknown", po::value(&ignore_unknown)->default_value(true), "unknown space is transparent (false needs --backend octomap)")
      ("threads", po::value(&threads)->default_value(0), "worker threads, 0 = all cores")
      ("max-voxels", po::value(&scene_options.max_occupied_voxels)->default_value(scene_options.max_occupied_voxels),
       "refuse an OctoMap with more occupied voxels (memory and time grow with them)")
      ("progress", po::bool_switch(&progress), "show progress on stderr");
  // clang-format on
  po::variables_map vm;
  if (!tools::parse_command_line(argc, argv, options, vm)) return tools::kOk;
  if (world.empty() && octomap.empty()) throw po::error("give --world or --octomap");
  if (world.empty() && region.empty()) throw po::error("--octomap needs --region");
  if (!question.empty() && world.empty()) throw po::error("--question needs --world (its knowledge base)");
  if (!question.empty() && (!location.empty() || !region.empty()))
    throw po::error("--question replaces --location/--region: give one or the other");
  if (!world.empty() && region.empty() && location.empty() && question.empty())
    throw po::error("--world needs --location, --region or --question");
  if (top < 0) throw po::error("--top must be >= 0");
  if (backend != "embree" && backend != "octomap") throw po::error("--backend must be embree or octomap");
  pipeline::AnswerOptions ao;
  if (combine == "best")
    ao.combination = base::Combination::Best;
  else if (combine == "max")
    ao.combination = base::Combination::Max;
  else if (combine == "sum")
    ao.combination = base::Combination::Sum;
  else
    throw po::error("--combine must be best, max or sum");
  ao.scorer.backend =
      backend == "octomap" ? visibility::RayCasterBackend::Octomap : visibility::RayCasterBackend::Embree;
  ao.scorer.ignore_unknown = ignore_unknown;
  ao.scorer.panoramic = panoramic;
  ao.scorer.threads = threads;
  const Progress report = tools::tool_progress(progress);

  in.world = world;
  in.octomap = octomap;
  in.region = region;
  in.region_location = location;
  in.topomap = topomap;
  in.map = map;
  if (!start.empty()) {
    const auto xy = tools::parse_numbers(start, 2, "start");
    scene_options.topomap.gibbs.start_point = Eigen::Vector2d(xy[0], xy[1]);
  }
  // The outputs are checked against the inputs and the output policy before any work.
  std::optional<base::Scene> scene;
  std::optional<pipeline::AnswerResult> answer;
  OutputSet outputs;
  outputs.add_inputs(base::scene_files(in));
  outputs.add(json_out, [&](const std::filesystem::path& p) { write_text_file(p, pipeline::to_json(*answer)); },
              {".json"});
  outputs.add(png_out,
              [&](const std::filesystem::path& p) { render::write_png(p, pipeline::answer_figure(*scene, *answer)); },
              {".png"});
  outputs.check();
  scene.emplace(base::load_scene(in, scene_options, report));
  if (scene->derived_map)
    std::cerr << "qaview-score: 2D map derived from the octree (" << world::to_string(scene->derived_map->free_space)
              << "): " << scene->derived_map->free_cells << " free, " << scene->derived_map->occupied_cells
              << " occupied, " << scene->derived_map->unknown_cells << " unknown cells\n";
  base::Query query = question.empty() ? base::Query::about({scene->region ? scene->region->id : location, target})
                                       : base::Query::ask(question, asker);
  answer.emplace(pipeline::answer(*scene, query, ao, report));
  const pipeline::AnswerResult& r = *answer;
  if (!r.valid()) {
    std::cerr << "qaview-score: not a question one viewpoint can answer (" << language::to_string(r.parse->verdict)
              << "): " << r.parse->reason << " (nothing written)\n";
    return tools::kNotAQuestion;
  }
  const auto& z = r.descriptors.front();
  if (r.parse)
    std::cerr << "qaview-score: \"" << question << "\" -> (" << z.descriptor.location << ", " << z.descriptor.target
              << "), P = " << z.probability << (r.parse->retrospective() ? ", past tense" : "") << "\n";
  const auto& result = r.score;
  if (result.status == visibility::ScoreStatus::NoViewpoints ||
      result.status == visibility::ScoreStatus::NoViewpointInsideMap) {
    std::cerr << "qaview-score: " << visibility::to_string(result.status) << ": " << result.message
              << " (nothing written)\n";
    return tools::kError;
  }
  if (result.status != visibility::ScoreStatus::Ok)
    std::cerr << "qaview-score: " << visibility::to_string(result.status) << ": " << result.message << "\n";

  std::cout << pipeline::to_text(r, top);

  report.throw_if_cancelled();
  outputs.commit();
  return tools::kOk;
}

}  // namespace

int main(int argc, char** argv) {
  return tools::run("qaview-score", [&] { return score_main(argc, argv); });
}
