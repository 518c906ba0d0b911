// The closed loop's logic on a robot double in the example building's true world: it answers,
// its scores after every frame equal a from-scratch score, and navigation failures, a silent
// navigator, cancel, bad sensor data and questions it cannot answer end with the right status.
#include <catch2/catch.hpp>

#include <atomic>

#include "example_scene.hpp"
#include "example_truth.hpp"
#include "fake_robot.hpp"
#include "qaview/core/error.hpp"
#include "qaview/execution/executor.hpp"
#include "qaview/execution/live_scorer.hpp"
#include "qaview/execution/trace.hpp"

#include <nlohmann/json.hpp>

using namespace qaview;
using execution::ExecutorStatus;
using test::example_scene;

namespace {

using test::example_truth;
using test::kReceptionStart;

execution::ExecutorOptions quick() {
  execution::ExecutorOptions o;
  o.max_time_s = 300;
  return o;
}

void check_equal(const visibility::ScoreResult& live, const visibility::ScoreResult& fresh) {
  REQUIRE(live.ranked.size() == fresh.ranked.size());
  std::map<int, double> by_id;
  for (const auto& v : fresh.ranked) by_id[v.viewpoint_id] = v.score;
  for (const auto& v : live.ranked) REQUIRE(v.score == by_id.at(v.viewpoint_id));  // bit-identical
  REQUIRE(live.best.has_value() == fresh.best.has_value());
  if (live.best) CHECK(live.best->viewpoint_id == fresh.best->viewpoint_id);
}

/// A depth sensor faster than the loop: every `period` seconds of the robot's clock it delivers
/// a burst of frames seen from where the robot is, stamped `lags` seconds before the poll that
/// finds them (oldest first), as a camera whose frames waited in a driver's queue.
struct BurstySensor final : execution::DepthSensor {
  BurstySensor(test::FakeRobot& r, std::vector<double> frame_lags) : robot(r), lags(std::move(frame_lags)) {}
  std::optional<execution::DepthFrame> poll() override {
    if (pending.empty() && robot.time + 1e-9 >= next_burst) {
      for (const double lag : lags) {
        auto f = robot.capture_depth();
        f.stamp = robot.time - lag;
        pending.push_back(std::move(f));
      }
      next_burst += period;
    }
    if (pending.empty()) return std::nullopt;
    auto f = std::move(pending.front());
    pending.erase(pending.begin());
    ++delivered;
    return f;
  }
  test::FakeRobot& robot;
  std::vector<double> lags;
  double period = 0.5, next_burst = 0;
  std::vector<execution::DepthFrame> pending;
  std::size_t delivered = 0;
};

}  // namespace

TEST_CASE("a sensor faster than the loop: frames too old are dropped and counted, the newest always integrated") {
  test::FakeRobot robot(example_truth(), kReceptionStart);
  // Four frames per burst, 0.9 s to 0 s old: with max_frame_lag_s 0.25 the two oldest are dropped.
  BurstySensor sensor(robot, {0.9, 0.6, 0.2, 0.0});
  execution::ExecutorOptions o = quick();
  REQUIRE(o.max_frame_lag_s == 0.25);  // the default
  execution::Executor executor(example_scene(), o);
  struct Integrated {
    double time, lag;
    std::string message;
  };
  std::vector<Integrated> integrated;
  const double t0 = robot.time;
  const execution::Robot bundle{robot.nav, sensor, robot.camera, robot.clock};
  const auto r = executor.run(base::parse_query(example_scene(), base::Query::ask("Is there food in the kitchen?")),
                              bundle, [&](const execution::ExecutorEvent& e) {
                                if (e.kind != execution::EventKind::FrameIntegrated) return;
                                integrated.push_back({e.time, t0 + e.time - e.frame->stamp, e.message});
                              });
  INFO(r.message);
  REQUIRE(r.status == ExecutorStatus::Answered);  // the run still answers
  REQUIRE(integrated.size() == r.timing.frames);
  CHECK(r.timing.frames + r.timing.frames_dropped == sensor.delivered);  // every frame polled is one or the other
  CHECK(r.timing.frames_dropped == 2 * (sensor.delivered / 4));
  CHECK(r.timing.frames == 2 * (sensor.delivered / 4));
  CHECK(r.timing.max_frame_lag_s == Approx(0.2));
  // Every frame integrated but the newest of its tick is within the lag; the newest is the burst's last.
  std::size_t bursts = 0;
  for (std::size_t i = 0; i < integrated.size(); ++i) {
    const bool newest = i + 1 == integrated.size() || integrated[i + 1].time != integrated[i].time;
    if (!newest) CHECK(integrated[i].lag <= o.max_frame_lag_s + 1e-9);
    if (newest) {
      CHECK(integrated[i].lag == Approx(0.0).margin(1e-9));
      ++bursts;
    }
    // The first frame integrated after a drop says so, the others do not.
    if (integrated[i].lag == Approx(0.2))
      CHECK_THAT(integrated[i].message, Catch::EndsWith("; 2 older frames dropped (lag > 0.25 s)"));
    else
      CHECK_THAT(integrated[i].message, !Catch::Contains("dropped"));
  }
  CHECK(bursts == sensor.delivered / 4);
  const auto j = nlohmann::json::parse(execution::to_json(r));
  CHECK(j["timing"]["frames_dropped"] == r.timing.frames_dropped);
  CHECK(j["timing"]["max_frame_lag_s"].get<double>() == r.timing.max_frame_lag_s);
  CHECK_THAT(execution::to_text(r), Catch::Contains(std::to_string(r.timing.frames_dropped) + " dropped"));
}

