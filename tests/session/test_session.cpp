// A session answers questions on the example building by driving the simulated robot in its
// ground truth; its truth files, start and options are checked before any work.
#include <catch2/catch.hpp>

#include <fstream>

#include "example_world.hpp"
#include "qaview/core/error.hpp"
#include "qaview/execution/trace.hpp"
#include "qaview/session/session.hpp"

#include <nlohmann/json.hpp>

using namespace qaview;
using execution::ExecutorStatus;

namespace {

session::SimulatedSources example_sources() {
  session::SimulatedSources s;
  s.scene.world = test::example_world_dir() / "world.yaml";
  return s;
}

/// One session for the tests that only ask (loading takes a few seconds).
session::Session& example_session() {
  static session::Session s = session::Session::simulated(example_sources());
  return s;
}

/// The label instances the answer image shows with at least `min_pixels` pixels.
std::map<std::string, std::size_t> instances_seen(const session::Session& s, std::size_t min_pixels) {
  std::map<std::string, std::size_t> seen;
  const auto& frame = s.simulation()->last_capture();
  REQUIRE(frame);
  for (const auto& [id, n] : frame->labels.counts())
    if (n >= min_pixels && id != 0) seen[s.simulation()->truth().labels().instances()[id].name] = n;
  return seen;
}

}  // namespace

TEST_CASE("the truth files default to those beside the world", "[session]") {
  const auto files = session::resolve_truth(example_sources());
  CHECK(files.truth == test::example_world_dir() / "truth.bt");
  CHECK(files.truth_json == test::example_world_dir() / "truth.json");
  CHECK(files.labels == test::example_world_dir() / "truth.labels");
}

TEST_CASE("a missing truth or a foreign truth.json is refused before any work", "[session]") {
  test::TempDir dir;
  auto s = example_sources();
  s.truth = dir.path() / "none.bt";
  CHECK_THROWS_AS(session::resolve_truth(s), IoError);
  CHECK_THROWS_WITH(session::resolve_truth(s), Catch::Contains("none.bt"));
  s = example_sources();
  s.truth_json = dir.path() / "truth.json";
  std::ofstream(s.truth_json) << R"({"format": "qaview-ground-truth", "frame": "odom"})";
  CHECK_THROWS_AS(session::resolve_truth(s), FormatError);
  CHECK_THROWS_WITH(session::resolve_truth(s), Catch::Contains("key 'frame'"));
  std::ofstream(s.truth_json) << R"({"format": "something else", "frame": "map"})";
  CHECK_THROWS_WITH(session::resolve_truth(s), Catch::Contains("key 'format'"));
  std::ofstream(s.truth_json) << "{";
  CHECK_THROWS_AS(session::resolve_truth(s), FormatError);
}

TEST_CASE("the robot starts at the reception unless told otherwise", "[session]") {
  const auto& scene = example_session().scene();
  const auto starts = session::default_starts(scene);
  REQUIRE(starts.size() == scene.topomap.places.size());
  const auto* reception = scene.world->semantics.find_location("reception");
  REQUIRE(reception);
  const auto box = world::bounding_box(reception->area);
  const Eigen::Vector2d c = 0.5 * (box.min + box.max);
  for (std::size_t i = 1; i < starts.size(); ++i)
    CHECK((Eigen::Vector2d(starts[i].x, starts[i].y) - c).norm() >=
          (Eigen::Vector2d(starts[i - 1].x, starts[i - 1].y) - c).norm());
  // The robot starts at the first of them where it fits in the truth: near the reception.
  const auto at = example_session().robot().navigator.pose();
  CHECK(world::contains(reception->area, Eigen::Vector2d(at.x, at.y)));
  auto truth = std::make_shared<const sim::TrueWorld>(sim::TrueWorld::load(test::example_world_dir() / "truth.bt"));
  const auto options = sim::SimulationOptions::from_manifest(scene.world->manifest);
  for (const auto& s : starts) {
    if (s.x == at.x && s.y == at.y) break;
    CHECK_THROWS_WITH(sim::Simulation(*scene.world, truth, s, options), Catch::Contains("start"));
  }
}

