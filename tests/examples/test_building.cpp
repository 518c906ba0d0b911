// The example building: its files load with the library's loaders, the layout has what the issue
// asks for, it is deterministic, scales, and its ground truth differs from the prior as listed.
#include <catch2/catch.hpp>

#include <fstream>
#include <iterator>
#include <set>

#include <nlohmann/json.hpp>

#include "building_generator.hpp"
#include "qaview/core/error.hpp"
#include "qaview/world/rasterize.hpp"
#include "qaview/world/world.hpp"
#include "test_support.hpp"

using namespace qaview;
using Eigen::Vector2d;
using Eigen::Vector3d;

namespace {

const world::KnowledgeBaseContents& tables() {
  static const auto t = [] {
    const std::filesystem::path d = QAVIEW_EXAMPLE_DATA_DIR;
    return world::read_knowledge_base_csv(d / "people.csv", d / "locations.csv", d / "targets.csv");
  }();
  return t;
}

const examples::Building& building1() {
  static const auto b = examples::generate_building(tables());
  return b;
}

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::size_t count_cells(const world::OccupancyMap& m, world::CellState s) {
  std::size_t n = 0;
  for (int cy = 0; cy < m.height(); ++cy)
    for (int cx = 0; cx < m.width(); ++cx) n += m.state(cx, cy) == s;
  return n;
}

world::CellState cell_at(const world::OccupancyMap& m, const Vector2d& p) {
  const auto c = m.geometry().world_to_cell(p);
  return m.state(c.x(), c.y());
}

bool near_outline(const world::Location& l, const Vector2d& p, double tolerance) {
  const auto box = world::bounding_box(l.area);
  const bool inside_grown = p.x() > box.min.x() - tolerance && p.x() < box.max.x() + tolerance &&
                            p.y() > box.min.y() - tolerance && p.y() < box.max.y() + tolerance;
  const bool inside_shrunk = p.x() > box.min.x() + tolerance && p.x() < box.max.x() - tolerance &&
                             p.y() > box.min.y() + tolerance && p.y() < box.max.y() - tolerance;
  return inside_grown && !inside_shrunk;
}

}  // namespace

TEST_CASE("the example building's files load with the library loaders", "[examples]") {
  test::TempDir dir;
  world::PriorOptions prior;
  prior.seed = 1;
  examples::write_building(building1(), dir.path(), prior);
  const world::World w = world::load_world(dir / "world.yaml");
  CHECK(w.map.width() == building1().map.width());
  CHECK(w.map.values() == building1().map.values());
  CHECK(w.semantics.locations.size() == building1().semantics.locations.size());
  CHECK(w.semantics.structures.size() == building1().semantics.structures.size());
  CHECK(w.knowledge.people().size() == tables().people.size());
  CHECK(w.knowledge.locations().size() == building1().semantics.locations.size());
  const auto truth = world::VoxelMap::load(dir / "truth.bt");
  CHECK(truth.occupied_count() > 0);
  const auto j = nlohmann::json::parse(slurp(dir / "truth.json"));
  CHECK(j.at("format") == "qaview-ground-truth");
  CHECK(j.at("closed_doors").size() == building1().truth.closed_doors.size());
  CHECK(j.at("people_present").size() == building1().truth.people_present.size());
}

TEST_CASE("the floor is about 40 m x 24 m with walls, free inside and unknown outside", "[examples]") {
  const auto& m = building1().map;
  CHECK(m.width() * m.resolution() == Approx(42.0));
  CHECK(m.height() * m.resolution() == Approx(26.0));
  CHECK(cell_at(m, {-0.5, -0.5}) == world::CellState::Unknown);
  CHECK(cell_at(m, {40.5, 12.0}) == world::CellState::Unknown);
  CHECK(cell_at(m, {19.1, 12.0}) == world::CellState::Free);      // central corridor
  CHECK(cell_at(m, {0.02, 12.0}) == world::CellState::Occupied);  // exterior wall
  CHECK(cell_at(m, {3.0, 2.0}) == world::CellState::Occupied);    // partition cse101 | cse102
  // Exterior walls 0.2 m, interior 0.1 m: count the occupied cells across them.
  int exterior = 0, interior = 0;
  for (double x = -0.2; x < 0.3; x += 0.05) exterior += cell_at(m, {x + 0.025, 10.0}) == world::CellState::Occupied;
  for (double x = 2.8; x < 3.2; x += 0.05) interior += cell_at(m, {x + 0.025, 2.0}) == world::CellState::Occupied;
  CHECK(exterior == 4);
  CHECK(interior == 2);
}

