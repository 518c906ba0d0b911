#include "qaview/experiment/trial.hpp"

#include <algorithm>
#include <memory>
#include <unordered_map>

#include "qaview/base/scene_field.hpp"
#include "qaview/core/error.hpp"
#include "qaview/core/stopwatch.hpp"
#include "qaview/execution/trace.hpp"
#include "qaview/experiment/nearest.hpp"
#include "qaview/sim/simulation.hpp"
#include "qaview/visibility/viewpoint_scorer.hpp"
#include "qaview/world/geometry.hpp"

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

std::unique_ptr<sim::Simulation> start_simulation(const base::Scene& scene, std::shared_ptr<const sim::TrueWorld> truth,
                                                  const Trial& trial, const sim::SimulationOptions& options) {
  if (trial.start) return std::make_unique<sim::Simulation>(*scene.world, truth, *trial.start, options);
  // As session::Session::simulated: the first default start where the robot fits in the truth.
  const auto starts = session::default_starts(scene);
  if (auto s = sim::first_fitting_simulation(
          *scene.world, truth, std::span(starts).first(std::min<std::size_t>(starts.size(), 64)), options))
    return s;
  throw InvalidArgument("start", "the robot fits in the truth at none of the places nearest the reception");
}

/// The oracle's goals: every viewpoint outside `accessible: false` locations, ranked by what the
/// judge rewards scored on the true world (full knowledge) — the true targets' voxels when the
/// answer is "yes", the target's prior over the true occupied voxels when it is "no" — those
/// that see any of it, best first.
std::vector<topology::Viewpoint> oracle_goals(const Trial& trial, const TrialWorld& w, const TrialOptions& options) {
  const base::Scene& scene = w.prior;
  const world::Location* location = scene.find_location(trial.judged.location);
  if (!location) throw InvalidArgument("judged", "no location '" + trial.judged.location + "' in the scene");
  const world::BoundingBox area = world::bounding_box(location->area);
  // The location's columns, a map cell wider (a voxel over an edge cell has its centre there).
  const double margin = scene.map.geometry().resolution + w.truth->resolution();
  world::Box3 columns;
  columns.min = {area.min.x() - margin, area.min.y() - margin, -1e4};
  columns.max = {area.max.x() + margin, area.max.y() + margin, 1e4};
  world::InformationField field;
  if (trial.truth_yes) {
    w.truth->voxels().for_each_occupied_in(columns, [&](const octomap::OcTreeKey& key, const Eigen::Vector3d&) {
      const sim::InstanceId id = w.truth->instance_at(key);
      if (std::find(w.targets.begin(), w.targets.end(), id) != w.targets.end()) field.voxels.push_back({key, 1.0});
    });
    std::sort(
        field.voxels.begin(), field.voxels.end(),
        [](const world::WeightedVoxel& a, const world::WeightedVoxel& b) { return world::key_less(a.key, b.key); });
    field.total_weight = static_cast<double>(field.voxels.size());
  } else {
    field = w.true_field;
  }
  if (field.voxels.empty()) return {};
  visibility::ScorerOptions scorer_options = options.session.executor.live.scorer;
  scorer_options.interest = {columns};
  const auto viewpoints = scene.topomap.viewpoints();
  visibility::ViewpointScorer scorer(w.truth->voxels(), viewpoints, scene.camera, scorer_options);
  if (!options.session.executor.live.allow_inaccessible && scene.world)
    for (const auto& v : viewpoints)
      if (!scene.world->semantics.accessible_at({v.x, v.y})) scorer.set_reachable(v.id, false);
  std::unordered_map<int, const topology::Viewpoint*> by_id;
  for (const auto& v : viewpoints) by_id[v.id] = &v;
  std::vector<topology::Viewpoint> goals;
  for (const auto& s : scorer.score(field).ranked)
    if (s.reachable && s.score > 0) goals.push_back(*by_id.at(s.viewpoint_id));
  return goals;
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
  TrialWorld w{base::load_scene(sources_of(trial).scene, options.session.scene),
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
  w.prior_field = base::scene_field(w.prior, w.prior.voxels, trial.judged);
  w.true_field = base::scene_field(w.prior, w.truth->voxels(), trial.judged);
  w.load_s = wall.seconds();
  return w;
}

MethodOutcome run_method(const Trial& trial, const TrialWorld& world, Method method, const TrialOptions& options,
                         const std::atomic<bool>* cancel) {
  throw_if_invalid(options.validate(), "TrialOptions");
  const Stopwatch wall;
  MethodOutcome out;
  out.method = method;
  const base::Scene& scene = world.prior;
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
  } else if (method == Method::Oracle) {
    const auto goals = oracle_goals(trial, world, options);
    out.result = drive_to_first_reached(goals, driven, options.nearest, cancel);
  } else {
    execution::Executor executor(scene, executor_options);
    out.result = executor.run(base::parse_query(scene, trial.query, options.session.parser), driven, {}, cancel);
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
  const TrialWorld world = load_trial_world(trial, options);  // validates the options
  MethodOutcome out = run_method(trial, world, method, options, cancel);
  out.wall_s += world.load_s;
  out.result.timing.load_s = world.load_s;
  return out;
}

}  // namespace qaview::experiment
