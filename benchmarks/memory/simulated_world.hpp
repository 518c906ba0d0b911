// The example building written to a folder, loaded as a scene with its ground truth and the
// simulated robot's options, for the memory's experiment programs (experiment_ii, simulated_day).
#pragma once

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <memory>

#include <nlohmann/json.hpp>

#include "qaview/base/scene.hpp"
#include "qaview/sim/simulation.hpp"

namespace qaview::bench {

/// A scene with the truth it is simulated in.
struct SimulatedWorld {
  base::Scene scene;
  std::shared_ptr<const sim::TrueWorld> truth;
  nlohmann::json truth_json;  ///< truth.json: doors, windows, people, objects
  sim::SimulationOptions sim_options;
};

/// Loads `dir`/world.yaml (with the prior and topological map of `seed`) and its truth.bt and
/// truth.json, as the example generator wrote them.
inline SimulatedWorld load_simulated_world(const std::filesystem::path& dir, std::uint64_t seed) {
  base::SceneSources in;
  in.world = dir / "world.yaml";
  base::SceneOptions so;
  so.prior.seed = seed;
  so.topomap.gibbs.seed = seed;
  SimulatedWorld w{base::load_scene(in, so),
                   std::make_shared<const sim::TrueWorld>(sim::TrueWorld::load(dir / "truth.bt")),
                   nlohmann::json::parse(std::ifstream(dir / "truth.json")),
                   {}};
  w.sim_options = sim::SimulationOptions::from_manifest(w.scene.world->manifest);
  w.sim_options.seed = seed;
  return w;
}

}  // namespace qaview::bench
