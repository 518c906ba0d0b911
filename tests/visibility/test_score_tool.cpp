// qaview-score end to end on a small hand-made scene: outputs, statuses and exit codes, and no
// output file on failure.
#include <catch2/catch.hpp>

#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <numbers>
#include <sstream>

#include <nlohmann/json.hpp>

#include "qaview/topology/topological_map.hpp"
#include "qaview/world/knowledge_base.hpp"
#include "qaview/world/occupancy_map.hpp"
#include "qaview/world/semantic_map.hpp"
#include "scenes.hpp"
#include "test_support.hpp"

using namespace qaview;
namespace fs = std::filesystem;

namespace {

const fs::path kTool = fs::path(QAVIEW_BINARY_DIR) / "tools" / "qaview-score";

int run(const std::string& args) {
  const std::string cmd = kTool.string() + " " + args + " > /dev/null 2>&1";
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

// Door scene (open door at x = 2 m, back wall at 4 m) with a camera place in front of the door.
struct Files {
  test::TempDir dir;
  fs::path octomap = dir / "scene.bt", region = dir / "back.yaml", empty_region = dir / "air.yaml",
           topomap = dir / "topo.yaml", outside = dir / "outside.yaml";
  Files() {
    test::Scene s;
    s.add({-1.0, -3.0, -0.1}, {4.1, 3.0, 0.0});
    s.add({2.0, -3.0, 0.0}, {2.1, -0.5, 2.5});
    s.add({2.0, 0.5, 0.0}, {2.1, 3.0, 2.5});
    s.add({2.0, -0.5, 2.0}, {2.1, 0.5, 2.5});
    s.add({4.0, -3.0, 0.0}, {4.1, 3.0, 2.5});
    REQUIRE(s.tree().writeBinary(octomap.string()));
    std::ofstream(region) << "coordinates:\n- [3.9, -3.0]\n- [4.2, -3.0]\n- [4.2, 3.0]\n- [3.9, 3.0]\n";
    std::ofstream(empty_region) << "coordinates:\n- [5.0, -1.0]\n- [6.0, -1.0]\n- [6.0, 1.0]\n- [5.0, 1.0]\n";
    topology::TopologicalMap t;
    t.id = "scene";
    for (int p = 0; p < 2; ++p) {
      topology::Place place;
      place.id = p + 1;
      place.position = {0.013 + p * 0.5, 0.021};
      for (int k = 0; k < 12; ++k)
        place.views.push_back(
            {p * 12 + k + 1, p + 1, place.position.x(), place.position.y(), k * std::numbers::pi / 6});
      t.places.push_back(place);
    }
    topology::save_topological_map(t, topomap);
    for (auto& p : t.places)
      for (auto& v : p.views) v.x += 100;
    topology::save_topological_map(t, outside);
  }
};

bool tool_built() {
  if (fs::exists(kTool)) return true;
  WARN("qaview-score is not built: nothing to test");
  return false;
}

nlohmann::json read_json(const fs::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in);
}

}  // namespace

TEST_CASE("qaview-score writes the JSON and the picture for an octomap and a region") {
  if (!tool_built()) return;
  Files f;
  const auto json = f.dir / "out.json", png = f.dir / "out.png";
  REQUIRE(run("--octomap " + f.octomap.string() + " --region " + f.region.string() + " --topomap " +
              f.topomap.string() + " --json " + json.string() + " --png " + png.string()) == 0);
  const auto j = read_json(json);
  CHECK(j["status"] == "ok");
  CHECK(j["viewpoints"].size() == 24);
  // Looking +x through the door from the place nearer to it (0.5 m closer: a wider angle through
  // the opening) sees the most of the back wall.
  CHECK(j["best"]["theta"] == 0.0);
  CHECK(j["best"]["place_id"] == 2);
  CHECK(j["rays"]["per_viewpoint"] == 10000);
  CHECK(j["viewpoints"][0]["score"].get<double>() >= j["viewpoints"][1]["score"].get<double>());
  CHECK(fs::file_size(png) > 100);
}

