// A patrol of the simulated robot past the breakout area on the example building records the
// viewpoints it passes; recall answers past-tense questions from those images only (the paper's
// Sec. V-C): the best visited viewpoint's stored image, its time, the would-go viewpoint; the
// statuses memory empty, not visible (naming the viewpoints that would see it), not
// retrospective; the JSON and the Fig. 6 picture; a task's executor events record too; and with
// a detector the verdicts: yes with the time of the image, no, cannot tell, a failing detector.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <set>

#include <octomap/OcTree.h>
#include <nlohmann/json.hpp>

#include "example_scene.hpp"
#include "qaview/core/angles.hpp"
#include "qaview/core/error.hpp"
#include "qaview/memory/patrol.hpp"
#include "qaview/memory/recall.hpp"
#include "qaview/memory/recorder.hpp"
#include "qaview/session/session.hpp"
#include "qaview/sim/label_detector.hpp"
#include "qaview/topology/topomap_io.hpp"

using namespace qaview;
using memory::RecallStatus;

namespace {

/// A robot at the south end of the central corridor, facing north (on the world's viewpoints,
/// or those of `topomap`).
session::Session corridor_session(session::SessionOptions o = {}, const std::filesystem::path& topomap = {}) {
  session::SimulatedSources in;
  in.scene.world = test::example_world_dir() / "world.yaml";
  in.scene.topomap = topomap;
  o.start = execution::Pose2D{19.1, 5.5, std::numbers::pi / 2};
  return session::Session::simulated(in, o);
}

/// One patrol north along the central corridor past the breakout area, recorded into `dir`
/// (done once per process: the tests below read it).
struct Patrolled {
  test::TempDir dir;
  session::Session session = corridor_session();
  std::filesystem::path path = dir / "mem.sqlite";
  memory::PatrolResult result;
  memory::RecorderStats stats;
  double before = 0, after = 0;  // UNIX seconds around the patrol
  Patrolled() {
    auto mem = memory::ImageMemory::open_writer(path, memory::map_identity(session.scene()));
    memory::RecorderOptions ro;
    ro.source = "patrol";
    const execution::Robot robot = session.robot();
    memory::Recorder recorder(mem, session.scene().topomap.viewpoints(), robot.camera, ro);
    world::VoxelMap voxels(std::make_unique<octomap::OcTree>(session.scene().voxels.octree()));
    before = memory::unix_now();
    result = memory::patrol(robot, memory::route_goals({{19.1, 5.5}, {19.1, 16.5}}), recorder, &voxels);
    after = memory::unix_now();
    stats = recorder.stats();
    mem.save_m3d(voxels);
  }
};

const Patrolled& patrolled() {
  static const Patrolled p;
  return p;
}

/// The topological map of the places within 6 m of the breakout area's east side, written to
/// `dir` (small: quick to score and to index).
std::filesystem::path small_topomap(const test::TempDir& dir) {
  const auto& full = test::example_scene();  // the same viewpoints as the sessions'
  topology::TopologicalMap small;
  small.id = "small";
  small.metric_map_id = full.topomap.metric_map_id;
  for (const auto& place : full.topomap.places)
    if ((place.position - Eigen::Vector2d(19.1, 11.0)).norm() < 6.0) small.places.push_back(place);
  topology::save_topological_map_json(small, dir / "small.json");
  return dir / "small.json";
}

/// A record of an image taken at viewpoint `v` (the robot on it), `age_s` seconds ago.
memory::Observation at_viewpoint(const topology::Viewpoint& v, double age_s = 60) {
  memory::Observation o = memory::observation_at(v, {v.x, v.y, v.theta});
  o.time = memory::unix_now() - age_s;
  return o;
}

memory::ImageMemory reader() {
  const auto& p = patrolled();
  return memory::ImageMemory::open_reader(p.path, memory::map_identity(p.session.scene()).hash);
}

}  // namespace

