#pragma once
/// @file
/// A robot that answers questions about a building: the scene it scores on, the closed loop
/// (execution::Executor) and the robot it drives — the caller's own robot, or a simulated one in
/// the world's ground truth. This is the one call behind `qaview-ask`, the experiments and the
/// web server; it adds no logic of its own beyond wiring and the defaults below.
#include <atomic>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <vector>

#include "qaview/base/scene.hpp"
#include "qaview/core/progress.hpp"
#include "qaview/execution/executor.hpp"
#include "qaview/execution/robot.hpp"
#include "qaview/session/hooks.hpp"
#include "qaview/sim/label_detector.hpp"
#include "qaview/sim/simulation.hpp"
#include "qaview/sim/truth_files.hpp"

namespace qaview::session {

/// Where a simulated session's world and ground truth come from. Empty paths take the defaults.
struct SimulatedSources {
  base::SceneSources scene;          ///< what the robot knows (a world; its prior M3D unless an octomap is given)
  std::filesystem::path truth;       ///< the true OctoMap; default `truth.bt` beside the world manifest
  std::filesystem::path labels;      ///< its labels; default truth.json's `labels`, else the truth's sidecar
  std::filesystem::path truth_json;  ///< the truth's description; default `truth.json` beside the truth, if it exists
};

/// Options of a session. Defaults: the paper's scoring and robot.
struct SessionOptions {
  base::SceneOptions scene;                          ///< the prior and the topological map when they are built
  language::ParserOptions parser;                    ///< parsing a question that arrives unparsed (ask())
  execution::ExecutorOptions executor;               ///< the closed loop
  std::optional<sim::SimulationOptions> simulation;  ///< default: SimulationOptions::from_manifest(world)
  std::optional<execution::Pose2D> start;            ///< the simulated robot's start; default: see default_starts()
  /// The simulated robot's detector (sim::SimulationDetector over its label images), so that it
  /// looks until sure and answers yes / no / cannot tell (executor.presence). Default: the
  /// documented noise model; std::nullopt: no detector, the image of v* is the answer (the
  /// paper). Unused for a caller's robot (give Robot::detector).
  std::optional<sim::LabelDetectorOptions> detector = sim::LabelDetectorOptions{};
  /// std::nullopt when valid, else the field at fault (`executor.hysteresis`, `simulation.depth_rate_hz`).
  Validation validate() const;
};

/// Where a robot may start by default, best first: facing +x at the places of the topological
/// map ordered by their distance to the centre of the location `reception` (the paper's robot
/// waited at the front desk), or in the map's order when there is no reception. A simulated
/// session starts at the first of them where the robot fits in the truth. Throws InvalidArgument
/// (`start`) when the topological map has no place.
std::vector<execution::Pose2D> default_starts(const base::Scene& scene);

/// The truth files a simulated session uses.
using TruthFiles = sim::TruthFiles;

/// The defaults of SimulatedSources applied (sim::resolve_truth, with the world manifest's folder,
/// else the octomap's): throws as that does.
TruthFiles resolve_truth(const SimulatedSources& sources);

/// A robot, its scene and its closed loop. Questions are answered one after the other; the M3D
/// the robot builds is kept from one question to the next. Move-only.
class Session {
public:
  /// A session over the caller's robot (its interfaces must outlive the session).
  Session(base::Scene scene, execution::Robot robot, const SessionOptions& options = {});

  /// A session over a simulated robot in the world's ground truth: loads the scene
  /// (base::load_scene), the truth (sim::TrueWorld::load) and starts the robot. Throws the
  /// loaders' typed errors, InvalidArgument for invalid options, a start inside a wall or outside
  /// the map (`start`), a truth that does not overlap the map (`truth`); Cancelled.
  static Session simulated(const SimulatedSources& sources, const SessionOptions& options = {},
                           const Progress& progress = {});

  Session(Session&&) noexcept;
  Session& operator=(Session&&) noexcept;
  ~Session();

  /// Answers one question (or descriptor) with the closed loop; see execution::Executor::run. A
  /// question not parsed yet is parsed here, once, with its asker (base::parse_query with
  /// SessionOptions::parser); a parsed one (e.g. by the web API) is used as it is.
  execution::ExecutorResult ask(const base::Query& query, const execution::EventCallback& on_event = {},
                                const std::atomic<bool>* cancel = nullptr);
  /// ask() as an AskFunction (for serve::Server); the session must outlive it.
  AskFunction ask_function();

  const base::Scene& scene() const noexcept;
  execution::Executor& executor() noexcept;
  /// The robot the session drives.
  execution::Robot robot() noexcept;
  /// The simulated robot's detector (null for a caller's robot or SessionOptions::detector unset).
  sim::SimulationDetector* detector() noexcept;
  /// The simulation (null for a caller's robot): the true world, the last image with its labels.
  sim::Simulation* simulation() noexcept;
  const sim::Simulation* simulation() const noexcept;
  /// The truth files of a simulated session (empty for a caller's robot).
  const TruthFiles& truth_files() const noexcept;

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  explicit Session(std::unique_ptr<Impl> impl);
};

}  // namespace qaview::session
