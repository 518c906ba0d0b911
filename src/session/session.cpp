#include "qaview/session/session.hpp"

#include <algorithm>
#include <string>
#include <utility>

#include "qaview/core/error.hpp"
#include "qaview/core/stopwatch.hpp"
#include "qaview/world/geometry.hpp"

namespace qaview::session {
namespace {

namespace fs = std::filesystem;

/// The folder a manifest's defaults are taken from: the world manifest's, else the octomap's.
fs::path manifest_folder(const base::SceneSources& s) {
  const fs::path& anchor = !s.world.empty() ? s.world : s.octomap;
  return anchor.parent_path();
}

}  // namespace

Validation SessionOptions::validate() const {
  if (const std::string why = parser.validate(); !why.empty()) return invalid("parser", why);
  if (auto v = nested("executor", executor.validate())) return v;
  if (simulation)
    if (auto v = nested("simulation", simulation->validate())) return v;
  if (detector)
    if (auto v = nested("detector", detector->validate())) return v;
  if (start && !(std::isfinite(start->x) && std::isfinite(start->y) && std::isfinite(start->theta)))
    return invalid("start", "must be finite");
  return std::nullopt;
}

std::vector<execution::Pose2D> default_starts(const base::Scene& scene) {
  const auto& places = scene.topomap.places;
  if (places.empty()) throw InvalidArgument("start", "the topological map has no place to start at");
  std::vector<const topology::Place*> order;
  for (const auto& p : places) order.push_back(&p);
  const world::Location* reception = scene.world ? scene.world->semantics.find_location("reception") : nullptr;
  if (reception != nullptr && !reception->area.empty()) {
    const world::BoundingBox box = world::bounding_box(reception->area);
    const Eigen::Vector2d centre = 0.5 * (box.min + box.max);
    std::stable_sort(order.begin(), order.end(), [&](const topology::Place* a, const topology::Place* b) {
      return (a->position - centre).squaredNorm() < (b->position - centre).squaredNorm();
    });
  }
  std::vector<execution::Pose2D> starts;
  starts.reserve(order.size());
  for (const auto* p : order) starts.push_back({p->position.x(), p->position.y(), 0.0});
  return starts;
}

TruthFiles resolve_truth(const SimulatedSources& sources) {
  return sim::resolve_truth({sources.truth, sources.labels, sources.truth_json}, manifest_folder(sources.scene));
}

struct Session::Impl {
  std::unique_ptr<base::Scene> scene;  // the executor refers to it: kept at a fixed address
  std::unique_ptr<sim::Simulation> simulation;
  std::unique_ptr<sim::SimulationDetector> detector;
  std::optional<execution::Robot> robot;
  TruthFiles truth;
  double load_s = 0;  // loading the scene and the truth
  language::ParserOptions parser;
  execution::Executor executor;

  Impl(std::unique_ptr<base::Scene> s, const SessionOptions& options)
      : scene(std::move(s)), parser(options.parser), executor(*scene, options.executor) {}

  /// The question parsed once (where it arrives unparsed), then the closed loop.
  execution::ExecutorResult ask(const base::Query& query, const execution::EventCallback& on_event,
                                const std::atomic<bool>* cancel) {
    execution::ExecutorResult r = executor.run(base::parse_query(*scene, query, parser), *robot, on_event, cancel);
    r.timing.load_s = load_s;
    return r;
  }
};

Session::Session(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

Session::Session(base::Scene scene, execution::Robot robot, const SessionOptions& options) {
  throw_if_invalid(options.validate(), "SessionOptions");
  impl_ = std::make_unique<Impl>(std::make_unique<base::Scene>(std::move(scene)), options);
  impl_->robot.emplace(robot);
}

Session Session::simulated(const SimulatedSources& sources, const SessionOptions& options, const Progress& progress) {
  throw_if_invalid(options.validate(), "SessionOptions");
  if (sources.scene.world.empty())
    throw InvalidArgument("world", "a simulated robot needs a world (its map is where the robot drives)");
  const Stopwatch loading;
  const TruthFiles files = resolve_truth(sources);
  auto scene = std::make_unique<base::Scene>(base::load_scene(sources.scene, options.scene, progress));
  progress.throw_if_cancelled();
  auto truth = std::make_shared<const sim::TrueWorld>(sim::TrueWorld::load(files.truth, files.labels));
  const sim::SimulationOptions sim_options =
      options.simulation ? *options.simulation : sim::SimulationOptions::from_manifest(scene->world->manifest);
  auto impl = std::make_unique<Impl>(std::move(scene), options);
  if (options.start) {
    impl->simulation = std::make_unique<sim::Simulation>(*impl->scene->world, truth, *options.start, sim_options);
  } else {
    // The first default start where the robot fits in the truth (the simulation's own check).
    const auto starts = default_starts(*impl->scene);
    constexpr std::size_t kTries = 64;
    impl->simulation = sim::first_fitting_simulation(
        *impl->scene->world, truth, std::span(starts).first(std::min(starts.size(), kTries)), sim_options);
    if (!impl->simulation)
      throw InvalidArgument("start", "the robot fits in the truth at none of the " + std::to_string(kTries) +
                                         " places nearest the reception (give a start)");
  }
  impl->robot.emplace(impl->simulation->robot());
  if (options.detector) {
    impl->detector = std::make_unique<sim::SimulationDetector>(*impl->simulation, *options.detector);
    impl->robot->detector = impl->detector.get();
  }
  impl->truth = files;
  impl->load_s = loading.seconds();
  return Session(std::move(impl));
}

Session::Session(Session&&) noexcept = default;
Session& Session::operator=(Session&&) noexcept = default;
Session::~Session() = default;

execution::ExecutorResult Session::ask(const base::Query& query, const execution::EventCallback& on_event,
                                       const std::atomic<bool>* cancel) {
  return impl_->ask(query, on_event, cancel);
}

AskFunction Session::ask_function() {
  Impl* m = impl_.get();  // the session may move; its Impl stays where it is
  return [m](const base::Query& query, const execution::EventCallback& on_event, const std::atomic<bool>* cancel) {
    return m->ask(query, on_event, cancel);
  };
}

const base::Scene& Session::scene() const noexcept {
  return *impl_->scene;
}
execution::Executor& Session::executor() noexcept {
  return impl_->executor;
}
execution::Robot Session::robot() noexcept {
  return *impl_->robot;
}
sim::SimulationDetector* Session::detector() noexcept {
  return impl_->detector.get();
}
sim::Simulation* Session::simulation() noexcept {
  return impl_->simulation.get();
}
const sim::Simulation* Session::simulation() const noexcept {
  return impl_->simulation.get();
}
const TruthFiles& Session::truth_files() const noexcept {
  return impl_->truth;
}

}  // namespace qaview::session