TEST_CASE("a patrol records the viewpoints it passes within the tolerances", "[memory][patrol]") {
  const auto& p = patrolled();
  REQUIRE(p.result.legs.size() == 2);
  for (const auto& leg : p.result.legs) CHECK(leg.status == execution::NavigationStatus::Reached);
  CHECK(p.result.distance_m == Approx(11.0).margin(1.0));
  CHECK(p.result.frames > 10);  // the M3D was updated by depth frames
  CHECK(p.stats.failures == 0);
  const auto mem = reader();
  CHECK(mem.m3d_version() == 1);
  CHECK(std::filesystem::exists(mem.m3d_path()));
  const auto all = mem.all();
  CHECK(all.size() == p.stats.recorded);
  CHECK(all.size() >= 8);  // about one place per metre of the corridor
  const memory::RecorderOptions tol;
  for (const auto& o : all) {
    CHECK(std::hypot(o.pose.x - o.viewpoint_x, o.pose.y - o.viewpoint_y) <= tol.position_tolerance_m + 1e-9);
    CHECK(std::abs(wrap_pi(o.pose.theta - o.viewpoint_theta)) <= radians(tol.yaw_tolerance_deg) + 1e-9);
    CHECK(o.source == "patrol");
    CHECK(o.m3d_version == 0);  // recorded on the prior M3D (version 0), saved after
    CHECK(o.time >= p.before - 1);
    CHECK(o.time <= p.after + 1);
    CHECK(o.width == 640);
    CHECK(std::filesystem::exists(mem.image_path(o)));
  }
  // Driving north, the visited viewpoints look north (within the yaw tolerance).
  for (const auto& o : all) CHECK(std::abs(wrap_pi(o.viewpoint_theta - std::numbers::pi / 2)) < 0.5);
}

TEST_CASE("recall answers from the best visited viewpoint's stored image", "[memory][recall]") {
  const auto& p = patrolled();
  const auto mem = reader();
  const auto r = memory::recall(p.session.scene(), mem, base::Query::ask("Was the breakout area occupied?"));
  REQUIRE(r.status == RecallStatus::Answered);
  CHECK(r.retrospective);
  REQUIRE(!r.descriptors.empty());
  CHECK(r.descriptors.front().location == "breakout_area");
  CHECK(r.visited.size() == mem.latest().size());
  REQUIRE(r.best);
  REQUIRE(r.observation);
  CHECK(r.best->viewpoint_id == r.observation->viewpoint_id);
  CHECK(r.best->score > 0);
  // The best of the visited ones only: every visited viewpoint was scored, none higher.
  CHECK(r.scores.ranked.size() == r.visited.size());
  for (const auto& s : r.scores.ranked) {
    CHECK(s.score <= r.best->score);
    CHECK(std::any_of(r.visited.begin(), r.visited.end(),
                      [&](const memory::Observation& o) { return o.viewpoint_id == s.viewpoint_id; }));
  }
  // The would-go viewpoint is the best of all of them, so at least as good.
  REQUIRE(r.would_go);
  CHECK(r.would_go->score >= r.best->score - 1e-12);
  // The image is the stored one, as the camera took it.
  REQUIRE(r.image);
  const auto stored = mem.load_image(*r.observation);
  CHECK(r.image->width() == stored.width());
  CHECK(r.image->pixels() == stored.pixels());
  CHECK_THAT(r.message, !Catch::Contains("past tense"));

  const auto j = nlohmann::json::parse(memory::to_json(r, "out/answer.png"));
  CHECK(j["status"] == "answered");
  CHECK(j["descriptor"]["location"] == "breakout_area");
  CHECK(j["viewpoint"]["viewpoint_id"] == r.best->viewpoint_id);
  for (const char* k : {"x", "y", "theta", "score"}) CHECK(j["viewpoint"].contains(k));
  CHECK(j["image"] == "out/answer.png");
  CHECK(j["would_go"]["viewpoint_id"] == r.would_go->viewpoint_id);
  CHECK(memory::parse_time(j["time"].get<std::string>()) == Approx(r.observation->time).margin(0.001));

  // Fig. 6: the map part beside the retrieved image (as tall as the figure or 240 px).
  const auto fig = memory::recall_figure(p.session.scene(), r, memory::recorded_path(mem));
  CHECK(fig.width() > 320);
  CHECK(fig.height() >= 240);

  // Hostile (issue 27): a record whose image is missing gives way to the next best viewpoint.
  {
    test::TempDir dir;
    const auto copy = dir / "mem.sqlite";
    std::filesystem::copy_file(p.path, copy);
    std::filesystem::copy(memory::images_dir_of(p.path), memory::images_dir_of(copy),
                          std::filesystem::copy_options::recursive);
    const auto query = base::Query::ask("Was the breakout area occupied?");
    const auto hash = memory::map_identity(p.session.scene()).hash;
    const auto before = memory::recall(p.session.scene(), memory::ImageMemory::open_reader(copy, hash), query);
    REQUIRE(before.answered());
    REQUIRE(before.scores.ranked.size() >= 2);
    REQUIRE(before.scores.ranked[1].score > 0);
    std::filesystem::remove(memory::images_dir_of(copy) / before.observation->image);
    const auto after = memory::recall(p.session.scene(), memory::ImageMemory::open_reader(copy, hash), query);
    REQUIRE(after.answered());
    REQUIRE(after.best);
    CHECK(after.best->viewpoint_id != before.best->viewpoint_id);
    CHECK(after.unreadable == std::vector<int>{before.best->viewpoint_id});
    CHECK_THAT(after.message, Catch::Contains("could not be read"));
    REQUIRE(after.image);
  }
}

