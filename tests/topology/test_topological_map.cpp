// The topological map's YAML format: round trip, the original system's layout, and errors.

#include <catch2/catch.hpp>

#include <fstream>

#include "qaview/core/error.hpp"
#include "qaview/topology/topological_map.hpp"
#include "test_support.hpp"

using namespace qaview;
using namespace qaview::topology;

namespace {
void write(const std::filesystem::path& p, const std::string& s) {
  std::ofstream(p) << s;
}

std::string error_of(const std::filesystem::path& p) {
  try {
    load_topological_map(p);
  } catch (const FormatError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST_CASE("the original system's YAML layout loads, with places at their views' position") {
  test::TempDir dir;
  write(dir / "t.yaml", R"(id: floor
places:
  - id: 1
    metric_map_id: floor
    views:
      - id: 1
        x: 1.5
        y: -2.25
        theta: 0
      - theta: 0.5235987755982988
        id: 2
        y: -2.25
        x: 1.5
  - id: 7
    metric_map_id: floor
    views:
      - {id: 3, x: 4, y: 5, theta: 3.14}
)");
  const TopologicalMap m = load_topological_map(dir / "t.yaml");
  CHECK(m.id == "floor");
  CHECK(m.metric_map_id == "floor");
  REQUIRE(m.places.size() == 2);
  CHECK(m.places[0].id == 1);
  CHECK(m.places[0].position.x() == 1.5);
  CHECK(m.places[0].position.y() == -2.25);
  REQUIRE(m.places[0].views.size() == 2);
  CHECK(m.places[0].views[1].id == 2);
  CHECK(m.places[0].views[1].place_id == 1);
  CHECK(m.places[0].views[1].theta == 0.5235987755982988);
  CHECK(m.places[1].position.x() == 4);
  CHECK(m.viewpoints().size() == 3);
  CHECK(m.edges.empty());
}

TEST_CASE("save then load gives the same map, bit for bit") {
  test::TempDir dir;
  TopologicalMap m;
  m.id = "a map";
  m.metric_map_id = "a map";
  for (int i = 0; i < 3; ++i) {
    Place p;
    p.id = i + 1;
    p.position = {0.1 * i + 1.0 / 3.0, -7.05 * i};
    for (int k = 0; k < 12; ++k)
      p.views.push_back({i * 12 + k + 1, p.id, p.position.x(), p.position.y(), k * 0.5235987755982988});
    m.places.push_back(p);
  }
  m.edges.push_back({1, 2, 7.0500000001});
  m.edges.push_back({2, 3, 1.0 / 7.0});
  save_topological_map(m, dir / "m.yaml");
  const TopologicalMap back = load_topological_map(dir / "m.yaml");
  CHECK(back.id == m.id);
  REQUIRE(back.places.size() == 3);
  for (std::size_t i = 0; i < 3; ++i) {
    CHECK(back.places[i].id == m.places[i].id);
    CHECK(back.places[i].position == m.places[i].position);
    REQUIRE(back.places[i].views.size() == 12);
    for (std::size_t k = 0; k < 12; ++k) {
      CHECK(back.places[i].views[k].id == m.places[i].views[k].id);
      CHECK(back.places[i].views[k].theta == m.places[i].views[k].theta);
      CHECK(back.places[i].views[k].x == m.places[i].views[k].x);
    }
  }
  REQUIRE(back.edges.size() == 2);
  CHECK(back.edges[0].a == 1);
  CHECK(back.edges[1].b == 3);
  CHECK(back.edges[1].length_m == 1.0 / 7.0);
}

TEST_CASE("malformed topological maps name the file and the place or view at fault") {
  test::TempDir dir;
  write(dir / "a.yaml",
        "id: x\nplaces:\n  - id: 1\n    views:\n      - {id: 1, x: 0, y: 0, theta: 0}\n  - id: 2\n    views:\n      - "
        "{id: 2, x: 1, theta: 0}\n");
  const std::string a = error_of(dir / "a.yaml");
  CHECK(a.find("a.yaml") != std::string::npos);
  CHECK(a.find("places[1].views[0].y") != std::string::npos);

  write(dir / "b.yaml", "id: x\nplaces:\n  - id: 1\n    views:\n      - {id: 1, x: 0, y: zero, theta: 0}\n");
  CHECK(error_of(dir / "b.yaml").find("places[0].views[0].y") != std::string::npos);

  write(dir / "c.yaml", "id: x\nplaces:\n  - id: 1\n    views: []\n");
  CHECK(error_of(dir / "c.yaml").find("places[0]") != std::string::npos);

  write(dir / "d.yaml", "id: x\n");
  CHECK(error_of(dir / "d.yaml").find("places") != std::string::npos);

  write(dir / "e.yaml",
        "id: x\nplaces:\n  - id: 1\n    views:\n      - {id: 1, x: 0, y: 0, theta: 0}\n  - id: 1\n    views:\n      - "
        "{id: 2, x: 0, y: 0, theta: 0}\n");
  CHECK(error_of(dir / "e.yaml").find("places[1].id") != std::string::npos);

  write(dir / "f.yaml", "id: x\nplaces: [\n");
  CHECK(error_of(dir / "f.yaml").find("line") != std::string::npos);

  write(dir / "g.yaml", "id: x\nplaces:\n  - id: 1\n    views:\n      - {id: 1, x: .nan, y: 0, theta: 0}\n");
  CHECK(error_of(dir / "g.yaml").find("places[0].views[0].x") != std::string::npos);

  write(dir / "h.yaml", "id: x\nplaces:\n  - id: 1\n    x: 0\n    y: 0\nedges:\n  - {a: 1, b: 9}\n");
  CHECK(error_of(dir / "h.yaml").find("edges[0]") != std::string::npos);

  CHECK_THROWS_AS(load_topological_map(dir / "missing.yaml"), IoError);
}