TEST_CASE("qaview-score: statuses, errors and exit codes, nothing half-written") {
  if (!tool_built()) return;
  Files f;
  const auto json = f.dir / "out.json", png = f.dir / "out.png";
  const std::string outputs = " --json " + json.string() + " --png " + png.string();
  // A region without an occupied voxel: all zero, said in the result, not an error.
  REQUIRE(run("--octomap " + f.octomap.string() + " --region " + f.empty_region.string() + " --topomap " +
              f.topomap.string() + outputs) == 0);
  CHECK(read_json(json)["status"] == "empty_field");
  CHECK(read_json(json)["best"].is_null());
  fs::remove(json);
  fs::remove(png);
  // Every view outside the map: an error, no output.
  CHECK(run("--octomap " + f.octomap.string() + " --region " + f.region.string() + " --topomap " + f.outside.string() +
            outputs) == 1);
  CHECK_FALSE(fs::exists(json));
  CHECK_FALSE(fs::exists(png));
  // Missing files and bad usage.
  CHECK(run("--octomap " + (f.dir / "none.bt").string() + " --region " + f.region.string() + " --topomap " +
            f.topomap.string() + outputs) == 1);
  CHECK_FALSE(fs::exists(json));
  CHECK(run("--octomap " + f.octomap.string() + " --topomap " + f.topomap.string()) == 2);
  CHECK(run("--region " + f.region.string()) == 2);
  CHECK(run("--octomap " + f.octomap.string() + " --region " + f.region.string() + " --backend nope") == 2);
  // An empty octomap.
  const auto empty = f.dir / "empty.bt";
  octomap::OcTree none(0.05);
  REQUIRE(none.writeBinary(empty.string()));
  CHECK(run("--octomap " + empty.string() + " --region " + f.region.string() + " --topomap " + f.topomap.string() +
            outputs) == 1);
  CHECK_FALSE(fs::exists(json));
}

namespace {

// A world of two rooms, a wall at x = 2 m with a door |y| < 0.5 m, and Anna Kim's office (the back
// room, x > 2.1 m) with a person prior in it; the Files scene's places stand in the front room.
fs::path write_two_room_world(const fs::path& dir) {
  world::MapGeometry g;
  g.width = 120;
  g.height = 60;
  g.resolution = 0.05;
  g.origin = {-1.5, -1.5};
  world::OccupancyMap map(g, world::kFreeValue);
  for (int cy = 0; cy < g.height; ++cy)
    for (int cx = 0; cx < g.width; ++cx) {
      const Eigen::Vector2d c = g.cell_center(cx, cy);
      const bool border = cx == 0 || cy == 0 || cx == g.width - 1 || cy == g.height - 1;
      const bool wall = c.x() > 2.0 && c.x() < 2.1 && std::abs(c.y()) > 0.5;
      if (border || wall) map.set_value(cx, cy, world::kOccupiedValue);
    }
  world::save_occupancy_map(map, dir / "map.yaml");
  world::SemanticMap semantics;
  world::Location back;
  back.id = "backroom";
  back.names = {"back room"};
  back.category = "office";
  back.area = {world::Polygon{{{2.1, -1.5}, {4.5, -1.5}, {4.5, 1.5}, {2.1, 1.5}}, {}}};  // its walls included
  semantics.locations.push_back(back);
  world::TargetPrior person;
  person.target = "person";
  person.point = Eigen::Vector2d(3.5, 0.0);
  person.sigma_m = 0.4;
  semantics.targets.push_back(person);
  world::save_semantic_map(semantics, dir / "map.geojson");
  world::KnowledgeBaseContents kb;
  kb.locations = {{"backroom", "office", {"back room"}}};
  kb.targets = {{"person", world::TargetKind::Person, {"person", "someone"}}};
  kb.people = {{"Anna Kim", {"Anna"}, "backroom"}};
  world::write_knowledge_base(kb, dir / "kb.sqlite");
  std::ofstream(dir / "world.yaml") << "map: map.yaml\nsemantics: map.geojson\nknowledge: kb.sqlite\n";
  return dir / "world.yaml";
}

}  // namespace

TEST_CASE("qaview-score --question scores the parsed descriptor, and a non-question writes nothing") {
  if (!tool_built()) return;
  Files f;
  const auto world_yaml = write_two_room_world(f.dir.path());
  const auto json = f.dir / "q.json";
  const std::string common =
      " --world " + world_yaml.string() + " --topomap " + f.topomap.string() + " --json " + json.string();
  REQUIRE(run(common + " --question \"Is Anna Kim in her office?\"") == 0);
  const auto j = read_json(json);
  CHECK(j["location"] == "backroom");
  CHECK(j["target"] == "person");
  CHECK(j["status"] == "ok");
  // The back room lies towards +x: the best view faces it, and views facing -x see none of it.
  CHECK(std::cos(j["best"]["theta"].get<double>()) > 0.5);
  int facing_away = 0;
  for (const auto& v : j["viewpoints"])
    if (std::cos(v["theta"].get<double>()) < -0.9) {
      ++facing_away;
      CHECK(v["score"].get<double>() == 0.0);
    }
  CHECK(facing_away == 2);
  fs::remove(json);
  CHECK(run(common + " --question \"Where is Anna Kim?\"") == 3);
  CHECK_FALSE(fs::exists(json));
  CHECK(run(common + " --question \"Is Anna in?\" --location backroom") == 2);
  CHECK(run(" --octomap " + f.octomap.string() + " --question \"Is Anna in?\"") == 2);
}