TEST_CASE("a present-tense question is answered from memory and says so", "[memory][recall]") {
  const auto& p = patrolled();
  const auto mem = reader();
  memory::RecallOptions o;
  o.would_go = false;  // not needed here (a full scoring)
  const auto r = memory::recall(p.session.scene(), mem, base::Query::ask("Is the breakout area occupied?"), o);
  CHECK(r.status == RecallStatus::Answered);
  CHECK_FALSE(r.would_go);
  CHECK_FALSE(r.retrospective);
  CHECK_THAT(r.message, Catch::Contains("not in the past tense"));
  CHECK(nlohmann::json::parse(memory::to_json(r))["retrospective"] == false);
}

TEST_CASE("recall before the first image finds the memory empty, after the patrol it does not", "[memory][recall]") {
  const auto& p = patrolled();
  const auto mem = reader();
  memory::RecallOptions o;
  o.at = p.before - 3600;
  o.would_go = false;  // a full scoring each, not needed here
  const auto q = base::Query::ask("Was the breakout area occupied?");
  const auto r = memory::recall(p.session.scene(), mem, q, o);
  CHECK(r.status == RecallStatus::MemoryEmpty);
  CHECK_FALSE(r.image);
  CHECK(r.visited.empty());
  CHECK_THAT(r.message, Catch::Contains("as of"));
  o.at = p.after + 1;
  CHECK(memory::recall(p.session.scene(), mem, q, o).status == RecallStatus::Answered);
  o.at = memory::unix_now() + 86400;  // tomorrow
  CHECK_THROWS_AS(memory::recall(p.session.scene(), mem, q, o), InvalidArgument);
}

TEST_CASE("a location no visited viewpoint sees is not answered and the viewpoints that would are named",
          "[memory][recall]") {
  const auto& p = patrolled();
  const auto mem = reader();
  // The mail room's door opens onto the south corridor, behind the robot's start.
  const auto r = memory::recall(p.session.scene(), mem, base::Query::ask("Was there mail in the mail room?"));
  REQUIRE(r.status == RecallStatus::NotVisible);
  CHECK_FALSE(r.image);
  CHECK_FALSE(r.best);
  REQUIRE_FALSE(r.would_see.empty());
  for (const auto& v : r.would_see) {
    CHECK(v.score > 0);
    CHECK(std::none_of(r.visited.begin(), r.visited.end(),
                       [&](const memory::Observation& o) { return o.viewpoint_id == v.viewpoint_id; }));
    CHECK_THAT(r.message, Catch::Contains(std::to_string(v.viewpoint_id)));
  }
  const auto j = nlohmann::json::parse(memory::to_json(r, "x.png"));
  CHECK(j["status"] == "not_visible");
  CHECK(j["image"].is_null());
  CHECK(j["viewpoint"].is_null());
  CHECK(j["would_see"].size() == r.would_see.size());
  // The figure still draws the path and the visited viewpoints (without an image).
  CHECK(memory::recall_figure(p.session.scene(), r, memory::recorded_path(mem)).width() > 0);
}

