// The topological map of the real UW CSE floor 4 with the original system's parameters, and the
// statistics of the original system's own map.

#include <catch2/catch.hpp>

#include "qaview/topology/topology_stats.hpp"
#include "qaview/topology/topomap_builder.hpp"
#include "test_support.hpp"

using namespace qaview;
using namespace qaview::topology;

namespace {
TopomapOptions original_options() {
  TopomapOptions o;
  o.gibbs = load_gibbs_params(test::uw_cse() / "real-floor4-topo-params.yaml");
  o.gibbs.start_point = Eigen::Vector2d(0, 0);
  o.id = "real-floor4";
  return o;
}
StatsOptions stats_options(const TopomapOptions& o) {
  StatsOptions s;
  s.robot_radius_m = o.gibbs.potentials.robot_radius_m;
  s.min_spacing_m = o.gibbs.neighbourhood_radius_m;
  return s;
}
}  // namespace

TEST_CASE("real-floor4: qaview's map has no violations and covers the free space") {
  const world::OccupancyMap map = world::load_occupancy_map(test::uw_cse() / "real-floor4.yaml");
  TopomapOptions o = original_options();
  o.gibbs.sweeps = 30;  // fewer than the benchmark's 100 to stay fast under the sanitizers
  o.gibbs.burn_in = 5;
  const TopomapResult r = build_topological_map(map, o);
  CHECK(o.gibbs.potentials.robot_radius_m == 0.3);
  const TopologyStats s = compute_stats(r.map, map, stats_options(o));
  INFO(format_stats(s));
  CHECK(s.places > 300);
  CHECK(s.violating_places == 0);
  CHECK(s.min_nn_distance_m >= 1.0 - 1e-9);
  CHECK(s.coverage >= 0.999);  // the original's figure
  for (const Place& p : r.map.places) REQUIRE(p.views.size() == 12);
}

TEST_CASE("real-floor4: the statistics of the original system's map match its published figures") {
  const world::OccupancyMap map = world::load_occupancy_map(test::uw_cse() / "real-floor4.yaml");
  const TopologicalMap t = load_topological_map(test::uw_cse() / "real-floor4-topo.yaml");
  const TopologyStats s = compute_stats(t, map, stats_options(original_options()));
  INFO(format_stats(s));
  CHECK(s.places == 337);
  CHECK(s.min_nn_distance_m == Approx(1.000).margin(0.0005));
  CHECK(s.median_nn_distance_m == Approx(1.031).margin(0.0005));
  CHECK(s.coverage >= 0.999);
  CHECK(s.spacing_violations == 0);
}