TEST_CASE("at least 12 offices, each with a door that is a gap in the wall", "[examples]") {
  const auto& b = building1();
  std::map<std::string, const examples::DoorRecord*> door_of;
  for (const auto& d : b.doors) door_of[d.location] = &d;
  int offices = 0;
  for (const auto& l : b.semantics.locations) {
    if (l.category != "office") continue;
    ++offices;
    INFO(l.id);
    REQUIRE(door_of.count(l.id));
    const auto& d = *door_of.at(l.id);
    const Vector2d mid = 0.5 * (d.a + d.b);
    CHECK((d.b - d.a).norm() == Approx(0.9));
    CHECK(near_outline(l, mid, 0.11));
    CHECK(cell_at(b.map, mid + Vector2d(0, 0.025)) == world::CellState::Free);
    CHECK(cell_at(b.map, mid - Vector2d(0, 0.025)) == world::CellState::Free);
    // Beside the opening the wall is solid.
    CHECK(cell_at(b.map, Vector2d(std::min(d.a.x(), d.b.x()) - 0.1, mid.y() + 0.025)) == world::CellState::Occupied);
    const world::Structure* s = nullptr;
    for (const auto& x : b.semantics.structures)
      if (x.id == d.id) s = &x;
    REQUIRE(s);
    CHECK(s->kind == world::StructureKind::Door);
    CHECK(s->open);
  }
  CHECK(offices >= 12);
}

TEST_CASE("the required rooms exist and the lab has a door and windows onto the corridor", "[examples]") {
  const auto& b = building1();
  std::multiset<std::string> categories;
  for (const auto& l : b.semantics.locations) categories.insert(l.category);
  for (const char* c : {"lab", "conference", "kitchen", "printer", "mail", "reception", "lounge"}) {
    INFO(c);
    CHECK(categories.count(c) == 1);
  }
  CHECK(categories.count("corridor") >= 2);
  const auto* lab = b.semantics.find_location("robotics_lab");
  REQUIRE(lab);
  CHECK(std::any_of(b.doors.begin(), b.doors.end(), [](const auto& d) { return d.location == "robotics_lab"; }));
  int windows = 0;
  const auto* corridor = b.semantics.find_location("corridor_south");
  REQUIRE(corridor);
  for (const auto& s : b.semantics.structures) {
    if (s.kind != world::StructureKind::Window) continue;
    ++windows;
    REQUIRE(s.polygon);
    CHECK(s.height_m.value_or(0) == Approx(0.85));
    const auto box = world::bounding_box(*s.polygon);
    const Vector2d c = 0.5 * (box.min + box.max);
    // Between the lab and the south corridor: the lab just above, the corridor just below.
    CHECK(world::contains(lab->area, c + Vector2d(0, 0.1)));
    CHECK(world::contains(corridor->area, c - Vector2d(0, 0.1)));
  }
  CHECK(windows >= 1);
  // The breakout area opens onto the central corridor: free cells straight across.
  CHECK(cell_at(b.map, {18.0 - 0.025, 12.0}) == world::CellState::Free);
  CHECK(cell_at(b.map, {18.0 + 0.025, 12.0}) == world::CellState::Free);
}

TEST_CASE("every location lies on free or wall cells and locations do not overlap", "[examples]") {
  const auto& b = building1();
  const auto& g = b.map.geometry();
  std::vector<int> owners(g.size(), 0);
  for (const auto& l : b.semantics.locations) {
    INFO(l.id);
    const auto mask = world::location_mask(g, l);
    std::size_t cells = 0, unknown = 0, free = 0;
    for (int cy = 0; cy < g.height; ++cy)
      for (int cx = 0; cx < g.width; ++cx) {
        if (!mask[g.index(cx, cy)]) continue;
        ++cells;
        ++owners[g.index(cx, cy)];
        const auto s = b.map.state(cx, cy);
        unknown += s == world::CellState::Unknown;
        free += s == world::CellState::Free;
      }
    CHECK(cells > 0);
    CHECK(unknown == 0);
    CHECK(free == cells);  // polygons end at the wall faces
    CHECK(cells * g.resolution * g.resolution == Approx(world::area(l.area)).epsilon(0.02));
  }
  CHECK(*std::max_element(owners.begin(), owners.end()) == 1);
}