TEST_CASE("an empty memory and a sentence that is no question are statuses", "[memory][recall]") {
  const auto& p = patrolled();
  test::TempDir dir;
  { auto w = memory::ImageMemory::open_writer(dir / "m.sqlite", memory::map_identity(p.session.scene())); }
  const auto empty = memory::ImageMemory::open_reader(dir / "m.sqlite", "");
  memory::RecallOptions o;
  o.would_go = false;
  const auto r = memory::recall(p.session.scene(), empty, base::Query::ask("Was the kitchen occupied?"), o);
  CHECK(r.status == RecallStatus::MemoryEmpty);
  CHECK_THROWS_AS(memory::recall_figure(p.session.scene(), r, {}), InvalidArgument);
  const auto mem = reader();
  CHECK(memory::recall(p.session.scene(), mem, base::Query::ask("Please open the door.")).status ==
        RecallStatus::NotAQuestion);
}

TEST_CASE("a memory is bound to its map: another topological map's is refused", "[memory][recall]") {
  const auto& p = patrolled();
  base::SceneSources in;
  in.world = test::example_world_dir() / "world.yaml";
  base::SceneOptions so;
  so.topomap.gibbs.seed = 2;  // other viewpoints
  const auto other = base::load_scene(in, so);
  const auto id = memory::map_identity(other);
  CHECK(id.hash != memory::map_identity(p.session.scene()).hash);
  CHECK_THROWS_AS(memory::ImageMemory::open_reader(p.path, id.hash), memory::ForeignMapError);
  CHECK_THROWS_WITH(memory::ImageMemory::open_reader(p.path, id.hash), Catch::Contains(p.path.string()));
}

TEST_CASE("every task records: the executor's events drive the recorder", "[memory][recorder]") {
  test::TempDir dir;
  session::SessionOptions so;
  so.executor.max_time_s = 15;  // the first simulated seconds of a task suffice (whatever its status)
  auto s = corridor_session(so, small_topomap(dir));  // few viewpoints: a quick loop
  auto mem = memory::ImageMemory::open_writer(dir / "mem.sqlite", memory::map_identity(s.scene()));
  memory::Recorder recorder(mem, s.scene().topomap.viewpoints(), s.robot().camera);
  std::size_t events = 0;
  // A short task: the breakout area beside the start.
  const auto r =
      s.ask(base::Query::about({"breakout_area", "person"}), recorder.events([&](const auto&) { ++events; }));
  CHECK(r.distance_m > 1.0);
  CHECK(events > 0);  // the caller's callback still runs
  CHECK(recorder.stats().recorded > 0);
  CHECK(recorder.stats().failures == 0);
  CHECK(mem.all().size() == recorder.stats().recorded);
  for (const auto& o : mem.all()) CHECK(o.source == "task");
}

TEST_CASE("a Recaller with the visibility index answers as recall() does", "[memory][recall]") {
  // A small map (the places within 6 m of the breakout area's east side) and images of some of
  // its viewpoints, so that the index builds quickly.
  test::TempDir dir;
  base::SceneSources in;
  in.world = test::example_world_dir() / "world.yaml";
  in.topomap = small_topomap(dir);
  const auto scene = base::load_scene(in);
  REQUIRE(scene.topomap.places.size() > 4);
  {
    auto w = memory::ImageMemory::open_writer(dir / "m.sqlite", memory::map_identity(scene));
    const auto vps = scene.topomap.viewpoints();
    for (std::size_t i = 0; i < vps.size(); i += 3) {
      w.record(at_viewpoint(vps[i]), render::Image(8, 6, {static_cast<std::uint8_t>(i), 1, 2}));
    }
  }
  const auto mem = memory::ImageMemory::open_reader(dir / "m.sqlite", memory::map_identity(scene).hash);
  const memory::Recaller recaller(scene);
  for (const char* q : {"Was the breakout area occupied?", "Was there mail in the mail room?"}) {
    INFO(q);
    const auto query = base::Query::ask(q);
    const auto a = memory::recall(scene, mem, query);
    const auto b = recaller.recall(mem, query);
    CHECK(a.status == b.status);
    CHECK(a.visited.size() == b.visited.size());
    REQUIRE(a.scores.ranked.size() == b.scores.ranked.size());
    for (std::size_t i = 0; i < a.scores.ranked.size(); ++i) {
      CHECK(a.scores.ranked[i].viewpoint_id == b.scores.ranked[i].viewpoint_id);
      CHECK(a.scores.ranked[i].score == Approx(b.scores.ranked[i].score).epsilon(1e-9));
    }
    REQUIRE(a.would_go.has_value() == b.would_go.has_value());
    if (a.would_go) CHECK(a.would_go->viewpoint_id == b.would_go->viewpoint_id);
    CHECK(a.would_see.size() == b.would_see.size());
    CHECK(a.answered() == b.answered());
    if (a.answered()) CHECK(a.observation->id == b.observation->id);
  }
}

