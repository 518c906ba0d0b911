// The 3D prior W → M3D on a hand-made 5×5 map (0.05 m cells, origin (0, 0)) with two occupied
// cells, (1, 1) and (3, 2). Voxel counts are worked out by hand: a 2.0 m column is 2.0 / 0.05 =
// 40 voxels, a 0.85 m window column the 17 voxels whose centres (0.025 + 0.05 k) lie below 0.85.
#include <catch2/catch.hpp>

#include <algorithm>
#include <map>
#include <set>
#include <tuple>

#include "qaview/core/error.hpp"
#include "qaview/world/prior.hpp"

using namespace qaview::world;
using V2 = Eigen::Vector2d;

namespace {

constexpr double kRes = 0.05;

OccupancyMap tiny_map() {
  MapGeometry g;
  g.width = 5;
  g.height = 5;
  g.resolution = kRes;
  OccupancyMap m(g, kFreeValue);
  m.set_value(1, 1, kOccupiedValue);
  m.set_value(3, 2, kOccupiedValue);
  return m;
}

Structure line_structure(StructureKind kind, LineString line, std::optional<double> height = std::nullopt,
                         bool open = true) {
  Structure s;
  s.kind = kind;
  s.line = std::move(line);
  s.height_m = height;
  s.open = open;
  return s;
}

/// Number of occupied voxels in the column above M2D cell (cx, cy), and checks they are contiguous
/// from the lowest one.
int column(const VoxelMap& v, int cx, int cy, double* bottom = nullptr) {
  int count = 0, first = -1;
  for (int k = 0; k < 100; ++k) {
    const Eigen::Vector3d p((cx + 0.5) * kRes, (cy + 0.5) * kRes, (k + 0.5) * kRes);
    if (v.state(p) == VoxelState::Occupied) {
      if (first < 0) first = k;
      CHECK(k == first + count);  // contiguous
      ++count;
    }
  }
  if (bottom) *bottom = first < 0 ? -1.0 : first * kRes;
  return count;
}

std::set<std::tuple<unsigned, unsigned, unsigned>> occupied(const VoxelMap& v) {
  std::set<std::tuple<unsigned, unsigned, unsigned>> keys;
  v.for_each_occupied([&](const octomap::OcTreeKey& k, const Eigen::Vector3d&) { keys.emplace(k[0], k[1], k[2]); });
  return keys;
}

}  // namespace

TEST_CASE("prior: occupied map cells become 2.0 m walls", "[prior]") {
  const VoxelMap v = build_prior(tiny_map(), SemanticMap{});
  CHECK(v.resolution() == kRes);
  CHECK(v.occupied_count() == 2 * 40);
  CHECK(column(v, 1, 1) == 40);
  CHECK(column(v, 3, 2) == 40);
  CHECK(column(v, 0, 0) == 0);
  CHECK(v.state({0.075, 0.075, 1.975}) == VoxelState::Occupied);
  CHECK(v.state({0.075, 0.075, 2.025}) == VoxelState::Unknown);
  CHECK(v.state({0.075, 0.075, -0.025}) == VoxelState::Unknown);
  const Box3 b = v.bounds();
  CHECK(b.min.isApprox(Eigen::Vector3d(0.05, 0.05, 0.0)));
  CHECK(b.max.isApprox(Eigen::Vector3d(0.2, 0.15, 2.0)));

  PriorOptions raised;
  raised.floor_z_m = 0.5;
  raised.wall_height_m = 1.0;
  const VoxelMap r = build_prior(tiny_map(), SemanticMap{}, raised);
  double bottom = 0;
  CHECK(column(r, 1, 1, &bottom) == 20);
  CHECK(bottom == Approx(0.5));
}

TEST_CASE("prior: windows are walls you can see over", "[prior]") {
  SemanticMap s;
  // A window inside occupied cell (1, 1): the map's 2.0 m column is cut to 0.85 m.
  s.structures.push_back(line_structure(StructureKind::Window, {V2(0.06, 0.075), V2(0.09, 0.075)}));
  // A window on free cell (0, 4) with its own height.
  s.structures.push_back(line_structure(StructureKind::Window, {V2(0.01, 0.225), V2(0.04, 0.225)}, 1.0));
  // A wall over the first window does not raise it again (windows win over walls).
  s.structures.push_back(line_structure(StructureKind::Wall, {V2(0.06, 0.07), V2(0.09, 0.07)}));
  const VoxelMap v = build_prior(tiny_map(), s);
  CHECK(column(v, 1, 1) == 17);
  CHECK(column(v, 0, 4) == 20);
  CHECK(column(v, 3, 2) == 40);
  CHECK(v.occupied_count() == 17 + 20 + 40);
}

