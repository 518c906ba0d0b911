// Look-until-sure on the robot double in the example building's true world, with scripted
// detectors: one that sees a thing at a fixed point when it is in view and not hidden, one
// that never sees anything, one that throws, one that returns garbage, and one that cannot see
// the target. The verdicts, their evidence and reasons, and the trace.
#include <catch2/catch.hpp>

#include <cmath>
#include <set>

#include <nlohmann/json.hpp>

#include "example_scene.hpp"
#include "example_truth.hpp"
#include "fake_robot.hpp"
#include "qaview/core/error.hpp"
#include "qaview/execution/detector.hpp"
#include "qaview/execution/executor.hpp"
#include "qaview/execution/trace.hpp"

using namespace qaview;
using execution::ExecutorStatus;
using execution::Verdict;
using test::example_scene;

namespace {

using test::example_truth;
using test::kReceptionStart;

execution::ExecutorOptions quick() {
  execution::ExecutorOptions o;
  o.max_time_s = 400;
  return o;
}

/// Sees `target` at `point` (a 9 × 9-pixel box around its projection) when it projects into the
/// image, lies within 6 m and the true world does not hide it.
class PointDetector final : public execution::Detector {
public:
  PointDetector(std::string target, Eigen::Vector3d point) : target_(std::move(target)), point_(point) {}
  std::vector<execution::Detection> detect(const execution::CameraImage& image, const execution::DepthFrame*) override {
    ++calls;
    const auto k = execution::PinholeIntrinsics::from_fov(
        image.image.width(), image.image.height(), example_scene().camera.hfov_deg, example_scene().camera.vfov_deg);
    const Eigen::Vector3d p = image.pose.inverse() * point_;
    if (p.z() <= 0.1 || p.norm() > 6.0) return {};
    const double u = k.fx * p.x() / p.z() + k.cx, v = k.fy * p.y() / p.z() + k.cy;
    if (u < 0 || v < 0 || u >= image.image.width() || v >= image.image.height()) return {};
    const Eigen::Vector3d o = image.pose.translation(), d = (point_ - o).normalized();
    octomap::point3d end;
    if (example_truth().octree().castRay({float(o.x()), float(o.y()), float(o.z())},
                                         {float(d.x()), float(d.y()), float(d.z())}, end, true, 6.0) &&
        (Eigen::Vector3d(end.x(), end.y(), end.z()) - o).norm() < (point_ - o).norm() - 0.3)
      return {};  // hidden
    execution::Detection det;
    det.target = target_;
    det.box = {std::max(0, int(u) - 4), std::max(0, int(v) - 4), std::min(image.image.width(), int(u) + 5),
               std::min(image.image.height(), int(v) + 5)};
    det.confidence = 0.9;
    return {det};
  }
  std::vector<std::string> targets() const override { return {"food", "person"}; }
  int calls = 0;

private:
  std::string target_;
  Eigen::Vector3d point_;
};

/// Never sees anything (or, with `garbage`, only what sanitize_detections drops).
class BlindDetector final : public execution::Detector {
public:
  explicit BlindDetector(bool garbage = false, bool throws = false) : garbage_(garbage), throws_(throws) {}
  std::vector<execution::Detection> detect(const execution::CameraImage& image, const execution::DepthFrame*) override {
    ++calls;
    if (throws_) throw std::runtime_error("the network's GPU fell off the bus");
    if (!garbage_) return {};
    const int w = image.image.width(), h = image.image.height();
    execution::Detection outside{"food", {w - 2, 0, w + 10, 5}, {}, 0.9};
    execution::Detection nan{"food", {1, 1, 5, 5}, {}, std::nan("")};
    execution::Detection unknown{"unicorn", {1, 1, 5, 5}, {}, 0.9};
    execution::Detection empty{"food", {3, 3, 3, 9}, {}, 0.9};
    (void)h;
    return {outside, nan, unknown, empty};
  }
  std::vector<std::string> targets() const override { return {"food", "person"}; }
  int calls = 0;

private:
  bool garbage_, throws_;
};

execution::ExecutorResult ask(const std::string& question, execution::Detector& detector, test::FakeRobot& robot,
                              const execution::ExecutorOptions& options = quick()) {
  execution::Executor executor(example_scene(), options);
  execution::Robot r = robot.robot();
  r.detector = &detector;
  return executor.run(base::parse_query(example_scene(), base::Query::ask(question)), r);
}

}  // namespace