namespace {

/// A memory of images rendered by the patrol's simulation at the `n` viewpoints that see the
/// location of `question` best (as if the robot had stopped at each), recorded a minute ago.
std::filesystem::path views_of(const test::TempDir& dir, const std::string& question, int n) {
  const auto& p = patrolled();
  const auto& scene = p.session.scene();
  const sim::Simulation& simulation = *p.session.simulation();
  { auto empty = memory::ImageMemory::open_writer(dir / "empty.sqlite", memory::map_identity(scene)); }
  memory::RecallOptions o;
  o.would_see = n;  // an empty memory: the best n viewpoints of all
  const auto best =
      memory::recall(scene, memory::ImageMemory::open_reader(dir / "empty.sqlite", ""), base::Query::ask(question), o)
          .would_see;
  REQUIRE(static_cast<int>(best.size()) == n);
  auto w = memory::ImageMemory::open_writer(dir / "views.sqlite", memory::map_identity(scene));
  for (const auto& v : best) {
    memory::Observation ob = at_viewpoint({v.viewpoint_id, v.place_id, v.x, v.y, v.theta});
    ob.robot_stamp = 1.0;
    w.record(ob, simulation.rgb_camera().render(simulation.rgb_camera().pose_of(ob.pose), 1.0).camera.image);
  }
  return dir / "views.sqlite";
}

/// A detector of the caller's: `detect` answers, `targets` are what it sees.
struct ScriptedDetector final : execution::Detector {
  std::function<std::vector<execution::Detection>(const execution::CameraImage&)> answer;
  std::vector<std::string> known{"person", "food"};
  int calls = 0;
  std::vector<execution::Detection> detect(const execution::CameraImage& image, const execution::DepthFrame*) override {
    ++calls;
    return answer(image);
  }
  std::vector<std::string> targets() const override { return known; }
};

}  // namespace

TEST_CASE("recall with a detector says yes when a stored image shows the target, and when it was taken",
          "[memory][recall][verdict]") {
  const auto& p = patrolled();
  const auto mem = reader();
  const auto q = base::Query::ask("Was there anyone in the breakout area?");  // Anna Kim is there
  memory::RecallOptions o;
  o.would_go = false;
  const auto plain = memory::recall(p.session.scene(), mem, q, o);
  REQUIRE(plain.answered());
  CHECK(plain.verdict.verdict == execution::Verdict::NotChecked);
  CHECK(plain.verdict.reason == "no detector: the stored image is the answer");
  CHECK_THAT(memory::answer_line(plain), Catch::StartsWith("Image of viewpoint "));

  sim::SimulationDetector detector(*p.session.simulation(), sim::LabelDetectorOptions::exact());
  o.detector = &detector;
  const auto r = memory::recall(p.session.scene(), mem, q, o);
  REQUIRE(r.answered());
  const auto& v = r.verdict;
  REQUIRE(v.verdict == execution::Verdict::Yes);
  CHECK(v.target == "person");
  CHECK(v.p_present == 1.0);
  CHECK(v.prior == Approx(0.5));
  REQUIRE(v.decisive >= 0);
  REQUIRE(v.decisive < static_cast<int>(v.evidence.size()));
  const auto& e = v.evidence[static_cast<std::size_t>(v.decisive)];
  REQUIRE_FALSE(e.detections.empty());
  CHECK(e.detections.front().target == "person");
  CHECK(e.field_mass > 0);
  // The decisive stored image is the answer, and the line says when it was taken.
  REQUIRE(r.observation);
  CHECK(r.observation->viewpoint_id == e.viewpoint_id);
  CHECK(e.time_s == r.observation->time);
  CHECK(r.image->pixels() == e.image.image.pixels());
  CHECK(r.image->pixels() == mem.load_image(*r.observation).pixels());
  const std::string line = memory::answer_line(r);
  CHECK_THAT(line, Catch::StartsWith("Yes: person seen in breakout_area (image taken " + memory::iso8601(e.time_s) +
                                     " at viewpoint " + std::to_string(e.viewpoint_id)));
  CHECK_THAT(memory::to_text(r), Catch::StartsWith(line + "\n"));
  const auto j = nlohmann::json::parse(memory::to_json(r, "a.png"));
  CHECK(j["verdict"] == "yes");
  CHECK(j["answer"] == line);
  CHECK(j["p_present"] == 1.0);
  CHECK(j["evidence"][v.decisive]["decisive"] == true);
  CHECK(j["evidence"][v.decisive]["time"] == memory::iso8601(e.time_s));
  CHECK(j["evidence"][v.decisive]["detections"][0]["target"] == "person");
  CHECK(j["viewpoint"]["viewpoint_id"] == e.viewpoint_id);
  // The images are checked as the camera took them: the pose rebuilt from the record's.
  const Eigen::Vector3d c = e.image.pose.translation();
  CHECK(c.x() == Approx(e.pose.x));
  CHECK(c.z() == Approx(p.session.scene().camera.height_m));
}