TEST_CASE("prior: closed doors block, open doors clear", "[prior]") {
  // A door along the bottom row y = 0.025, through the centres of cells (0..4, 0).
  const LineString bottom_row{V2(0.0125, 0.025), V2(0.2375, 0.025)};
  SECTION("closed: 2.0 m over its 5 cells") {
    SemanticMap s;
    s.structures.push_back(line_structure(StructureKind::Door, bottom_row, std::nullopt, false));
    const VoxelMap v = build_prior(tiny_map(), s);
    for (int cx = 0; cx < 5; ++cx) CHECK(column(v, cx, 0) == 40);
    CHECK(v.occupied_count() == 80 + 5 * 40);
  }
  SECTION("closed with height_m") {
    SemanticMap s;
    s.structures.push_back(line_structure(StructureKind::Door, bottom_row, 1.5, false));
    CHECK(build_prior(tiny_map(), s).occupied_count() == 80 + 5 * 30);
  }
  SECTION("open: nothing") {
    SemanticMap s;
    s.structures.push_back(line_structure(StructureKind::Door, bottom_row, std::nullopt, true));
    CHECK(build_prior(tiny_map(), s).occupied_count() == 80);
  }
  SECTION("open over an occupied map cell clears it") {
    SemanticMap s;
    s.structures.push_back(line_structure(StructureKind::Door, {V2(0.16, 0.125), V2(0.19, 0.125)}));
    const VoxelMap v = build_prior(tiny_map(), s);
    CHECK(column(v, 3, 2) == 0);
    CHECK(v.occupied_count() == 40);
  }
}

TEST_CASE("prior: lines mark every cell they pass through", "[prior]") {
  // From cell-unit (0.5, 0.5) to (2.5, 1.5): crosses x = 1 at y = 0.75, y = 1 at x = 1.5 and
  // x = 2 at y = 1.25, so cells (0,0), (1,0), (1,1), (2,1) (Bresenham would skip (1,0) or (1,1)).
  SemanticMap s;
  s.structures.push_back(line_structure(StructureKind::Wall, {V2(0.025, 0.025), V2(0.125, 0.075)}, 1.0));
  // A wall leaving the map is clipped: cells (4, 3) and (4, 4) only.
  s.structures.push_back(line_structure(StructureKind::Wall, {V2(0.225, 0.175), V2(0.225, 9.0)}, 0.5));
  const VoxelMap v = build_prior(tiny_map(), s);
  CHECK(column(v, 0, 0) == 20);
  CHECK(column(v, 1, 0) == 20);
  CHECK(column(v, 2, 1) == 20);
  CHECK(column(v, 1, 1) == 40);  // a lower wall never lowers a map wall
  CHECK(column(v, 2, 0) == 0);
  CHECK(column(v, 0, 1) == 0);
  CHECK(column(v, 4, 3) == 10);
  CHECK(column(v, 4, 4) == 10);
  CHECK(v.occupied_count() == 3 * 20 + 40 + 40 + 2 * 10);
}