TEST_CASE("a start inside a wall or invalid options are refused", "[session]") {
  session::SessionOptions o;
  o.start = execution::Pose2D{0.0, 0.0, 0.0};  // the building's outer wall corner
  CHECK_THROWS_WITH(session::Session::simulated(example_sources(), o), Catch::Contains("start"));
  o.start = execution::Pose2D{std::nan(""), 1.0, 0.0};
  CHECK_THROWS_WITH(session::Session::simulated(example_sources(), o), Catch::Contains("start"));
  o.start.reset();
  o.executor.hysteresis = -1;
  CHECK_THROWS_WITH(session::Session::simulated(example_sources(), o), Catch::Contains("executor.hysteresis"));
}

TEST_CASE("food in the kitchen: the robot drives there and the image shows the kitchen's food", "[session]") {
  auto& s = example_session();
  const auto r = s.ask(base::Query::ask("Is there food in the kitchen?"));
  REQUIRE(r.status == ExecutorStatus::Answered);
  REQUIRE(r.image);
  CHECK(r.image->image.width() > 0);
  REQUIRE(r.final_viewpoint);
  CHECK(r.descriptors.front().location == "kitchen");
  CHECK(r.descriptors.front().target == "food");
  CHECK(r.distance_m > 5.0);  // from the reception across the floor
  CHECK(r.timing.load_s > 0);
  // The default 2 Hz camera on the simulated clock: every frame rendered is integrated, none dropped.
  CHECK(r.timing.frames_dropped == 0);
  CHECK(r.timing.frames == s.simulation()->frames_rendered());
  CHECK(s.simulation()->frames_dropped() == 0);
  // The single-view answer's timing is the run's up to its image.
  REQUIRE(r.single_view);
  CHECK(r.single_view->timing.frames <= r.timing.frames);
  CHECK(r.single_view->timing.frames_dropped == 0);
  CHECK(r.single_view->timing.max_frame_lag_s <= r.timing.max_frame_lag_s);
  // The robot stands where it may go: a public location.
  const auto& semantics = s.scene().world->semantics;
  const Eigen::Vector2d at(r.final_viewpoint->x, r.final_viewpoint->y);
  for (const auto& l : semantics.locations)
    if (world::contains(l.area, at)) CHECK(l.accessible);
  // What the image shows: the truth's labels of the captured frame include the kitchen's counter
  // or table (the food sits on them).
  bool kitchen_furniture = false;
  for (const auto& [name, n] : instances_seen(s, 40))
    if (name.find("kitchen") != std::string::npos) kitchen_furniture = true;
  CHECK(kitchen_furniture);
  // The trace carries what the issue asks for.
  const auto j = nlohmann::json::parse(execution::to_json(r));
  for (const char* key :
       {"status", "question", "descriptor", "final_viewpoint", "sim_time_s", "distance_m", "steps", "timing"})
    CHECK(j.contains(key));
  CHECK(j["status"] == "answered");
  CHECK(j["descriptor"]["location"] == "kitchen");
  // With the default (noisy) detector the robot looks until sure: the true food stands on the
  // kitchen table, behind the first view of the counter, and the answer is yes with an image
  // that shows it. Checked on the truth's labels rendered again at the decisive image's pose
  // (not on the detector's word): >= 40 pixels of a food instance, its box inside the frame.
  CHECK(j["verdict"] == "yes");
  REQUIRE(r.verdict.verdict == execution::Verdict::Yes);
  REQUIRE(r.verdict.decisive >= 0);
  const auto& decisive = r.verdict.evidence.at(static_cast<std::size_t>(r.verdict.decisive));
  const sim::RgbFrame frame = s.simulation()->rgb_camera().render(decisive.image.pose, decisive.image.stamp);
  const auto& labels = s.simulation()->truth().labels();
  std::size_t food = 0;
  int x0 = frame.labels.width, x1 = -1, y0 = frame.labels.height, y1 = -1;
  for (int y = 0; y < frame.labels.height; ++y)
    for (int x = 0; x < frame.labels.width; ++x) {
      const auto id = frame.labels.instance[static_cast<std::size_t>(y) * frame.labels.width + x];
      if (id == 0 || labels.class_name_of(id) != "food") continue;
      ++food;
      x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
    }
  CHECK(food >= 40);
  CHECK(x0 > 0);
  CHECK(y0 > 0);
  CHECK(x1 < frame.labels.width - 1);
  CHECK(y1 < frame.labels.height - 1);
  CHECK(r.verdict.evidence.size() >= 2);  // the first view (the counter) did not show it
}