TEST_CASE("recall with a detector says no once the stored images rule out enough of the field, else cannot tell",
          "[memory][recall][verdict]") {
  const auto& p = patrolled();
  const test::TempDir dir;
  const auto q = base::Query::ask("Was there anyone in the conference room?");  // nobody is
  const auto mem = memory::ImageMemory::open_reader(views_of(dir, q.question, 12), "");
  sim::SimulationDetector detector(*p.session.simulation(), sim::LabelDetectorOptions::exact());
  memory::RecallOptions o;
  o.would_go = false;
  o.detector = &detector;
  const auto r = memory::recall(p.session.scene(), mem, q, o);
  REQUIRE(r.answered());
  const auto& v = r.verdict;
  INFO(memory::answer_line(r));
  REQUIRE(v.verdict == execution::Verdict::No);
  CHECK(v.p_present <= o.presence.no_threshold);
  CHECK(v.mass_seen > 0.5);
  // As the loop: the mass no permitted view shows (inside the table) is left out, and reported.
  CHECK(v.unobservable_mass >= 0);
  CHECK(v.unobservable_mass < 0.5);
  CHECK(nlohmann::json::parse(memory::to_json(r))["unobservable_mass"] == Approx(v.unobservable_mass));
  CHECK(v.evidence.size() >= 2);  // one image never says no (P = 0.091 after a full look)
  CHECK(v.evidence.size() <= 12);
  // Each stored image is from a distinct viewpoint and shows nobody in the room.
  std::set<int> viewpoints;
  for (const auto& e : v.evidence) {
    viewpoints.insert(e.viewpoint_id);
    CHECK(e.detections.empty());
  }
  CHECK(viewpoints.size() == v.evidence.size());
  // The decisive image saw the most of the field.
  for (const auto& e : v.evidence) CHECK(e.field_mass <= v.evidence[static_cast<std::size_t>(v.decisive)].field_mass);
  CHECK_THAT(v.reason, Catch::Contains("threshold 0.050"));
  CHECK_THAT(memory::answer_line(r), Catch::StartsWith("No: no person seen in conference_room (P(present) = "));

  // A stricter threshold: the same images cannot tell, and say how much they saw.
  o.presence.no_threshold = 0.001;
  const auto strict = memory::recall(p.session.scene(), mem, q, o);
  CHECK(strict.verdict.verdict == execution::Verdict::CannotTell);
  CHECK_THAT(strict.verdict.reason, Catch::Contains("% of the location's field seen"));
  CHECK(strict.verdict.decisive == -1);
  CHECK_THAT(memory::answer_line(strict), Catch::StartsWith("Cannot tell whether person was in conference_room: "));
  // A budget of one image: cannot tell, the budget named.
  o.presence.no_threshold = 0.05;
  o.presence.max_looks = 1;
  const auto one = memory::recall(p.session.scene(), mem, q, o);
  CHECK(one.verdict.verdict == execution::Verdict::CannotTell);
  CHECK(one.verdict.evidence.size() == 1);
  CHECK_THAT(one.verdict.reason, Catch::Contains("the look budget ran out (1 images)"));
  // The Recaller gives the same verdict.
  o.presence.max_looks = 12;
  const memory::Recaller recaller(p.session.scene());
  const auto again = recaller.recall(mem, q, o);
  CHECK(again.verdict.verdict == v.verdict);
  CHECK(again.verdict.p_present == Approx(v.p_present));
  REQUIRE(again.verdict.evidence.size() == v.evidence.size());
  for (std::size_t i = 0; i < v.evidence.size(); ++i)
    CHECK(again.verdict.evidence[i].viewpoint_id == v.evidence[i].viewpoint_id);
}

