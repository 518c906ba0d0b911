#include "qaview/experiment/trial.hpp"

#include <algorithm>
#include <memory>
#include <unordered_map>
#include <unordered_set>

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

/// The location's columns, a map cell wider (a voxel over an edge cell has its centre there).
world::Box3 location_columns(const base::Scene& scene, const sim::TrueWorld& truth, const world::Descriptor& judged) {
  const world::Location* location = scene.find_location(judged.location);
  if (!location) throw InvalidArgument("judged", "no location '" + judged.location + "' in the scene");
  const world::BoundingBox area = world::bounding_box(location->area);
  const double margin = scene.map.geometry().resolution + truth.resolution();
  world::Box3 columns;
  columns.min = {area.min.x() - margin, area.min.y() - margin, -1e4};
  columns.max = {area.max.x() + margin, area.max.y() + margin, 1e4};
  return columns;
}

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
  const world::Box3 columns = location_columns(scene, *w.truth, trial.judged);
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

/// The prior field's columns that the rays of the viewpoints outside `accessible: false`
/// locations reach in the true world; `best_view_mass` the most prior mass one of them sees.
std::vector<std::uint32_t> reachable_columns(const Trial& trial, const TrialWorld& w, const TrialOptions& options,
                                             double& best_view_mass) {
  const base::Scene& scene = w.prior;
  std::unordered_set<std::uint32_t> field_columns;
  for (const auto& v : w.prior_field.voxels) field_columns.insert(column_of(v.key));
  if (field_columns.empty()) return {};
  visibility::ScorerOptions scorer_options = options.session.executor.live.scorer;
  scorer_options.interest = {location_columns(scene, *w.truth, trial.judged)};
  std::vector<topology::Viewpoint> accessible;
  for (const auto& v : scene.topomap.viewpoints())
    if (options.session.executor.live.allow_inaccessible || !scene.world ||
        scene.world->semantics.accessible_at({v.x, v.y}))
      accessible.push_back(v);
  visibility::ViewpointScorer scorer(w.truth->voxels(), accessible, scene.camera, scorer_options);
  scorer.build_index();
  std::unordered_set<std::uint32_t> seen;
  for (std::size_t i = 0; i < accessible.size(); ++i) {
    std::vector<std::uint32_t> view;
    for (const auto& key : scorer.visible_voxels(i))
      if (field_columns.count(column_of(key))) view.push_back(column_of(key));
    std::sort(view.begin(), view.end());
    view.erase(std::unique(view.begin(), view.end()), view.end());
    best_view_mass = std::max(best_view_mass, column_mass_fraction(w.prior_field, view));
    seen.insert(view.begin(), view.end());
  }
  std::vector<std::uint32_t> out(seen.begin(), seen.end());
  std::sort(out.begin(), out.end());
  return out;
}

/// The verdict of a single-view method: the noisy detector, run once on its image, finding the
/// judged target is "yes", else "no"; no image: cannot tell.
execution::Verdict single_view_verdict(const Trial& trial, sim::Simulation& simulation, const MethodOutcome& out,
                                       const TrialOptions& options) {
  if (!out.result.answered() || !out.result.image) return execution::Verdict::CannotTell;
  sim::LabelDetectorOptions o = options.session.detector.value_or(sim::LabelDetectorOptions{});
  o.seed = trial.seed;
  sim::SimulationDetector detector(simulation, o);
  const std::vector<std::string> known = detector.targets();
  const auto found = execution::sanitize_detections(*out.result.image, detector.detect(*out.result.image), known);
  for (const auto& d : found.kept)
    if (d.target == trial.judged.target) return execution::Verdict::Yes;
  return execution::Verdict::No;
}

/// Judges a method's verdict and images against the truth (VerdictOutcome).
VerdictOutcome judge_answer(const Trial& trial, const TrialWorld& w, const sim::Simulation& simulation,
                            const MethodOutcome& out, execution::Verdict verdict, const TrialOptions& options) {
  VerdictOutcome a;
  a.verdict = verdict;
  a.correct = verdict == (trial.truth_yes ? execution::Verdict::Yes : execution::Verdict::No);
  if (verdict == execution::Verdict::CannotTell || verdict == execution::Verdict::NotChecked)
    a.cause = execution::to_string(out.result.status) + ": " +
              (out.result.verdict.reason.empty() ? out.result.message : out.result.verdict.reason);
  // The method's images: every evidence image of look-until-sure, else the one answer image.
  std::vector<const execution::CameraImage*> images;
  for (const auto& e : out.result.verdict.evidence) images.push_back(&e.image);
  if (images.empty() && out.result.answered() && out.result.image) images.push_back(&*out.result.image);
  a.images = images.size();
  if (trial.truth_yes) {
    if (out.frame) {
      const TargetInView t = target_in_view(*out.frame, w.targets);
      a.target_pixels = t.pixels;
      a.target_inside = t.inside;
      a.decisive = t.pixels >= options.judge.min_target_pixels && t.inside;
    }
    return a;
  }
  std::vector<std::uint32_t> shown;
  for (const auto* image : images) {
    const sim::RgbFrame frame = simulation.rgb_camera().render(image->pose, image->stamp);
    const auto c = shown_columns(frame, w.prior_field, w.truth->resolution(), options.judge);
    shown.insert(shown.end(), c.begin(), c.end());
  }
  std::sort(shown.begin(), shown.end());
  shown.erase(std::unique(shown.begin(), shown.end()), shown.end());
  const double mass = column_mass_fraction(w.prior_field, shown);
  a.union_shown = w.reachable_mass > 0 ? std::min(1.0, mass / w.reachable_mass) : 0.0;
  a.decisive = w.reachable_mass > 0 && a.union_shown >= options.union_fraction;
  return a;
}