TEST_CASE("a tick that overran is not made up for: the ticks after it keep their period") {
  test::FakeRobot robot(example_truth(), kReceptionStart);
  // The robot's clock, the 10th sleep of which overruns by 1 s (a slow integration, say).
  struct SlowOnce final : execution::Clock {
    explicit SlowOnce(execution::Clock& c) : inner(c) {}
    double now() const override { return inner.now(); }
    void sleep_until(double t) override {
      asked.push_back({t, inner.now()});
      inner.sleep_until(asked.size() == 10 ? t + 1.0 : t);
    }
    execution::Clock& inner;
    std::vector<std::pair<double, double>> asked;  // (t, now when asked)
  } clock(robot.clock);
  execution::ExecutorOptions o = quick();
  o.max_time_s = 3;
  execution::Executor executor(example_scene(), o);
  const auto r = executor.run(base::parse_query(example_scene(), base::Query::ask("Is there food in the kitchen?")),
                              {robot.nav, robot.depth, robot.camera, clock});
  CHECK(r.status == ExecutorStatus::TimeBudget);
  REQUIRE(clock.asked.size() > 15);
  // One tick at once after the overrun (its t is now), then one per tick_s again.
  CHECK(clock.asked[10].first == Approx(clock.asked[10].second));
  for (std::size_t i = 11; i < clock.asked.size(); ++i) {
    CHECK(clock.asked[i].first == Approx(clock.asked[i - 1].first + o.tick_s));
    CHECK(clock.asked[i].first > clock.asked[i].second);  // in the future: never back to back
  }
}

TEST_CASE("the loop answers a question about the kitchen on the robot double") {
  test::FakeRobot robot(example_truth(), kReceptionStart);
  execution::Executor executor(example_scene(), quick());
  std::vector<execution::EventKind> kinds;
  const auto r = executor.run(base::parse_query(example_scene(), base::Query::ask("Is there food in the kitchen?")),
                              robot.robot(), [&](const execution::ExecutorEvent& e) { kinds.push_back(e.kind); });
  INFO(r.message);
  REQUIRE(r.status == ExecutorStatus::Answered);
  REQUIRE(r.image);
  CHECK(r.image->image.width() == 64);
  REQUIRE(r.final_viewpoint);
  CHECK(r.descriptors.front().location == "kitchen");
  // The robot is at the answer's viewpoint, facing it, when the image is taken.
  CHECK(std::hypot(robot.pose.x - r.final_viewpoint->x, robot.pose.y - r.final_viewpoint->y) < 0.01);
  CHECK(std::abs(std::remainder(robot.pose.theta - r.final_viewpoint->theta, 2 * M_PI)) < 0.01);
  CHECK(r.timing.frames > 0);
  // A sensor no faster than the loop: every frame integrated, none dropped.
  CHECK(r.timing.frames == robot.polled);
  CHECK(r.timing.frames_dropped == 0);
  CHECK(r.timing.max_frame_lag_s < quick().tick_s);
  CHECK(r.distance_m > 0);
  CHECK(r.sim_time_s > 0);
  REQUIRE_FALSE(r.steps.empty());
  CHECK(r.steps.front().cause == "start");
  CHECK(kinds.front() == execution::EventKind::Started);
  CHECK(kinds.back() == execution::EventKind::Finished);
  CHECK(std::count(kinds.begin(), kinds.end(), execution::EventKind::ImageCaptured) == 1);
  // The answer is v* of the final scores, which is reachable.
  REQUIRE(r.final_scores.best);
  CHECK(r.final_scores.best->viewpoint_id == r.final_viewpoint->viewpoint_id);

  // The trace and the figure describe the run.
  const auto j = nlohmann::json::parse(execution::to_json(r));
  CHECK(j["status"] == "answered");
  CHECK(j["descriptor"]["location"] == "kitchen");
  CHECK(j["final_viewpoint"]["viewpoint_id"] == r.final_viewpoint->viewpoint_id);
  CHECK(j["steps"].size() == r.steps.size());
  CHECK(j["path"].size() == r.path.size());
  CHECK(j["timing"]["frames"] == r.timing.frames);
  CHECK(j["sim_time_s"].get<double>() == r.sim_time_s);
  const render::Image fig = execution::run_figure(example_scene(), r);
  CHECK(fig.width() > 240 + 64);
  std::size_t blue = 0;
  for (const auto& px : fig.pixels()) blue += px == render::Rgb{20, 90, 230};
  CHECK(blue > 50);  // the path
  render::write_png(std::filesystem::path(QAVIEW_BINARY_DIR) / "test-executor-kitchen.png", fig);
  CHECK_THAT(execution::to_text(r), Catch::Contains("status: answered"));
}

