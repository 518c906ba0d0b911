#include "qaview/session/session.hpp"

#include <algorithm>
#include <string>
#include <utility>

#include <nlohmann/json.hpp>

#include "core/detail/text_input.hpp"
#include "qaview/core/error.hpp"
#include "qaview/core/stopwatch.hpp"
#include "qaview/world/geometry.hpp"

namespace qaview::session {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

/// The folder a manifest's defaults are taken from: the world manifest's, else the octomap's.
fs::path base_folder(const pipeline::SceneSources& s) {
  const fs::path& anchor = !s.world.empty() ? s.world : s.octomap;
  return anchor.parent_path();
}

/// The labels path truth.json names (relative to it), or empty when it names none; checks the
/// file's format and frame.
fs::path labels_named_by(const fs::path& truth_json) {
  const std::string text = qaview::detail::read_text_file(truth_json);
  json j;
  try {
    j = json::parse(text);
  } catch (const json::parse_error& e) {
    throw FormatError(truth_json.string(), "byte " + std::to_string(e.byte), "invalid JSON");
  }
  if (!j.is_object()) throw FormatError(truth_json.string(), "document", "must be a JSON object");
  const auto text_at = [&](const char* key) -> std::string {
    const auto it = j.find(key);
    if (it == j.end()) return {};
    if (!it->is_string()) throw FormatError(truth_json.string(), std::string("key '") + key + "'", "must be a string");
    return it->get<std::string>();
  };
  if (text_at("format") != "qaview-ground-truth")
    throw FormatError(truth_json.string(), "key 'format'", "must be \"qaview-ground-truth\"");
  if (const std::string frame = text_at("frame"); frame != "map")
    throw FormatError(truth_json.string(), "key 'frame'",
                      "must be \"map\" (the world's map frame), not \"" + frame + "\"");
  const std::string labels = text_at("labels");
  return labels.empty() ? fs::path{} : truth_json.parent_path() / labels;
}

}  // namespace

Validation SessionOptions::validate() const {
  if (auto v = nested("executor", executor.validate())) return v;
  if (simulation)
    if (auto v = nested("simulation", simulation->validate())) return v;
  if (start && !(std::isfinite(start->x) && std::isfinite(start->y) && std::isfinite(start->theta)))
    return invalid("start", "must be finite");
  return std::nullopt;
}

std::vector<execution::Pose2D> default_starts(const pipeline::Scene& scene) {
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
  TruthFiles f;
  f.truth = sources.truth.empty() ? base_folder(sources.scene) / "truth.bt" : sources.truth;
  if (!fs::is_regular_file(f.truth))
    throw IoError(f.truth.string(), sources.truth.empty() ? "no ground truth beside the world (give --truth)"
                                                          : "the ground truth does not exist or is not a regular file");
  f.truth_json = sources.truth_json;
  if (f.truth_json.empty()) {
    const fs::path beside = f.truth.parent_path() / "truth.json";
    if (fs::is_regular_file(beside)) f.truth_json = beside;
  }
  f.labels = sources.labels;
  if (f.labels.empty() && !f.truth_json.empty())
    f.labels = labels_named_by(f.truth_json);
  else if (!f.truth_json.empty())
    (void)labels_named_by(f.truth_json);  // still check its format
  if (f.labels.empty()) {
    const fs::path sidecar = sim::TrueWorld::sidecar_labels_path(f.truth);
    if (fs::is_regular_file(sidecar)) f.labels = sidecar;
  }
  return f;
}

struct Session::Impl {
  std::unique_ptr<pipeline::Scene> scene;  // the executor refers to it: kept at a fixed address
  std::unique_ptr<sim::Simulation> simulation;
  std::optional<execution::Robot> robot;
  TruthFiles truth;
  double load_s = 0;  // loading the scene and the truth
  execution::Executor executor;

  Impl(std::unique_ptr<pipeline::Scene> s, const execution::ExecutorOptions& options)
      : scene(std::move(s)), executor(*scene, options) {}
};

Session::Session(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

Session::Session(pipeline::Scene scene, execution::Robot robot, const SessionOptions& options) {
  throw_if_invalid(options.validate(), "SessionOptions");
  impl_ = std::make_unique<Impl>(std::make_unique<pipeline::Scene>(std::move(scene)), options.executor);
  impl_->robot.emplace(robot);
}

Session Session::simulated(const SimulatedSources& sources, const SessionOptions& options, const Progress& progress) {
  throw_if_invalid(options.validate(), "SessionOptions");
  if (sources.scene.world.empty())
    throw InvalidArgument("world", "a simulated robot needs a world (its map is where the robot drives)");
  const Stopwatch loading;
  const TruthFiles files = resolve_truth(sources);
  auto scene = std::make_unique<pipeline::Scene>(pipeline::load_scene(sources.scene, options.scene, progress));
  progress.throw_if_cancelled();
  auto truth = std::make_shared<const sim::TrueWorld>(sim::TrueWorld::load(files.truth, files.labels));
  const sim::SimulationOptions sim_options =
      options.simulation ? *options.simulation : sim::SimulationOptions::from_manifest(scene->world->manifest);
  auto impl = std::make_unique<Impl>(std::move(scene), options.executor);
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
  impl->truth = files;
  impl->load_s = loading.seconds();
  return Session(std::move(impl));
}

Session::Session(Session&&) noexcept = default;
Session& Session::operator=(Session&&) noexcept = default;
Session::~Session() = default;

execution::ExecutorResult Session::ask(const pipeline::Query& query, const execution::EventCallback& on_event,
                                       const std::atomic<bool>* cancel) {
  execution::ExecutorResult r = impl_->executor.run(query, *impl_->robot, on_event, cancel);
  r.timing.load_s = impl_->load_s;
  return r;
}

const pipeline::Scene& Session::scene() const noexcept {
  return *impl_->scene;
}
execution::Executor& Session::executor() noexcept {
  return impl_->executor;
}
execution::Robot Session::robot() noexcept {
  return *impl_->robot;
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