TEST_CASE("every office of a person is a location, and the targets have priors", "[examples]") {
  const auto& b = building1();
  int with_office = 0;
  std::set<std::string> first_names;
  bool shared_first_name = false;
  for (const auto& p : b.knowledge.people) {
    const std::string first = p.name.substr(0, p.name.find(' '));
    shared_first_name |= !first_names.insert(first).second;
    if (!p.office) continue;
    ++with_office;
    INFO(p.name);
    const auto* l = b.semantics.find_location(*p.office);
    REQUIRE(l);
    CHECK(l->category == "office");
  }
  CHECK(with_office >= 12);
  CHECK(shared_first_name);
  const auto symbols = b.semantics.target_symbols();
  for (const char* t : {"person", "food", "mail", "stapler"}) {
    INFO(t);
    CHECK(std::count(symbols.begin(), symbols.end(), t) == 1);
    const auto d = world::target_distribution(b.map.geometry(), b.semantics, t);
    double sum = 0;
    for (double v : d) sum += v;
    CHECK(sum == Approx(1.0));
  }
  // Every target symbol with a prior is a target of the knowledge base.
  std::set<std::string> kb;
  for (const auto& t : b.knowledge.targets) kb.insert(t.symbol);
  for (const auto& s : symbols) CHECK(kb.count(s));
}

TEST_CASE("the tables and the layout must name the same locations", "[examples]") {
  auto t = tables();
  t.locations.push_back({"cse999", "office", {"room 999"}});
  CHECK_THROWS_AS(examples::generate_building(t), qaview::InvalidArgument);
  auto u = tables();
  u.locations.erase(
      std::find_if(u.locations.begin(), u.locations.end(), [](const auto& l) { return l.symbol == "kitchen"; }));
  CHECK_THROWS_AS(examples::generate_building(u), qaview::InvalidArgument);
  examples::BuildingOptions bad;
  bad.scale = 0;
  CHECK_THROWS_AS(examples::generate_building(tables(), bad), qaview::InvalidArgument);
  REQUIRE(bad.validate());
  CHECK(bad.validate()->field == "scale");
}

TEST_CASE("the same seed writes identical files, another seed another truth", "[examples]") {
  test::TempDir a, b, c;
  examples::BuildingOptions options;
  options.seed = 7;
  world::PriorOptions prior;
  prior.seed = 7;
  examples::write_building(examples::generate_building(tables(), options), a.path(), prior);
  examples::write_building(examples::generate_building(tables(), options), b.path(), prior);
  for (const char* f :
       {"floor.yaml", "floor.pgm", "floor.geojson", "knowledge.sqlite", "world.yaml", "truth.bt", "truth.json"}) {
    INFO(f);
    const auto x = slurp(a / f);
    CHECK(!x.empty());
    CHECK(x == slurp(b / f));
  }
  options.seed = 8;
  const auto other = examples::generate_building(tables(), options);
  CHECK(examples::ground_truth_json(other) != slurp(a / "truth.json"));
  CHECK(other.map.values() == building1().map.values());  // the seed only changes the truth
}

TEST_CASE("scale 4 has four times the free area, with joined corridors", "[examples]") {
  examples::BuildingOptions options;
  options.scale = 4;
  const auto big = examples::generate_building(tables(), options);
  CHECK(big.tiles_x == 2);
  CHECK(big.tiles_y == 2);
  const double f1 = static_cast<double>(count_cells(building1().map, world::CellState::Free));
  const double f4 = static_cast<double>(count_cells(big.map, world::CellState::Free));
  CHECK(f4 / f1 == Approx(4.0).epsilon(0.01));
  CHECK(f4 / f1 > 4.0);  // the openings between tiles add a little
  CHECK(big.semantics.locations.size() == 4 * building1().semantics.locations.size());
  CHECK(big.semantics.find_location("cse201"));
  CHECK(big.semantics.find_location("kitchen_4"));
  // Corridors continue across the tile boundaries.
  CHECK(cell_at(big.map, {40.0, 5.5}) == world::CellState::Free);
  CHECK(cell_at(big.map, {19.1, 24.0}) == world::CellState::Free);
  CHECK(cell_at(big.map, {40.0, 2.0}) == world::CellState::Occupied);
  std::set<std::string> kb;
  for (const auto& l : big.knowledge.locations) kb.insert(l.symbol);
  for (const auto& l : big.semantics.locations) CHECK(kb.count(l.id));
}