TEST_CASE("recall verdicts without images to look at, targets a detector cannot see and failing detectors",
          "[memory][recall][verdict]") {
  const auto& p = patrolled();
  const auto mem = reader();
  ScriptedDetector detector;
  detector.answer = [](const execution::CameraImage&) { return std::vector<execution::Detection>{}; };
  memory::RecallOptions o;
  o.would_go = false;
  o.detector = &detector;
  // No visited viewpoint sees the mail room: cannot tell, with the recall's reason; no image looked at.
  const auto unseen = memory::recall(p.session.scene(), mem, base::Query::ask("Was there mail in the mail room?"), o);
  CHECK(unseen.status == RecallStatus::NotVisible);
  CHECK(unseen.verdict.verdict == execution::Verdict::NotChecked);  // this detector cannot see mail
  detector.known.push_back("mail");
  const auto unseen2 = memory::recall(p.session.scene(), mem, base::Query::ask("Was there mail in the mail room?"), o);
  CHECK(unseen2.verdict.verdict == execution::Verdict::CannotTell);
  CHECK(unseen2.verdict.reason == unseen2.message);
  CHECK(detector.calls == 0);
  // A state no detector sees keeps the paper's answer, and says why.
  const auto state = memory::recall(p.session.scene(), mem, base::Query::ask("Was the breakout area occupied?"), o);
  CHECK(state.answered());
  CHECK(state.verdict.verdict == execution::Verdict::NotChecked);
  CHECK(state.verdict.reason == "the detector cannot see 'occupied': the stored image is the answer");
  // A detector's bad output is dropped and counted; a detection outside the location is ignored.
  detector.answer = [](const execution::CameraImage& image) {
    const int w = image.image.width(), h = image.image.height();
    return std::vector<execution::Detection>{{"person", {0, 0, w + 5, h}, {}, 0.9},   // outside the image
                                             {"person", {10, 10, 20, 20}, {}, NAN},   // bad confidence
                                             {"unicorn", {10, 10, 20, 20}, {}, 0.9},  // unknown target
                                             {"food", {0, 0, 4, 4}, {}, 0.9}};        // not the target
  };
  const auto q = base::Query::ask("Was there anyone in the breakout area?");
  const auto noisy = memory::recall(p.session.scene(), mem, q, o);
  CHECK(noisy.verdict.verdict != execution::Verdict::Yes);
  CHECK(noisy.verdict.dropped.outside_image == noisy.verdict.evidence.size());
  CHECK(noisy.verdict.dropped.bad_confidence == noisy.verdict.evidence.size());
  CHECK(noisy.verdict.dropped.unknown_target == noisy.verdict.evidence.size());
  CHECK(noisy.verdict.ignored_detections == noisy.verdict.evidence.size());
  // A detector that throws: cannot tell, never a silent no.
  detector.answer = [](const execution::CameraImage&) -> std::vector<execution::Detection> {
    throw IoError("gpu", "out of memory");
  };
  const auto failed = memory::recall(p.session.scene(), mem, q, o);
  CHECK(failed.answered());
  CHECK(failed.verdict.verdict == execution::Verdict::CannotTell);
  CHECK_THAT(failed.verdict.reason, Catch::StartsWith("the detector failed: ") && Catch::Contains("out of memory"));
  o.presence.no_threshold = 2;
  CHECK_THROWS_WITH(memory::recall(p.session.scene(), mem, q, o), Catch::Contains("presence.no_threshold"));
}
