// Loads the original system's topological maps of the UW CSE floor.

#include <catch2/catch.hpp>

#include <cmath>

#include "qaview/topology/topological_map.hpp"
#include "test_support.hpp"

using namespace qaview::topology;

TEST_CASE("the original real-floor4 topological maps load with 12 views per place") {
  for (const auto& [name, count] :
       {std::pair{"real-floor4-topo.yaml", 337}, std::pair{"real-floor4_corridor-topo.yaml", 191}}) {
    INFO(name);
    const TopologicalMap m = load_topological_map(qaview::test::uw_cse() / name);
    CHECK(m.id == "real-floor4");
    CHECK(static_cast<int>(m.places.size()) == count);
    for (const Place& p : m.places) {
      REQUIRE(p.views.size() == 12);
      for (std::size_t k = 0; k < 12; ++k) {
        CHECK(p.views[k].x == p.position.x());
        CHECK(std::abs(p.views[k].theta - static_cast<double>(k) * M_PI / 6) < 1e-9);
      }
    }
  }
}
