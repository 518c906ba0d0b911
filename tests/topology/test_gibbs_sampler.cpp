// The Gibbs sampler: constraints of its places, determinism, exact bookkeeping, bad input.

#include <catch2/catch.hpp>

#include <atomic>
#include <cmath>
#include <fstream>

#include "office_map.hpp"
#include "qaview/core/error.hpp"
#include "qaview/topology/gibbs_sampler.hpp"
#include "test_support.hpp"

using namespace qaview;
using namespace qaview::topology;

namespace {

struct Setup {
  world::OccupancyMap map;
  DistanceFields fields;
  PotentialMaps potentials;
  std::vector<std::uint8_t> region;
  explicit Setup(const GibbsOptions& o, int rooms = 3) : map(test::office_map(rooms)) {
    fields = compute_distance_fields(map, o.skeleton);
    potentials = compute_potentials(fields, o.potentials);
    region = candidate_region(fields, potentials, o);
  }
};

GibbsOptions quick() {
  GibbsOptions o;
  o.sweeps = 20;
  o.burn_in = 2;
  o.seed = 42;
  return o;
}

std::string parameter_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InvalidArgument& e) {
    return e.parameter();
  }
  return "(no error)";
}

}  // namespace

TEST_CASE("no place is closer than r to an obstacle or closer than the radius to another place") {
  const GibbsOptions o = quick();
  const Setup s(o);
  const SampleResult r = sample_places(s.potentials, s.region, o);
  REQUIRE(r.places.size() > 20);
  const auto& g = s.map.geometry();
  for (std::size_t a = 0; a < r.places.size(); ++a) {
    const std::size_t i = r.places[a];
    CHECK(s.region[i] == 1);
    CHECK(s.fields.obstacle_distance[i] >= o.potentials.robot_radius_m);
    const Eigen::Vector2d pa = g.cell_center(int(i % std::size_t(g.width)), int(i / std::size_t(g.width)));
    for (std::size_t b = a + 1; b < r.places.size(); ++b) {
      const std::size_t j = r.places[b];
      const Eigen::Vector2d pb = g.cell_center(int(j % std::size_t(g.width)), int(j / std::size_t(g.width)));
      CHECK((pa - pb).norm() >= o.neighbourhood_radius_m - 1e-9);
    }
  }
  // Every candidate cell is within reach of a place, or the chain left it empty on purpose:
  // with φ0 = 0.01 almost all of the free space is within the radius of a place.
  std::size_t near = 0, candidates = 0;
  for (std::size_t c = 0; c < s.region.size(); ++c) {
    if (!s.region[c]) continue;
    ++candidates;
    const Eigen::Vector2d pc = g.cell_center(int(c % std::size_t(g.width)), int(c / std::size_t(g.width)));
    for (const std::size_t p : r.places) {
      const Eigen::Vector2d pp = g.cell_center(int(p % std::size_t(g.width)), int(p / std::size_t(g.width)));
      if ((pc - pp).norm() < 1.5) {
        ++near;
        break;
      }
    }
  }
  CHECK(double(near) / double(candidates) > 0.99);
}

TEST_CASE("the incremental log-posterior equals the one computed from scratch") {
  const GibbsOptions o = quick();
  const Setup s(o);
  const SampleResult r = sample_places(s.potentials, s.region, o);
  REQUIRE(r.best_sweep >= o.burn_in);
  CHECK(r.log_posterior == Approx(log_posterior(s.potentials, r.places, o)).epsilon(1e-9));
  CHECK(r.log_posterior == Approx(r.log_posterior_trace[std::size_t(r.best_sweep)]));
  for (int k = o.burn_in; k < o.sweeps; ++k) CHECK(r.log_posterior_trace[std::size_t(k)] <= r.log_posterior);
  // From scratch: two places 0.5 m apart are impossible.
  const auto& g = s.map.geometry();
  const std::size_t a = r.places.front();
  CHECK(std::isinf(log_posterior(s.potentials, {a, a + 10}, o)));
  CHECK(log_posterior(s.potentials, {}, o) == 0.0);
  (void)g;
}