/// The judge's verdict on the answer frame, the method's yes / no / cannot tell (its own with a
/// detector, else single_view_verdict()) and how decisive its images are.
void judge_outcome(const Trial& trial, const TrialWorld& world, sim::Simulation& simulation, MethodOutcome& out,
                   bool own_verdict, const TrialOptions& options) {
  out.verdict.truth_yes = trial.truth_yes;
  if (out.frame)
    out.verdict = judge(*out.frame, trial.truth_yes, world.targets, world.prior_field, world.true_field,
                        world.truth->resolution(), options.judge);
  const execution::Verdict verdict =
      own_verdict ? out.result.verdict.verdict : single_view_verdict(trial, simulation, out, options);
  out.answer = judge_answer(trial, world, simulation, out, verdict, options);
}

}  // namespace

std::string to_string(Method method) {
  switch (method) {
    case Method::Qaview:
      return "qaview";
    case Method::QaviewSure:
      return "qaview_sure";
    case Method::QaviewSureExact:
      return "qaview_sure_exact";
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
  return {Method::Qaview,    Method::QaviewSure, Method::QaviewSureExact,
          Method::PriorOnly, Method::Nearest,    Method::Oracle};
}

Validation TrialOptions::validate() const {
  if (auto v = session.validate()) return nested("session", std::move(v));
  if (auto v = judge.validate()) return nested("judge", std::move(v));
  if (!(union_fraction > 0 && union_fraction <= 1)) return invalid("union_fraction", "must be in (0, 1]");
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
               {},
               0,
               0,
               0};
  for (const auto& name : trial.targets) {
    const auto id = w.truth->labels().find_instance(name);
    if (!id) throw InvalidArgument("targets", "no label instance '" + name + "' in " + files.labels.string());
    w.targets.push_back(*id);
  }
  w.prior_field = base::scene_field(w.prior, w.prior.voxels, trial.judged);
  w.true_field = base::scene_field(w.prior, w.truth->voxels(), trial.judged);
  w.reachable_columns = reachable_columns(trial, w, options, w.best_view_mass);
  w.reachable_mass = column_mass_fraction(w.prior_field, w.reachable_columns);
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
  const bool loop = method == Method::Qaview || method == Method::QaviewSure || method == Method::QaviewSureExact;
  execution::ExecutorOptions executor_options = options.session.executor;
  if (!loop) executor_options.settle_frames = 0;  // no frames arrive
  execution::Robot driven{robot.navigator, loop ? robot.depth : no_depth, robot.camera, robot.clock};
  std::optional<sim::SimulationDetector> detector;
  if (method == Method::QaviewSure || method == Method::QaviewSureExact) {
    sim::LabelDetectorOptions o = method == Method::QaviewSureExact
                                      ? sim::LabelDetectorOptions::exact()
                                      : options.session.detector.value_or(sim::LabelDetectorOptions{});
    o.seed = trial.seed;
    detector.emplace(*simulation, o);
    driven.detector = &*detector;
  }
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
  // The answer image's frame with its labels: the last capture, or (look-until-sure) the
  // decisive evidence image rendered again at its pose (the truth never changes).
  if (out.result.answered() && out.result.image) {
    if (detector)
      out.frame = simulation->rgb_camera().render(out.result.image->pose, out.result.image->stamp);
    else if (simulation->last_capture())
      out.frame = *simulation->last_capture();
  }
  judge_outcome(trial, world, *simulation, out, detector.has_value(), options);
  out.wall_s = wall.seconds();
  return out;
}

MethodOutcome single_view_outcome(const Trial& trial, const TrialWorld& world, const MethodOutcome& sure,
                                  const TrialOptions& options) {
  throw_if_invalid(options.validate(), "TrialOptions");
  if (!sure.result.single_view || !sure.result.single_view->image)
    throw InvalidArgument("sure", "not a look-until-sure run that took an image (no single_view)");
  const Stopwatch wall;
  MethodOutcome out;
  out.method = Method::Qaview;
  out.result = *sure.result.single_view;
  const base::Scene& scene = world.prior;
  const auto sim_options = options.session.simulation ? *options.session.simulation
                                                      : sim::SimulationOptions::from_manifest(scene.world->manifest);
  auto simulation = start_simulation(scene, world.truth, trial, sim_options);
  out.frame = simulation->rgb_camera().render(out.result.image->pose, out.result.image->stamp);
  judge_outcome(trial, world, *simulation, out, false, options);
  if (options.figure) out.figure = execution::run_figure(scene, out.result);
  out.wall_s = out.result.timing.wall_s + wall.seconds();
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
