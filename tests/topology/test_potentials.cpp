// The potentials against values worked out by hand.

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "qaview/core/error.hpp"
#include "qaview/topology/potentials.hpp"

using namespace qaview;
using namespace qaview::topology;

TEST_CASE("potentials equal hand-computed values with the original's parameters") {
  PotentialOptions o;  // r 0.3, α 5, d_V 1.0, β 5, γ 10
  // φO: zero closer than r (and at r), 1 − e^{−α (d − r)} beyond.
  CHECK(obstacle_potential(0.0, o) == 0.0);
  CHECK(obstacle_potential(0.29, o) == 0.0);
  CHECK(obstacle_potential(0.3, o) == 0.0);
  CHECK(obstacle_potential(0.5, o) == Approx(1.0 - std::exp(-1.0)));  // 0.6321
  CHECK(obstacle_potential(0.5, o) == Approx(0.63212).epsilon(1e-4));
  CHECK(obstacle_potential(1.3, o) == Approx(1.0 - std::exp(-5.0)));
  // φV: 1 at d_V, e^{−β |d − d_V|} around it.
  CHECK(view_potential(1.0, o) == 1.0);
  CHECK(view_potential(0.8, o) == Approx(std::exp(-1.0)));
  CHECK(view_potential(1.2, o) == Approx(std::exp(-1.0)));
  CHECK(view_potential(0.5, o) == Approx(0.082085).epsilon(1e-4));
  // φC: 1 on the skeleton, e^{−γ d_C}, 0 without a skeleton.
  CHECK(center_potential(0.0, o) == 1.0);
  CHECK(center_potential(0.1, o) == Approx(std::exp(-1.0)));
  CHECK(center_potential(std::numeric_limits<double>::infinity(), o) == 0.0);
  // φG = φO (φC + φV − φC φV): with φO = 0.5, φC = 0.2, φV = 0.4: 0.5 · (0.6 − 0.08) = 0.26.
  CHECK(goodness_potential(0.5, 0.2, 0.4) == Approx(0.26));
  CHECK(goodness_potential(0.0, 1.0, 1.0) == 0.0);
  CHECK(goodness_potential(1.0, 1.0, 0.0) == 1.0);
}

TEST_CASE("potential maps follow the distance fields cell by cell") {
  DistanceFields f;
  f.geometry.width = 3;
  f.geometry.height = 1;
  f.obstacle = {1, 0, 0};
  f.obstacle_distance = {0.0f, 0.2f, 0.5f};
  f.skeleton = {0, 0, 1};
  f.skeleton_distance = {0.1f, 0.05f, 0.0f};
  PotentialOptions o;
  const PotentialMaps p = compute_potentials(f, o);
  CHECK(p.obstacle[0] == 0.0f);
  CHECK(p.goodness[0] == 0.0f);
  CHECK(p.goodness[1] == 0.0f);  // closer than r
  // Cell 2: φO = 1 − e^{−1}, φV = e^{−2.5}, φC = 1 → φG = φO.
  CHECK(p.obstacle[2] == Approx(0.632120).epsilon(1e-5));
  CHECK(p.view[2] == Approx(std::exp(-2.5)).epsilon(1e-5));
  CHECK(p.center[2] == 1.0f);
  CHECK(p.goodness[2] == Approx(0.632120).epsilon(1e-5));
  CHECK(p.center[1] == Approx(std::exp(-0.5)).epsilon(1e-5));
}

TEST_CASE("invalid potential options name the field") {
  PotentialOptions o;
  CHECK_FALSE(o.validate());
  o.robot_radius_m = -0.1;
  REQUIRE(o.validate());
  CHECK(o.validate()->field == "robot_radius_m");
  o = {};
  o.view_scaling = std::nan("");
  REQUIRE(o.validate());
  CHECK(o.validate()->field == "view_scaling");
  o = {};
  o.obstacle_scaling = 0;
  REQUIRE(o.validate());
  CHECK(o.validate()->field == "obstacle_scaling");
  DistanceFields f;
  f.geometry.width = 1;
  f.geometry.height = 1;
  f.obstacle = {0};
  f.obstacle_distance = {1};
  f.skeleton = {0};
  f.skeleton_distance = {1};
  try {
    compute_potentials(f, o);
    FAIL("no exception");
  } catch (const InvalidArgument& e) {
    CHECK(std::string(e.what()).find("obstacle_scaling") != std::string::npos);
  }
}
