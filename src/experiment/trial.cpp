#include "qaview/experiment/trial.hpp"

#include <memory>

#include "qaview/core/error.hpp"
#include "qaview/core/stopwatch.hpp"
#include "qaview/execution/trace.hpp"
#include "qaview/experiment/nearest.hpp"
#include "qaview/sim/simulation.hpp"

namespace qaview::experiment {

namespace {

/// A depth sensor that never delivers a frame: M3D stays as it started.
class NoDepth final : public execution::DepthSensor {
public:
  std::optional<execution::DepthFrame> poll() override { return std::nullopt; }
};

session::SimulatedSources sources_of(const Trial& trial) {
  session::SimulatedSources s;
  s.scene.world = trial.world;
  s.scene.topomap = trial.topomap;
  return s;
}

std::unique_ptr<sim::Simulation> start_simulation(const pipeline::Scene& scene,
                                                  std::shared_ptr<const sim::TrueWorld> truth, const Trial& trial,
                                                  const sim::SimulationOptions& options) {
  if (trial.start) return std::make_unique<sim::Simulation>(*scene.world, truth, *trial.start, options);
  // As session::Session::simulated: the first default start where the robot fits in the truth.
  const auto starts = session::default_starts(scene);
  for (std::size_t i = 0; i < starts.size() && i < 64; ++i) {
    try {
      return std::make_unique<sim::Simulation>(*scene.world, truth, starts[i], options);
    } catch (const InvalidArgument& e) {
      if (e.parameter() != "start") throw;
    }
  }
  throw InvalidArgument("start", "the robot fits in the truth at none of the places nearest the reception");
}

}  // namespace

std::string to_string(Method method) {
  switch (method) {
    case Method::Qaview:
      return "qaview";
    case Method::PriorOnly:
      return "prior_only";
    case Method::Nearest:
      return "nearest";
    case Method::Oracle:
      return "oracle";
  }
  return "unknown";
}

std::vector<Method> all_methods() {
  return {Method::Qaview, Method::PriorOnly, Method::Nearest, Method::Oracle};
}

Validation TrialOptions::validate() const {
  if (auto v = session.validate()) return nested("session", std::move(v));
  if (auto v = judge.validate()) return nested("judge", std::move(v));
  if (auto v = nearest.validate()) return nested("nearest", std::move(v));
  return std::nullopt;
}

TrialWorld load_trial_world(const Trial& trial, const TrialOptions& options) {
  throw_if_invalid(options.validate(), "TrialOptions");
  if (trial.world.empty()) throw InvalidArgument("world", "a trial needs a world");
  const Stopwatch wall;
  const auto files = session::resolve_truth(sources_of(trial));
  TrialWorld w{pipeline::load_scene(sources_of(trial).scene, options.session.scene),
               std::make_shared<const sim::TrueWorld>(sim::TrueWorld::load(files.truth, files.labels)),
               {},
               {},
               {},
               0};
  for (const auto& name : trial.targets) {
    const auto id = w.truth->labels().find_instance(name);
    if (!id) throw InvalidArgument("targets", "no label instance '" + name + "' in " + files.labels.string());
    w.targets.push_back(*id);
  }
  w.prior_field = pipeline::scene_field(w.prior, w.prior.voxels, trial.judged);
  w.true_field = pipeline::scene_field(w.prior, w.truth->voxels(), trial.judged);
  w.load_s = wall.seconds();
  return w;
}

MethodOutcome run_method(const Trial& trial, const TrialWorld& world, Method method, const TrialOptions& options,
                         const std::atomic<bool>* cancel) {
  throw_if_invalid(options.validate(), "TrialOptions");
  const Stopwatch wall;
  MethodOutcome out;
  out.method = method;
  const pipeline::Scene& scene = world.prior;
  const auto sim_options = options.session.simulation ? *options.session.simulation
                                                      : sim::SimulationOptions::from_manifest(scene.world->manifest);
  auto simulation = start_simulation(scene, world.truth, trial, sim_options);
  NoDepth no_depth;
  auto robot = simulation->robot();
  execution::ExecutorOptions executor_options = options.session.executor;
  if (method != Method::Qaview) executor_options.settle_frames = 0;  // no frames arrive
  execution::Robot driven{robot.navigator, method == Method::Qaview ? robot.depth : no_depth, robot.camera,
                          robot.clock};
  if (method == Method::Nearest) {
    out.result = drive_to_nearest(scene, trial.judged.location, driven, options.nearest, cancel);
  } else {
    // The oracle scores the true world: full knowledge, nothing to discover.
    execution::Executor executor(scene, method == Method::Oracle ? world.truth->voxels() : scene.voxels,
                                 executor_options);
    out.result = executor.run(trial.query, driven, {}, cancel);
    if (options.figure && out.result.status != execution::ExecutorStatus::NotAQuestion)
      out.figure = execution::run_figure(scene, out.result);
  }
  if (out.result.answered() && simulation->last_capture()) out.frame = *simulation->last_capture();
  out.verdict.truth_yes = trial.truth_yes;
  if (out.frame)
    out.verdict = judge(*out.frame, trial.truth_yes, world.targets, world.prior_field, world.true_field,
                        world.truth->resolution(), options.judge);
  out.wall_s = wall.seconds();
  return out;
}

MethodOutcome run_method(const Trial& trial, Method method, const TrialOptions& options,
                         const std::atomic<bool>* cancel) {
  throw_if_invalid(options.validate(), "TrialOptions");
  const TrialWorld world = load_trial_world(trial, options);
  MethodOutcome out = run_method(trial, world, method, options, cancel);
  out.wall_s += world.load_s;
  out.result.timing.load_s = world.load_s;
  return out;
}

}  // namespace qaview::experiment
