// qaview-score end to end on a small hand-made scene: outputs, statuses and exit codes, and no
// output file on failure.
#include <catch2/catch.hpp>

#include <sys/wait.h>

#include <cstdlib>
#include <fstream>
#include <numbers>
#include <sstream>

#include <nlohmann/json.hpp>

#include "qaview/topology/topological_map.hpp"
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
        place.views.push_back({p * 12 + k + 1, p + 1, place.position.x(), place.position.y(), k * std::numbers::pi / 6});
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
  REQUIRE(run("--octomap " + f.octomap.string() + " --region " + f.region.string() + " --topomap " + f.topomap.string() +
              " --json " + json.string() + " --png " + png.string()) == 0);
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