TEST_CASE("prior: furniture and object targets from the class Gaussians", "[prior]") {
  PriorOptions o;
  o.classes = {{"default", {0.5, 0.0, 0.5, 0.0, 0.0, 0.0}},
               {"desk", {0.75, 0.03, 1.0, 0.1, 0.0, 0.0}},
               {"stapler", {0.30, 0.0, 0.10, 0.0, 0.20, 0.0}}};
  SemanticMap s;
  Structure desk;
  desk.kind = StructureKind::Furniture;
  desk.object_class = "desk";
  desk.polygon = Polygon{{V2(0.1, 0.15), V2(0.2, 0.15), V2(0.2, 0.25), V2(0.1, 0.25)}, {}};  // cells (2..3, 3..4)
  s.structures.push_back(desk);
  Structure unknown = desk;  // an unknown class uses `default`: 0.5 m, 10 voxels
  unknown.object_class = "beanbag";
  unknown.polygon = Polygon{{V2(0.0, 0.1), V2(0.05, 0.1), V2(0.05, 0.15), V2(0.0, 0.15)}, {}};  // cell (0, 2)
  s.structures.push_back(unknown);
  TargetPrior stapler;
  stapler.target = "stapler";
  // Box [-0.02, 0.08) × [0.18, 0.28) × [0.20, 0.30): voxel centres x 0.025, 0.075 (cells 0, 1),
  // y 0.225, 0.275 (cells 4, 5 — the latter beyond the map), z 0.225, 0.275: 8 voxels.
  stapler.point = V2(0.03, 0.23);
  s.targets.push_back(stapler);
  TargetPrior person = stapler;  // persons are not in the prior
  person.target = "person";
  s.targets.push_back(person);
  TargetPrior area = stapler;  // area targets are not objects
  area.point.reset();
  area.polygon = Polygon{{V2(0.0, 0.0), V2(0.25, 0.0), V2(0.25, 0.25)}, {}};
  s.targets.push_back(area);

  o.seed = 7;
  const VoxelMap v = build_prior(tiny_map(), s, o);
  const int h = column(v, 2, 3);
  CHECK(h >= static_cast<int>((0.75 - 5 * 0.03) / kRes));
  CHECK(h <= static_cast<int>((0.75 + 5 * 0.03) / kRes) + 1);
  CHECK(column(v, 3, 3) == h);  // one sample per piece of furniture
  CHECK(column(v, 2, 4) == h);
  CHECK(column(v, 3, 4) == h);
  CHECK(column(v, 1, 3) == 0);
  CHECK(column(v, 0, 2) == 10);
  double bottom = 0;
  CHECK(column(v, 0, 4, &bottom) == 2);  // the stapler, on a 0.2 m "table"
  CHECK(bottom == Approx(0.2));
  CHECK(column(v, 1, 4) == 2);
  CHECK(v.occupied_count() == static_cast<std::size_t>(80 + 4 * h + 10 + 8));

  // Furniture heights follow the Gaussian: over many seeds the mean and spread match.
  double sum = 0, sum2 = 0;
  const int n = 60;
  for (int seed = 0; seed < n; ++seed) {
    o.seed = static_cast<std::uint64_t>(seed);
    const double top = column(build_prior(tiny_map(), s, o), 2, 3) * kRes;
    sum += top;
    sum2 += top * top;
  }
  const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
  CHECK(std::abs(mean - 0.75) < 0.03);  // voxel quantisation adds at most half a voxel of bias
  CHECK(sd > 0.01);
  CHECK(sd < 0.06);
}

