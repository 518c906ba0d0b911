// Truth labels: painting boxes over and under, erasing, lookups, and the `.labels` file (round
// trip, and malformed files refused with the file and the field named).
#include <catch2/catch.hpp>

#include <fstream>
#include <string>

#include "qaview/core/error.hpp"
#include "qaview/sim/true_world.hpp"
#include "qaview/sim/truth_labels.hpp"
#include "test_support.hpp"

using namespace qaview;
using sim::Paint;
using sim::TruthLabels;
using sim::TruthLabelsBuilder;

namespace {

octomap::OcTreeKey key(unsigned x, unsigned y, unsigned z) {
  return {static_cast<octomap::key_type>(x), static_cast<octomap::key_type>(y), static_cast<octomap::key_type>(z)};
}

/// A wall column, a desk with a laptop painted over it, an absent stapler painted under, a voxel erased.
TruthLabels sample() {
  TruthLabelsBuilder b(0.05);
  const auto wall = b.add_instance("wall", "wall");
  const auto desk = b.add_instance("desk_cse101", "desk");
  const auto laptop = b.add_instance("laptop_cse101", "laptop");
  const auto stapler = b.add_instance("stapler_cse101", "stapler");
  b.paint({100, 200, 32768}, {101, 201, 32808}, wall);  // 40 voxels
  b.paint({110, 200, 32768}, {112, 202, 32783}, desk);  // 2 × 2 columns, 15 high
  b.paint({110, 200, 32782}, {111, 201, 32785}, laptop);
  b.paint({111, 201, 32780}, {112, 202, 32786}, stapler, Paint::Under);  // only above the desk
  b.erase(key(100, 200, 32807));                                         // the wall's top voxel
  return b.build();
}

}  // namespace

TEST_CASE("truth labels: later boxes paint over, Under fills gaps only, erase removes", "[sim]") {
  const auto l = sample();
  auto name = [&](unsigned x, unsigned y, unsigned z) { return l.instances()[l.instance_at(key(x, y, z))].name; };
  CHECK(name(100, 200, 32768) == "wall");
  CHECK(name(100, 200, 32806) == "wall");
  CHECK(name(100, 200, 32807).empty());  // erased
  CHECK(name(100, 200, 32808).empty());
  CHECK(name(110, 200, 32781) == "desk_cse101");
  CHECK(name(110, 200, 32782) == "laptop_cse101");  // over the desk's top voxel
  CHECK(name(110, 200, 32784) == "laptop_cse101");
  CHECK(name(111, 201, 32782) == "desk_cse101");     // Under keeps the desk
  CHECK(name(111, 201, 32783) == "stapler_cse101");  // and fills above it
  CHECK(name(111, 201, 32785) == "stapler_cse101");
  CHECK(name(111, 201, 32786).empty());
  CHECK(name(99, 200, 32770).empty());
  CHECK(name(65535, 65535, 65535).empty());
  CHECK(l.class_name_of(l.instance_at(key(110, 200, 32770))) == "desk");
  CHECK(l.class_at(key(100, 200, 32768)) == *l.find_class("wall"));
  CHECK(l.class_name_of(0) == "unlabelled");
  CHECK(l.labelled_voxels() == 39 + 4 * 15 + 2 + 3);
  const auto per = l.voxels_per_instance();
  CHECK(per[*l.find_instance("wall")] == 39);
  CHECK(per[*l.find_instance("laptop_cse101")] == 3);
  CHECK(per[*l.find_instance("stapler_cse101")] == 3);
  const auto runs = l.column(111, 201);
  REQUIRE(runs.size() == 2);
  CHECK(runs[0] == sim::LabelRun{32768, 32783, *l.find_instance("desk_cse101")});
}

TEST_CASE("truth labels: names are checked", "[sim]") {
  TruthLabelsBuilder b;
  b.add_instance("Michael Chung", "person");
  CHECK_THROWS_AS(b.add_instance("Michael Chung", "person"), InvalidArgument);
  CHECK_THROWS_AS(b.add_instance("", "person"), InvalidArgument);
  CHECK_THROWS_AS(b.add_instance(" x", "person"), InvalidArgument);
  CHECK_THROWS_AS(b.add_instance("a\nb", "person"), InvalidArgument);
  CHECK_THROWS_AS(b.add_instance("ok", "two words"), InvalidArgument);
  CHECK_THROWS_AS(b.paint({0, 0, 0}, {1, 1, 1}, 0), InvalidArgument);
  CHECK_THROWS_AS(b.paint({0, 0, 0}, {1, 1, 1}, 7), InvalidArgument);
  CHECK(b.add_class("person") == 1);  // existing class: same id
}