TEST_CASE("found: yes, the detection well framed in the decisive image, P(present) 1") {
  test::FakeRobot robot(example_truth(), kReceptionStart);
  PointDetector detector("food", {9.5, 15.0, 0.8});  // on the kitchen table
  const auto r = ask("Is there food in the kitchen?", detector, robot);
  INFO(r.message << " / " << r.verdict.reason);
  REQUIRE(r.status == ExecutorStatus::Answered);
  REQUIRE(r.verdict.verdict == Verdict::Yes);
  CHECK(r.verdict.p_present == 1.0);
  REQUIRE(r.verdict.decisive >= 0);
  const auto& decisive = r.verdict.evidence.at(static_cast<std::size_t>(r.verdict.decisive));
  REQUIRE_FALSE(decisive.detections.empty());
  const auto& box = decisive.detections.front().box;
  const int w = decisive.image.image.width();
  CHECK(box.x0 > 0);
  CHECK(box.x1 < w);
  CHECK(0.5 * (box.x0 + box.x1) >= 0.25 * w);
  CHECK(0.5 * (box.x0 + box.x1) <= 0.75 * w);
  REQUIRE(r.image);
  CHECK(r.image->stamp == decisive.image.stamp);
  CHECK(detector.calls == static_cast<int>(r.verdict.evidence.size()));
  // Confirmed: the detection in at least two images (PresenceOptions::confirmations).
  std::size_t with = 0;
  for (const auto& e : r.verdict.evidence) with += !e.detections.empty();
  CHECK(with >= 2);
  CHECK(r.verdict.unconfirmed_detections == 0);
  CHECK(execution::answer_line(r).rfind("Yes: food seen in kitchen (image ", 0) == 0);
  // The trace carries the verdict and the evidence.
  const auto j = nlohmann::json::parse(execution::to_json(r));
  CHECK(j["verdict"] == "yes");
  CHECK(j["p_present"] == 1.0);
  REQUIRE(j["evidence"].size() == r.verdict.evidence.size());
  CHECK(j["evidence"][r.verdict.decisive]["decisive"] == true);
  CHECK(j["evidence"][r.verdict.decisive]["detections"][0]["target"] == "food");
  CHECK(j["final_viewpoint"]["viewpoint_id"] == decisive.viewpoint_id);
}

/// A false positive: the first detection `inner` makes, and nothing after it.
class OnceDetector final : public execution::Detector {
public:
  explicit OnceDetector(execution::Detector& inner) : inner_(inner) {}
  std::vector<execution::Detection> detect(const execution::CameraImage& image,
                                           const execution::DepthFrame* depth) override {
    auto d = inner_.detect(image, depth);
    if (fired_) return {};
    fired_ = !d.empty();
    return d;
  }
  std::vector<std::string> targets() const override { return inner_.targets(); }

private:
  execution::Detector& inner_;
  bool fired_ = false;
};

TEST_CASE("a detection the images taken again do not confirm is no yes, and rules nothing out") {
  test::FakeRobot robot(example_truth(), kReceptionStart);
  PointDetector point("food", {9.5, 15.0, 0.8});
  OnceDetector once(point);
  const auto r = ask("Is there food in the kitchen?", once, robot);
  INFO(r.message << " / " << r.verdict.reason);
  CHECK(r.verdict.verdict != Verdict::Yes);
  CHECK(r.verdict.unconfirmed_detections == 1);
  // The images after the detection were taken where the robot stood (it looked on elsewhere).
  std::size_t with = 0;
  for (const auto& e : r.verdict.evidence) with += !e.detections.empty();
  CHECK(with == 1);
  CHECK(r.verdict.evidence.size() >= 3);
  const auto j = nlohmann::json::parse(execution::to_json(r));
  CHECK(j["dropped_detections"]["unconfirmed"] == 1);
}

TEST_CASE("never found: looks from several viewpoints until P(present) <= the threshold, then no") {
  test::FakeRobot robot(example_truth(), kReceptionStart);
  BlindDetector detector;
  const auto r = ask("Is there food in the kitchen?", detector, robot);
  INFO(r.message << " / " << r.verdict.reason);
  const execution::PresenceOptions presence;
  if (r.verdict.verdict == Verdict::CannotTell) {
    // Only when part of the field cannot be seen from any viewpoint: the reason says so.
    CHECK(r.status == ExecutorStatus::Undecided);
    CHECK(r.verdict.p_present > presence.no_threshold);
    CHECK(r.verdict.reason.find("no reachable viewpoint") != std::string::npos);
  } else {
    REQUIRE(r.verdict.verdict == Verdict::No);
    CHECK(r.status == ExecutorStatus::Answered);
    CHECK(r.verdict.p_present <= presence.no_threshold);
    REQUIRE(r.image);
  }
  // One look cannot bring 0.5 below 0.05: at least two images, from distinct viewpoints.
  REQUIRE(r.verdict.evidence.size() >= 2);
  std::set<int> viewpoints;
  for (const auto& e : r.verdict.evidence) {
    viewpoints.insert(e.viewpoint_id);
    CHECK(e.detections.empty());
    CHECK(e.field_mass >= 0.0);
    CHECK(e.field_mass <= 1.0 + 1e-9);
  }
  CHECK(viewpoints.size() == r.verdict.evidence.size());
  CHECK(r.verdict.mass_seen > 0.5);
  CHECK(r.verdict.prior == Approx(0.5));
}