TEST_CASE("the ground truth differs from the prior as truth.json lists", "[examples]") {
  const auto& b = building1();
  world::PriorOptions options;
  options.seed = 1;
  const auto prior = world::build_prior(b.map, b.semantics, options);
  const auto truth = examples::build_ground_truth(b, options);
  const auto& t = b.truth;
  REQUIRE(!t.closed_doors.empty());
  REQUIRE(!t.people_present.empty());
  REQUIRE(!t.people_absent.empty());
  auto occupied = [](const world::VoxelMap& m, const Vector3d& p) { return m.state(p) == world::VoxelState::Occupied; };
  const std::set<std::string> closed(t.closed_doors.begin(), t.closed_doors.end());
  for (const auto& d : b.doors) {
    INFO(d.id);
    const Vector2d mid = 0.5 * (d.a + d.b);
    auto door_blocked = [&](const world::VoxelMap& m) {
      return occupied(m, {mid.x(), mid.y() - 0.025, 1.0}) || occupied(m, {mid.x(), mid.y() + 0.025, 1.0});
    };
    CHECK(!door_blocked(prior));
    CHECK(door_blocked(truth) == (closed.count(d.id) == 1));
  }
  for (const auto& p : t.people_present) {
    INFO(p.person << " in " << p.location);
    CHECK(occupied(truth, {p.center.x(), p.center.y(), 1.5}));
    CHECK(occupied(truth, {p.center.x() + 0.15, p.center.y() - 0.15, 0.3}));
    CHECK(!occupied(prior, {p.center.x(), p.center.y(), 1.5}));
    CHECK(!occupied(truth, {p.center.x() + 0.3, p.center.y(), 1.5}));
  }
  int objects_absent = 0, objects_present = 0, whiteboards = 0;
  for (const auto& o : t.objects) {
    INFO(o.object << " in " << o.location);
    if (!o.in_prior) {
      ++whiteboards;
      CHECK(o.object == "whiteboard");
      CHECK(o.location == "breakout_area");
      CHECK(occupied(truth, {o.center.x(), o.center.y(), 1.5}));
      CHECK(!occupied(prior, {o.center.x(), o.center.y(), 1.5}));
      continue;
    }
    // Absent: the voxels the prior gave the object are gone; present: nothing changed there.
    auto count = [&](const world::VoxelMap& m) {
      int n = 0;
      for (double x = -0.3; x < 0.3; x += 0.05)
        for (double y = -0.3; y < 0.3; y += 0.05)
          for (double z = 0.025; z < 2.0; z += 0.05) n += occupied(m, {o.center.x() + x, o.center.y() + y, z});
      return n;
    };
    const int in_prior = count(prior), in_truth = count(truth);
    if (o.present) {
      CHECK(in_truth == in_prior);
      ++objects_present;
    } else {
      CHECK(in_truth <= in_prior);
      objects_absent += in_truth < in_prior;  // objects inside their support's column (mail on shelves) stay hidden
    }
  }
  CHECK(whiteboards == 1);
  CHECK(objects_present > 0);
  CHECK(objects_absent > 0);
  // Away from the listed differences the two are the same: walls far from any door.
  CHECK(occupied(truth, {3.0, 2.0, 1.9}));
  CHECK(occupied(prior, {3.0, 2.0, 1.9}));
  // Under a window the wall stops at the sill, in both.
  CHECK(occupied(truth, {2.0, 6.575, 0.5}));
  CHECK(!occupied(truth, {2.0, 6.575, 1.2}));
  CHECK(!occupied(truth, {2.0, 6.625, 1.2}));
  CHECK(!occupied(prior, {2.0, 6.625, 1.2}));
}