TEST_CASE("the same seed gives the same places, whatever the number of threads") {
  GibbsOptions o = quick();
  const Setup s(o);
  o.threads = 1;
  const SampleResult one = sample_places(s.potentials, s.region, o);
  o.threads = 2;
  const SampleResult two = sample_places(s.potentials, s.region, o);
  o.threads = 0;
  const SampleResult all = sample_places(s.potentials, s.region, o);
  CHECK(one.places == two.places);
  CHECK(one.places == all.places);
  CHECK(one.log_posterior == two.log_posterior);
  CHECK(one.log_posterior_trace == all.log_posterior_trace);
  o.seed = 43;
  const SampleResult other = sample_places(s.potentials, s.region, o);
  CHECK(other.places != one.places);
}

TEST_CASE("the candidate region is the free space connected to the start point") {
  GibbsOptions o = quick();
  Setup s(o);
  const auto& g = s.map.geometry();
  // The office is one component: every cell with φG > 0 is a candidate.
  for (std::size_t i = 0; i < g.size(); ++i) CHECK(s.region[i] == (s.potentials.goodness[i] > 0 ? 1 : 0));
  // Close the first south room's door: seeded inside that room, only the room remains.
  world::OccupancyMap closed = s.map;
  const int xa = 4 + 2, door_x = xa + 30, door_y = 4 + 2 + 80;
  for (int y = door_y; y < door_y + 2; ++y)
    for (int x = door_x; x < door_x + 20; ++x) closed.set_value(x, y, world::kOccupiedValue);
  const DistanceFields f = compute_distance_fields(closed, o.skeleton);
  const PotentialMaps p = compute_potentials(f, o.potentials);
  o.start_point = g.cell_center(xa + 40, 4 + 2 + 40);
  const auto room = candidate_region(f, p, o);
  std::size_t inside = 0, outside = 0;
  for (int y = 0; y < g.height; ++y)
    for (int x = 0; x < g.width; ++x) {
      if (!room[g.index(x, y)]) continue;
      (x >= xa && x < xa + 80 && y >= 6 && y < 86) ? ++inside : ++outside;
    }
  CHECK(inside > 0);
  CHECK(outside == 0);
  // Without a start point the largest component (corridor and the other rooms) is chosen.
  o.start_point.reset();
  const auto largest = candidate_region(f, p, o);
  CHECK(largest[g.index(xa + 40, 46)] == 0);
  CHECK(largest[g.index(100, 100)] == 1);
}

TEST_CASE("bad seeds and options are errors naming the parameter") {
  GibbsOptions o = quick();
  const Setup s(o);
  const auto& g = s.map.geometry();
  o.start_point = Eigen::Vector2d(-50, 0);
  CHECK(parameter_of([&] { candidate_region(s.fields, s.potentials, o); }) == "GibbsOptions::start_point");
  o.start_point = g.cell_center(5, 5);  // on the outer wall
  CHECK(parameter_of([&] { candidate_region(s.fields, s.potentials, o); }) == "GibbsOptions::start_point");
  o.start_point = g.cell_center(1, 1);  // unknown
  CHECK(parameter_of([&] { candidate_region(s.fields, s.potentials, o); }) == "GibbsOptions::start_point");
  o.start_point.reset();
  // A robot too large for every room and the corridor: no candidate cell anywhere.
  GibbsOptions big = o;
  big.potentials.robot_radius_m = 3.0;
  const PotentialMaps none = compute_potentials(s.fields, big.potentials);
  CHECK(parameter_of([&] { candidate_region(s.fields, none, big); }) == "PotentialOptions::robot_radius_m");
  // A seed whose free space has no cell farther than r: a 0.4 m wide closet.
  world::OccupancyMap closet(g, world::kOccupiedValue);
  for (int y = 10; y < 18; ++y)
    for (int x = 10; x < 60; ++x) closet.set_value(x, y, world::kFreeValue);
  for (int y = 100; y < 200; ++y)
    for (int x = 100; x < 200; ++x) closet.set_value(x, y, world::kFreeValue);
  const DistanceFields cf = compute_distance_fields(closet, o.skeleton);
  const PotentialMaps cp = compute_potentials(cf, o.potentials);
  o.start_point = g.cell_center(30, 14);
  CHECK(parameter_of([&] { candidate_region(cf, cp, o); }) == "GibbsOptions::start_point");
  o.start_point.reset();

  GibbsOptions bad = quick();
  bad.sweeps = 0;
  CHECK(parameter_of([&] { sample_places(s.potentials, s.region, bad); }) == "GibbsOptions::sweeps");
  bad = quick();
  bad.neighbourhood_radius_m = std::nan("");
  CHECK(parameter_of([&] { sample_places(s.potentials, s.region, bad); }) == "GibbsOptions::neighbourhood_radius_m");
  bad = quick();
  bad.potentials.robot_radius_m = -1;
  CHECK(parameter_of([&] { sample_places(s.potentials, s.region, bad); }) == "GibbsOptions::potentials.robot_radius_m");
  bad = quick();
  bad.burn_in = bad.sweeps;
  CHECK(parameter_of([&] { sample_places(s.potentials, s.region, bad); }) == "GibbsOptions::burn_in");
  bad = quick();
  bad.empty_potential = 0;
  CHECK(parameter_of([&] { sample_places(s.potentials, s.region, bad); }) == "GibbsOptions::empty_potential");
}