TEST_CASE("a question that is not one is a status, not an error", "[session]") {
  const auto r = example_session().ask(base::Query::ask("Please open the door."));
  CHECK(r.status == ExecutorStatus::NotAQuestion);
  CHECK_FALSE(r.image);
}

TEST_CASE("an asker's 'my office' is the asker's office: the question is parsed once, with its asker", "[session]") {
  session::SessionOptions o;
  o.executor.max_time_s = 5;  // the descriptors and the first goal are what is checked
  auto s = session::Session::simulated(example_sources(), o);
  const auto r = s.ask(base::Query::ask("Is my office empty?", "Michael Chung"));
  INFO(r.message);
  CHECK(r.status != ExecutorStatus::NotAQuestion);
  REQUIRE(r.parse);
  CHECK(r.parse->asker == "Michael Chung");
  REQUIRE_FALSE(r.descriptors.empty());
  CHECK(r.descriptors.front().location == "cse101");
  CHECK(r.descriptors.front().target == "empty");
  // Without an asker the same words are no question one viewpoint can answer.
  CHECK(s.ask(base::Query::ask("Is my office empty?")).status == ExecutorStatus::NotAQuestion);
}

TEST_CASE("the same seed gives the same run", "[session]") {
  session::SessionOptions o;
  o.start = execution::Pose2D{21.0, 5.5, 0.0};
  o.executor.max_time_s = 25;  // some 50 depth frames, goals and re-estimations: enough to differ
  auto a = session::Session::simulated(example_sources(), o);
  auto b = session::Session::simulated(example_sources(), o);
  const auto q = base::Query::about({"mail_room", "mail"});
  const auto ra = a.ask(q), rb = b.ask(q);
  REQUIRE(ra.final_viewpoint);
  REQUIRE(rb.final_viewpoint);
  CHECK(ra.status == rb.status);
  CHECK(ra.final_viewpoint->viewpoint_id == rb.final_viewpoint->viewpoint_id);
  CHECK(ra.final_viewpoint->score == rb.final_viewpoint->score);
  CHECK(ra.path.size() == rb.path.size());
  CHECK(ra.distance_m == rb.distance_m);
  CHECK(ra.steps.size() == rb.steps.size());
  CHECK(ra.steps.size() > 10);
  for (std::size_t i = 0; i < std::min(ra.steps.size(), rb.steps.size()); ++i) {
    INFO("step " << i);
    CHECK(ra.steps[i].time == rb.steps[i].time);
    CHECK(ra.steps[i].pose.x == rb.steps[i].pose.x);
    CHECK(ra.steps[i].pose.y == rb.steps[i].pose.y);
    CHECK(ra.steps[i].best_viewpoint_id == rb.steps[i].best_viewpoint_id);
    CHECK(ra.steps[i].best_score == rb.steps[i].best_score);
    CHECK(ra.steps[i].cause == rb.steps[i].cause);
  }
}

TEST_CASE("a session drives a caller's robot through its interfaces", "[session]") {
  // The caller's robot here is a simulation the caller built; the session sees only the interfaces.
  base::SceneSources in;
  in.world = test::example_world_dir() / "world.yaml";
  base::Scene scene = base::load_scene(in);
  auto truth = std::make_shared<const sim::TrueWorld>(sim::TrueWorld::load(test::example_world_dir() / "truth.bt"));
  sim::Simulation robot(*scene.world, truth, {21.0, 5.5, 0.0},
                        sim::SimulationOptions::from_manifest(scene.world->manifest));
  session::Session s(std::move(scene), robot.robot());
  CHECK(s.simulation() == nullptr);
  CHECK(s.truth_files().truth.empty());
  const auto r = s.ask(base::Query::about({"mail_room", "mail"}));
  CHECK(r.status == ExecutorStatus::Answered);
  CHECK(robot.last_capture());  // the image came from the caller's camera
  CHECK(robot.now() == Approx(r.sim_time_s).margin(1.0));
}