TEST_CASE("after every frame the live scores equal a from-scratch score of the current M3D") {
  // Frames recorded along a drive of the double from the reception to the kitchen, replayed.
  test::FakeRobot robot(example_truth(), kReceptionStart);
  robot.frame_period = 0.25;
  robot.nav.send_goal({14.0, 13.0, 1.57});
  robot.clock.sleep_until(40.0);
  REQUIRE(robot.frames.size() > 100);
  // Every fourth place, so that the from-scratch scores after each frame stay quick to compute.
  base::SceneSources in;
  in.world = test::example_world_dir() / "world.yaml";
  base::Scene thin = base::load_scene(in);
  std::vector<topology::Place> kept;
  for (std::size_t i = 0; i < thin.topomap.places.size(); i += 4) kept.push_back(thin.topomap.places[i]);
  thin.topomap.places = kept;
  thin.topomap.edges.clear();
  world::VoxelMap m3d(std::make_unique<octomap::OcTree>(thin.voxels.octree()));
  const auto descriptors = base::query_descriptors(base::parse_query(thin, base::Query::ask("Is Mike in his office?")));
  REQUIRE(descriptors.size() == 2);
  execution::LiveScorer live(thin, m3d, descriptors);
  CHECK(live.candidates().size() < thin.topomap.viewpoints().size());
  std::size_t flipped = 0, checked = 0, frames_with_flips = 0;
  for (std::size_t i = 0; i < robot.frames.size(); ++i) {
    const auto fi = live.integrate(robot.frames[i]);
    flipped += fi.voxels_flipped;
    if (i == 60) live.mark_place_unreachable(live.scores().best->place_id);
    if (fi.voxels_flipped > 0) ++frames_with_flips;
    // Every third frame that changed the map, the frame after the reachability change, and the last.
    if (!(fi.voxels_flipped > 0 && frames_with_flips % 3 == 1) && i != 61 && i + 1 != robot.frames.size()) continue;
    check_equal(live.scores(), execution::score_from_scratch(thin, m3d, live));
    ++checked;
  }
  CHECK(flipped > 100);  // the drive did change the map
  CHECK(checked > 15);
}

TEST_CASE("a goal navigation cannot reach marks its place unreachable and the next best becomes the goal") {
  test::FakeRobot robot(example_truth(), kReceptionStart);
  std::optional<execution::Pose2D> first;
  robot.fails = [&](const execution::Pose2D& g) {
    if (!first) first = g;
    return std::hypot(g.x - first->x, g.y - first->y) < 1e-6;  // every viewpoint of the first place
  };
  execution::Executor executor(example_scene(), quick());
  const auto r = executor.run(base::parse_query(example_scene(), base::Query::ask("Is there food in the kitchen?")),
                              robot.robot());
  INFO(r.message);
  REQUIRE(r.status == ExecutorStatus::Answered);
  REQUIRE(r.unreachable_places.size() == 1);
  CHECK(std::hypot(r.final_viewpoint->x - first->x, r.final_viewpoint->y - first->y) > 0.5);
  const auto failed = std::find_if(r.steps.begin(), r.steps.end(),
                                   [](const auto& s) { return s.cause.rfind("navigation failed", 0) == 0; });
  REQUIRE(failed != r.steps.end());
  CHECK(failed->goal_changed);
  CHECK(r.goal_changes >= 1);
}

TEST_CASE("every goal failing ends with unreachable, a silent navigator times out") {
  SECTION("all fail") {
    test::FakeRobot robot(example_truth(), kReceptionStart);
    robot.fails = [](const execution::Pose2D&) { return true; };
    auto o = quick();
    execution::Executor executor(example_scene(), o);
    const auto r = executor.run(base::Query::about({"kitchen", "food"}), robot.robot());
    CHECK(r.status == ExecutorStatus::Unreachable);
    CHECK(r.unreachable_places.size() > 3);
    CHECK_FALSE(r.image);
  }
  SECTION("never reports") {
    test::FakeRobot robot(example_truth(), kReceptionStart);
    robot.never_reports = true;
    auto o = quick();
    o.navigation_timeout_s = 3;
    o.max_time_s = 20;
    execution::Executor executor(example_scene(), o);
    const auto r = executor.run(base::Query::about({"kitchen", "food"}), robot.robot());
    CHECK((r.status == ExecutorStatus::TimeBudget || r.status == ExecutorStatus::Unreachable));
    CHECK(r.sim_time_s <= 20.2);
    CHECK(r.unreachable_places.size() >= 3);  // each goal timed out after 3 s
    CHECK(robot.cancels >= 3);
  }
}