TEST_CASE("the sampler reports progress and stops when cancelled") {
  const GibbsOptions o = quick();
  const Setup s(o);
  std::atomic<bool> cancel{false};
  int reports = 0;
  Progress p;
  p.cancel = &cancel;
  p.report = [&](std::string_view stage, double fraction) {
    CHECK(stage == "sampling");
    CHECK(fraction > 0);
    if (++reports == 3) cancel = true;
  };
  CHECK_THROWS_AS(sample_places(s.potentials, s.region, o, p), Cancelled);
  CHECK(reports == 3);
}

TEST_CASE("the original system's parameter file is read into the options") {
  test::TempDir dir;
  std::ofstream(dir / "p.yaml") << "min_obstacle_dist: 0.35\noptimal_view_dist: 1.2\nmin_voronoi_dist:  0.2\n"
                                   "obstacle_cost_scaling: 4.0\nview_cost_scaling: 6.0\ncenter_cost_scaling: 9.0\n"
                                   "obstacle_cost_weight: 1.0\nview_cost_weight: 2.0\ncenter_cost_weight: 3.0\n"
                                   "sweeps: 50\nseed: 9\n";
  const GibbsOptions o = load_gibbs_params(dir / "p.yaml");
  CHECK(o.potentials.robot_radius_m == 0.35);
  CHECK(o.potentials.view_distance_m == 1.2);
  CHECK(o.skeleton.min_voronoi_dist_m == 0.2);
  CHECK(o.potentials.obstacle_scaling == 4.0);
  CHECK(o.potentials.view_scaling == 6.0);
  CHECK(o.potentials.center_scaling == 9.0);
  CHECK(o.sweeps == 50);
  CHECK(o.seed == 9);
  CHECK(o.neighbourhood_radius_m == 1.0);
  const auto error_of = [&](const std::string& text) -> std::string {
    std::ofstream(dir / "q.yaml") << text;
    try {
      load_gibbs_params(dir / "q.yaml");
    } catch (const FormatError& e) {
      return e.what();
    }
    return "";
  };
  CHECK(error_of("min_obstacle_dist: wide\n").find("key 'min_obstacle_dist'") != std::string::npos);
  CHECK(error_of("min_obstacle_dst: 0.3\n").find("key 'min_obstacle_dst': unknown") != std::string::npos);
  // A value the options refuse names the file's key, not the struct's field.
  CHECK_THAT(error_of("min_obstacle_dist: -0.3\n"), Catch::Contains("key 'min_obstacle_dist': must be finite and > 0"));
  CHECK_THAT(error_of("burn_in: 200\n"), Catch::Contains("key 'burn_in': must be in [0, sweeps)"));
  CHECK_THAT(error_of("sweeps: 2147483648\n"), Catch::Contains("key 'sweeps': must be in [0, 2147483647]"));
  CHECK_THAT(error_of("seed: -1\n"), Catch::Contains("key 'seed': must be in [0,"));
  CHECK_THAT(error_of("sweeps: 20\nsweeps: 30\n"), Catch::Contains("key 'sweeps': given twice"));
  CHECK(error_of("sweeps: 2.5\n").find("key 'sweeps'") != std::string::npos);
  CHECK(error_of("[1, 2]\n").find("q.yaml") != std::string::npos);
}