TEST_CASE("prior: the optional sources say which annotation wrote every voxel", "[prior]") {
  SemanticMap s;
  // A closed door over cells (0..4, 0); the map's occupied cells (1, 1) and (3, 2); a desk on
  // cells (2..3, 3..4) with a stapler target on it (a 0.1 m box over cells (2..3, 3..4)).
  const LineString bottom_row{V2(0.0125, 0.025), V2(0.2375, 0.025)};
  s.structures.push_back(line_structure(StructureKind::Door, bottom_row, std::nullopt, false));
  Structure desk;
  desk.kind = StructureKind::Furniture;
  desk.object_class = "desk";
  desk.polygon = Polygon{{V2(0.1, 0.15), V2(0.2, 0.15), V2(0.2, 0.25), V2(0.1, 0.25)}, {}};
  s.structures.push_back(desk);
  TargetPrior stapler;
  stapler.target = "stapler";
  stapler.point = V2(0.13, 0.18);
  s.targets.push_back(stapler);
  PriorOptions o;
  o.classes = {{"default", {0.5, 0.0, 0.5, 0.0, 0.0, 0.0}},
               {"desk", {0.5, 0.0, 1.0, 0.0, 0.0, 0.0}},
               {"stapler", {0.6, 0.0, 0.1, 0.0, 0.45, 0.0}}};
  std::vector<PriorSourceBox> sources;
  const VoxelMap v = build_prior(tiny_map(), s, o, &sources);
  CHECK(occupied(v) == occupied(build_prior(tiny_map(), s, o)));  // recording changes nothing
  // Every occupied voxel lies in a box, and every voxel of a box is occupied.
  std::set<std::tuple<unsigned, unsigned, unsigned>> covered;
  std::map<std::tuple<unsigned, unsigned, unsigned>, PriorSource> last;
  for (const auto& b : sources) {
    REQUIRE(b.min[0] < b.max[0]);
    for (unsigned x = b.min[0]; x < b.max[0]; ++x)
      for (unsigned y = b.min[1]; y < b.max[1]; ++y)
        for (unsigned z = b.min[2]; z < b.max[2]; ++z) {
          covered.emplace(x, y, z);
          last[{x, y, z}] = b.source;
        }
  }
  CHECK(covered == occupied(v));
  auto source_at = [&](double x, double y, double z) {
    const auto k = *v.key({x, y, z});
    return last.at({k[0], k[1], k[2]});
  };
  CHECK(source_at(0.075, 0.025, 1.0) == PriorSource{PriorSource::Kind::Structure, 0});  // the door
  CHECK(source_at(0.175, 0.125, 1.0) == PriorSource{});                                 // the map's cell
  CHECK(source_at(0.175, 0.225, 0.2) == PriorSource{PriorSource::Kind::Structure, 1});  // the desk
  CHECK(source_at(0.125, 0.175, 0.475) == PriorSource{PriorSource::Kind::Target, 0});   // the stapler, over the desk
  CHECK(source_at(0.125, 0.175, 0.525) == PriorSource{PriorSource::Kind::Target, 0});   // and above it
  // The stapler's box starts inside the desk: those voxels are in both, the stapler's box later.
  CHECK(std::count_if(sources.begin(), sources.end(),
                      [](const auto& b) { return b.source.kind == PriorSource::Kind::Target; }) == 1);
}

TEST_CASE("prior: which Point targets become objects", "[prior]") {
  PriorOptions o;
  o.classes = {{"default", {0.10, 0.0, 0.10, 0.0, 0.0, 0.0}}, {"food", {0.30, 0.0, 0.10, 0.0, 0.20, 0.0}}};
  SemanticMap s;
  auto point = [&](const std::string& symbol, V2 p) {
    TargetPrior t;
    t.target = symbol;
    t.point = p;
    s.targets.push_back(t);
  };
  // Each box is 2 × 2 voxels wide (side 0.1 m, centred off the voxel grid) and 2 voxels high.
  point("food", V2(0.03, 0.23));      // its class: z [0.2, 0.3)
  point("umbrella", V2(0.18, 0.23));  // no class: `default`, z [0, 0.1)
  point("person", V2(0.18, 0.08));    // people are not objects
  point("busy", V2(0.08, 0.08));      // a state, once the knowledge base says so
  double bottom = 0;
  const VoxelMap with_busy = build_prior(tiny_map(), s, o);
  CHECK(column(with_busy, 0, 4, &bottom) == 2);
  CHECK(bottom == Approx(0.2));
  CHECK(column(with_busy, 3, 4, &bottom) == 2);
  CHECK(bottom == Approx(0.0));
  CHECK(column(with_busy, 3, 1) == 0);
  CHECK(column(with_busy, 1, 1) == 40);  // the map wall; the `busy` box covers cells (1..2, 1..2)
  CHECK(column(with_busy, 2, 2) == 2);
  CHECK(with_busy.occupied_count() == 80 + 8 + 8 + 8 - 2);  // the busy box overlaps the wall at (1, 1)

  KnowledgeBaseContents kb;
  kb.targets = {{"busy", TargetKind::State, {"busy"}}, {"food", TargetKind::Object, {"food"}}};
  add_non_object_targets(o, KnowledgeBase::from_contents(kb));
  CHECK(o.non_object_targets.count("busy") == 1);
  CHECK(o.non_object_targets.count("food") == 0);
  const VoxelMap without_busy = build_prior(tiny_map(), s, o);
  CHECK(column(without_busy, 2, 2) == 0);
  CHECK(without_busy.occupied_count() == 80 + 8 + 8);

  // The World overload applies the knowledge base's kinds by itself.
  o.non_object_targets = PriorOptions{}.non_object_targets;
  const World world{WorldManifest{}, tiny_map(), s, KnowledgeBase::from_contents(kb)};
  const VoxelMap from_world = build_prior(world, o);
  CHECK(column(from_world, 2, 2) == 0);
  CHECK(from_world.occupied_count() == without_busy.occupied_count());
}