TEST_CASE("cancel stops the run within a tick and cancels the goal") {
  test::FakeRobot robot(example_truth(), kReceptionStart);
  std::atomic<bool> cancel{false};
  execution::Executor executor(example_scene(), quick());
  double cancelled_at = -1;
  const auto r = executor.run(
      base::Query::about({"kitchen", "food"}), robot.robot(),
      [&](const execution::ExecutorEvent& e) {
        if (e.kind == execution::EventKind::FrameIntegrated && e.time > 2.0 && !cancel) {
          cancel = true;
          cancelled_at = e.time;
        }
      },
      &cancel);
  CHECK(r.status == ExecutorStatus::Cancelled);
  CHECK(r.sim_time_s - cancelled_at <= 0.2 + 1e-9);
  CHECK(robot.cancels == 1);
}

TEST_CASE("what the loop cannot answer ends with a status, never an exception") {
  test::FakeRobot robot(example_truth(), kReceptionStart);
  robot.nan_points = true;
  execution::Executor executor(example_scene(), quick());
  SECTION("not a question") {
    const auto r =
        executor.run(base::parse_query(example_scene(), base::Query::ask("What time is it?")), robot.robot());
    CHECK(r.status == ExecutorStatus::NotAQuestion);
    CHECK(robot.state.goal_id == 0);  // no goal was sent
  }
  SECTION("NaN and out-of-range points are dropped") {
    std::size_t dropped = 0;
    const auto r =
        executor.run(base::Query::about({"kitchen", "food"}), robot.robot(), [&](const execution::ExecutorEvent& e) {
          if (e.frame) dropped += e.frame->dropped_points;
        });
    CHECK(r.status == ExecutorStatus::Answered);
    CHECK(dropped == 2 * r.timing.frames);
  }
  SECTION("no viewpoint within range of the location") {
    base::SceneSources in;
    in.world = test::example_world_dir() / "world.yaml";
    auto far = base::load_scene(in);
    std::erase_if(far.topomap.places, [](const topology::Place& p) { return p.position.x() < 33; });
    far.topomap.edges.clear();
    execution::Executor e2(far, quick());
    const auto r = e2.run(base::Query::about({"conference_room", "any"}), robot.robot());
    CHECK(r.status == ExecutorStatus::NothingVisible);
    CHECK(robot.state.goal_id == 0);
  }
  CHECK_THROWS_AS(executor.run(base::Query{}, robot.robot()), InvalidArgument);
  // The loop never parses: a question must arrive parsed (with its asker), where it was asked.
  CHECK_THROWS_WITH(executor.run(base::Query::ask("Is there food in the kitchen?"), robot.robot()),
                    Catch::Contains("Query::parse"));
}

TEST_CASE("invalid executor options name the field") {
  execution::ExecutorOptions o;
  o.hysteresis = -1;
  CHECK_THROWS_WITH(execution::Executor(example_scene(), o), Catch::Contains("ExecutorOptions::hysteresis"));
  o = {};
  o.max_frame_lag_s = 0;
  CHECK_THROWS_WITH(execution::Executor(example_scene(), o),
                    "ExecutorOptions::max_frame_lag_s: must be finite and > 0 seconds");
  o.max_frame_lag_s = INFINITY;
  CHECK_THROWS_WITH(execution::Executor(example_scene(), o), Catch::Contains("max_frame_lag_s"));
  o = {};
  o.live.ground_clearance_m = std::nan("");
  CHECK_THROWS_WITH(execution::Executor(example_scene(), o), Catch::Contains("live.ground_clearance_m"));
  // The scorer's options are named by their whole path, with the scorer's own reason.
  execution::LiveScorerOptions live;
  live.scorer.threads = -2;
  REQUIRE(live.validate());
  CHECK(*live.validate() == Invalid{"scorer.threads", "must be >= 0 (got -2)"});
  o = {};
  o.live.scorer.embree.chunk_voxels = 99;
  CHECK_THROWS_WITH(execution::Executor(example_scene(), o),
                    "ExecutorOptions::live.scorer.embree.chunk_voxels: must be in [1, 64] (got 99)");
  CHECK(execution::to_string(ExecutorStatus::NothingVisible) == "nothing_visible");
  CHECK(execution::to_string(execution::EventKind::GoalSent) == "goal_sent");
}
