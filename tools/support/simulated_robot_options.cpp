#include "simulated_robot_options.hpp"

#include "tool_support.hpp"

namespace po = boost::program_options;

namespace qaview::tools {

void SimulatedRobotOptions::add(po::options_description& options) {
  // clang-format off
  options.add_options()
      ("world", po::value(&world)->required(), "the world manifest (world.yaml): what the robot knows")
      ("truth", po::value(&truth), "the true OctoMap the robot drives in (default: truth.bt beside the world)")
      ("truth-labels", po::value(&truth_labels), "its labels (default: those truth.json names, else the .labels beside it)")
      ("truth-json", po::value(&truth_json), "the truth's description (default: truth.json beside the truth)")
      ("start", po::value(&start), "the robot's start X,Y,THETA: map-frame metres and radians (default: at the reception)")
      ("seed", po::value(&seed)->default_value(Seed{1}, "1"), "seed of the prior, the topological map, the depth noise and the detector's")
      ("detector", po::value(&detector)->default_value("noisy"),
       "what the robot's images are checked with: 'noisy' (the simulated detector: recall 0.9, 2 % false "
       "positives per image; it looks until sure and answers yes / no / cannot tell), 'exact' (noise-free) "
       "or 'none' (the image of v* is the answer, as in the paper)");
  // clang-format on
}

session::SimulatedSources SimulatedRobotOptions::sources() const {
  session::SimulatedSources in;
  in.scene.world = world;
  in.truth = truth;
  in.labels = truth_labels;
  in.truth_json = truth_json;
  return in;
}

session::SessionOptions SimulatedRobotOptions::session_options() const {
  session::SessionOptions o;
  o.scene.prior.seed = seed.value;
  o.scene.topomap.gibbs.seed = seed.value;
  if (!start.empty()) o.start = parse_pose(start, "start");
  o.detector = detector_options(detector, seed.value);
  return o;
}

std::optional<sim::LabelDetectorOptions> detector_options(const std::string& name, std::uint64_t seed) {
  if (name == "none") return std::nullopt;
  if (name != "exact" && name != "noisy")
    throw po::validation_error(po::validation_error::invalid_option_value, "detector", name);
  sim::LabelDetectorOptions o = name == "exact" ? sim::LabelDetectorOptions::exact() : sim::LabelDetectorOptions{};
  o.seed = seed;
  return o;
}

void SimulatedRobotOptions::add_simulation(session::SessionOptions& o) const {
  o.simulation = sim::SimulationOptions::from_manifest(world::load_world_manifest(world));
  o.simulation->seed = seed.value;
}

std::vector<std::filesystem::path> session_inputs(const session::SimulatedSources& sources) {
  std::vector<std::filesystem::path> files = base::scene_files(sources.scene);
  const session::TruthFiles t = session::resolve_truth(sources);
  for (const auto& f : {t.truth, t.labels, t.truth_json})
    if (!f.empty()) files.push_back(f);
  return files;
}

}  // namespace qaview::tools