TEST_CASE("prior: deterministic for a seed, different across seeds", "[prior]") {
  PriorOptions o;
  o.classes["crate"] = {1.0, 0.3, 0.2, 0.08, 0.0, 0.0};
  SemanticMap s;
  for (int i = 0; i < 5; ++i) {
    TargetPrior t;
    t.target = "crate";
    t.point = V2(0.3 * i, 0.11);
    s.targets.push_back(t);
  }
  o.seed = 1;
  const auto a = occupied(build_prior(tiny_map(), s, o));
  const auto b = occupied(build_prior(tiny_map(), s, o));
  o.seed = 2;
  const auto c = occupied(build_prior(tiny_map(), s, o));
  CHECK(a == b);
  CHECK(a != c);
  CHECK(a.size() > 80);
}

TEST_CASE("prior: invalid options name the field", "[prior]") {
  PriorOptions o;
  CHECK_FALSE(o.validate());
  CHECK(PriorOptions::default_object_classes().count("whiteboard") == 1);
  o.wall_height_m = -1;
  REQUIRE(o.validate());
  CHECK_THAT(o.validate()->field, Catch::Matchers::Contains("wall_height_m"));
  CHECK_THROWS_AS(build_prior(tiny_map(), SemanticMap{}, o), qaview::InvalidArgument);
  try {
    build_prior(tiny_map(), SemanticMap{}, o);
  } catch (const qaview::InvalidArgument& e) {
    CHECK(e.parameter() == "PriorOptions::wall_height_m");
  }
  o = PriorOptions{};
  o.classes.erase("default");
  REQUIRE(o.validate());
  CHECK_THAT(o.validate()->message(), Catch::Matchers::Contains("default"));
  o = PriorOptions{};
  o.classes["desk"].height_sigma_m = std::nan("");
  REQUIRE(o.validate());
  CHECK_THAT(o.validate()->field, Catch::Matchers::Contains("classes[desk].height_sigma_m"));
  o = PriorOptions{};
  o.resolution_m = 0;
  REQUIRE(o.validate());
  CHECK_THAT(o.validate()->field, Catch::Matchers::Contains("resolution_m"));
}

TEST_CASE("prior of a rotated map: each cell is a rotated square of voxels", "[prior][yaw]") {
  // A 6 x 4 map of 0.2 m cells turned by 0.5 rad, with two occupied cells, on 0.05 m voxels: a
  // voxel is occupied exactly when its centre lies in an occupied cell (world_to_cell) and below
  // 2.0 m.
  MapGeometry g;
  g.width = 6;
  g.height = 4;
  g.resolution = 0.2;
  g.origin = {0.3, -0.4};
  g.yaw = 0.5;
  OccupancyMap m(g, kFreeValue);
  m.set_value(1, 1, kOccupiedValue);
  m.set_value(4, 2, kOccupiedValue);
  const VoxelMap v = build_prior(m, SemanticMap{});
  std::size_t expected = 0, wrong = 0;
  for (int kx = -40; kx < 60; ++kx)
    for (int ky = -40; ky < 60; ++ky) {
      const Eigen::Vector2d c((kx + 0.5) * kRes, (ky + 0.5) * kRes);
      const Eigen::Vector2i cell = g.world_to_cell(c);
      const bool want = g.contains(cell.x(), cell.y()) && m.state(cell.x(), cell.y()) == CellState::Occupied;
      expected += want ? 40 : 0;
      for (const double z : {0.025, 1.975, 2.025})
        wrong += (v.state({c.x(), c.y(), z}) == VoxelState::Occupied) != (want && z < 2.0) ? 1 : 0;
    }
  CHECK(wrong == 0);
  // A 0.2 m cell holds 16 voxel columns of 0.05 m: about 2 · 16 · 40 voxels.
  CHECK(expected > 2 * 12 * 40);
  CHECK(v.occupied_count() == expected);
}