TEST_CASE("furniture the depth camera finds hides part of the field: out of sight, and still no") {
  // The truth gains a cabinet between the conference room's door (x 5.6 to 6.6 at y 17.4, its
  // only opening) and its table, where the prior M3D has nothing: what it hides from every view
  // is found only on the way.
  const execution::PresenceOptions presence;
  const auto run = [](const world::VoxelMap& truth) {
    test::FakeRobot robot(truth, kReceptionStart);
    BlindDetector detector;
    return ask("Is anybody in the conference room?", detector, robot);
  };
  const auto plain = run(example_truth());
  INFO("plain: " << plain.verdict.reason);
  auto truth = world::VoxelMap::load(test::example_world_dir() / "truth.bt");
  for (double x = 2.5; x <= 4.5; x += 0.05)
    for (double y = 15.8; y <= 16.1; y += 0.05)
      for (double z = 0.0; z <= 1.9; z += 0.05) truth.set_occupied({x, y, z});
  const auto r = run(truth);
  INFO("cabinet: " << r.verdict.reason);
  REQUIRE(plain.verdict.verdict == Verdict::No);
  REQUIRE(r.verdict.verdict == Verdict::No);
  CHECK(r.verdict.p_present <= presence.no_threshold);
  // What the cabinet hides is left out of P(present), reported, and said in the answer.
  CHECK(r.verdict.reason.find("turned out hidden from every permitted viewpoint") != std::string::npos);
  CHECK(r.verdict.unobservable_mass > plain.verdict.unobservable_mass + 0.05);
  CHECK(execution::answer_line(r).find("% of where it could be is out of sight") != std::string::npos);
}

TEST_CASE("a detector that throws ends the run detector_failed, cannot tell, never a silent no") {
  test::FakeRobot robot(example_truth(), kReceptionStart);
  BlindDetector detector(false, true);
  const auto r = ask("Is there food in the kitchen?", detector, robot);
  CHECK(r.status == ExecutorStatus::DetectorFailed);
  CHECK(r.verdict.verdict == Verdict::CannotTell);
  CHECK(r.message.find("GPU fell off") != std::string::npos);
  CHECK_FALSE(r.answered());
}

TEST_CASE("garbage detections are dropped and counted, not believed") {
  test::FakeRobot robot(example_truth(), kReceptionStart);
  BlindDetector detector(true);
  execution::ExecutorOptions o = quick();
  o.presence.max_looks = 2;
  const auto r = ask("Is there food in the kitchen?", detector, robot, o);
  INFO(r.message);
  CHECK(r.verdict.verdict != Verdict::Yes);
  REQUIRE(detector.calls >= 1);
  const auto n = static_cast<std::size_t>(detector.calls);
  CHECK(r.verdict.dropped.outside_image == n);
  CHECK(r.verdict.dropped.bad_confidence == n);
  CHECK(r.verdict.dropped.unknown_target == n);
  CHECK(r.verdict.dropped.empty_box == n);
  for (const auto& e : r.verdict.evidence) CHECK(e.detections.empty());
}

TEST_CASE("a target the detector cannot see keeps the single image, and the result says so") {
  test::FakeRobot robot(example_truth(), kReceptionStart);
  BlindDetector detector;  // food and person only
  const auto r = ask("Is there a stapler in the printer room?", detector, robot);
  INFO(r.message);
  REQUIRE(r.status == ExecutorStatus::Answered);
  CHECK(r.verdict.verdict == Verdict::NotChecked);
  CHECK(r.verdict.reason.find("cannot see 'stapler'") != std::string::npos);
  CHECK(detector.calls == 0);
  CHECK(r.verdict.evidence.empty());
  CHECK(execution::answer_line(r).find("not checked") != std::string::npos);
}

TEST_CASE("every look goal failing after the first image: cannot tell, the failures named") {
  test::FakeRobot robot(example_truth(), kReceptionStart);
  BlindDetector detector;
  int sent = 0;
  robot.fails = [&](const execution::Pose2D&) { return ++sent > 1; };  // only the first goal is reached
  const auto r = ask("Is there food in the kitchen?", detector, robot);
  INFO(r.message);
  CHECK(r.verdict.verdict == Verdict::CannotTell);
  CHECK(r.verdict.evidence.size() == 1);
  CHECK(r.verdict.reason.find("navigation failed: no path to the goal") != std::string::npos);
  CHECK_FALSE(r.answered());
}

TEST_CASE("presence options out of range are refused, naming the field") {
  execution::ExecutorOptions o;
  o.presence.prior = 1.2;
  try {
    execution::Executor executor(example_scene(), o);
    FAIL("no error");
  } catch (const InvalidArgument& e) {
    CHECK(std::string(e.what()).find("presence.prior") != std::string::npos);
  }
  o = {};
  o.presence.no_threshold = -1;
  CHECK_THROWS_WITH(execution::Executor(example_scene(), o), Catch::Contains("presence.no_threshold"));
  o = {};
  o.presence.confirmations = 3;  // more than max_reframes (2) images could confirm
  CHECK_THROWS_WITH(execution::Executor(example_scene(), o), Catch::Contains("presence.confirmations"));
}