TEST_CASE("truth labels: the file round-trips exactly", "[sim]") {
  const auto l = sample();
  const std::string text = l.format();
  CHECK(text.rfind("qaview-truth-labels 1\nresolution 0.05\n", 0) == 0);
  CHECK(TruthLabels::parse(text, "x.labels") == l);
  test::TempDir dir;
  l.save(dir / "t.labels");
  CHECK(TruthLabels::load(dir / "t.labels") == l);
  // Empty labels too.
  const TruthLabels empty(0.1);
  CHECK(TruthLabels::parse(empty.format()) == empty);
  CHECK_THROWS_AS(TruthLabels::load(dir / "missing.labels"), IoError);
}

TEST_CASE("truth labels: malformed files name the file and the field", "[sim]") {
  const std::string good = sample().format();
  auto expect_error = [](const std::string& text, const std::string& where) {
    INFO(text);
    try {
      TruthLabels::parse(text, "bad.labels");
      FAIL("no error");
    } catch (const FormatError& e) {
      CHECK(e.path() == "bad.labels");
      CHECK_THAT(e.where(), Catch::Contains(where));
    }
  };
  auto replace = [&](const std::string& from, const std::string& to) {
    std::string s = good;
    const auto at = s.find(from);
    REQUIRE(at != std::string::npos);
    return s.replace(at, from.size(), to);
  };
  expect_error("", "line 1: header");
  expect_error(replace("qaview-truth-labels 1", "qaview-truth-labels 2"), "line 1: version");
  expect_error(replace("qaview-truth-labels", "octomap"), "line 1: header");
  expect_error(replace("resolution 0.05", "resolution -1"), "line 2: resolution");
  expect_error(replace("resolution 0.05", "resolution abc"), "line 2: resolution");
  expect_error(replace("grid ", "grid 70000 "), "line 3: grid.kx0");
  expect_error(replace("classes 4\n1 wall", "classes 4\n2 wall"), "class id");
  expect_error(replace("1 wall\n2 desk", "1 wall\n2 wall"), "class name");
  expect_error(replace("1 1 wall", "1 9 wall"), "instance class");
  expect_error(replace("2 2 desk_cse101", "2 2 wall"), "instance name");
  expect_error(replace("profiles", "profilez"), "profiles");
  expect_error(good.substr(0, good.size() - 4), "end");  // truncated
  expect_error(good + "junk\n", "end");                  // trailing text
  expect_error(replace("\nend\n", "\n"), "end");         // missing end
  // A row whose repeats do not add up to the width.
  const auto rows_at = good.find("rows ");
  const auto first_row = good.find('\n', rows_at) + 1;
  std::string short_row = good;
  short_row.insert(first_row, "1 0 ");
  expect_error(short_row, "row repeat");
}

TEST_CASE("true world: labels beside the truth are found, of another resolution refused", "[sim]") {
  test::TempDir dir;
  world::VoxelMap v(0.05);
  v.set_occupied({0.025, 0.025, 0.025});
  v.save(dir / "t.bt");
  {
    const auto w = sim::TrueWorld::load(dir / "t.bt");
    CHECK_FALSE(w.has_labels());
    CHECK(w.instance_at(*v.key({0.025, 0.025, 0.025})) == 0);
  }
  TruthLabelsBuilder b(0.05);
  const auto id = b.add_instance("cube", "box");
  const auto k = *v.key({0.025, 0.025, 0.025});
  b.paint({k[0], k[1], k[2]}, {k[0] + 1u, k[1] + 1u, k[2] + 1u}, id);
  b.build().save(dir / "t.labels");
  {
    const auto w = sim::TrueWorld::load(dir / "t.bt");
    CHECK(w.has_labels());
    CHECK(w.instance_at(k) == id);
  }
  TruthLabelsBuilder coarse(0.1);
  coarse.build().save(dir / "coarse.labels");
  try {
    sim::TrueWorld::load(dir / "t.bt", dir / "coarse.labels");
    FAIL("no error");
  } catch (const FormatError& e) {
    CHECK(e.where() == "resolution");
    CHECK_THAT(e.path(), Catch::Contains("coarse.labels"));
  }
  CHECK_THROWS_AS(sim::TrueWorld::load(dir / "t.bt", dir / "none.labels"), IoError);
  CHECK(sim::TrueWorld::sidecar_labels_path("a/truth.bt") == std::filesystem::path("a/truth.labels"));
}
