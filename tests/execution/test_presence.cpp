// The presence posterior of look-until-sure on hand-made fields: the prior, one and two looks
// over all or part of the field, a detection, each cell counted once per look, the residual
// field, and the options' checks naming the field.
#include <catch2/catch.hpp>

#include <vector>

#include "qaview/core/error.hpp"
#include "qaview/execution/presence.hpp"

using namespace qaview;
using execution::PresenceBelief;
using execution::PresenceOptions;

namespace {

/// A 10 × 1 grid of 1 m cells and an octree of 0.5 m voxels; the field holds one voxel over
/// each of the first `cells` cells, of weight `w(i)`.
struct Scene {
  world::MapGeometry grid{10, 1, 1.0, {0.0, 0.0}, 0.0};
  world::VoxelMap voxels{std::make_unique<octomap::OcTree>(0.5)};
  world::InformationField field;

  Scene(int cells, const std::vector<double>& weights) {
    for (int i = 0; i < cells; ++i) {
      const octomap::OcTreeKey k = voxels.octree().coordToKey(i + 0.5, 0.5, 0.25);
      field.voxels.push_back({k, weights[i]});
      field.total_weight += weights[i];
    }
    std::sort(field.voxels.begin(), field.voxels.end(),
              [](const auto& a, const auto& b) { return world::key_less(a.key, b.key); });
  }
};

}  // namespace

TEST_CASE("one look over the whole field cannot say no, two can (recall 0.9, prior 0.5)") {
  Scene s(4, {1, 1, 1, 1});
  PresenceBelief b(0.5, 0.9);
  b.set_field(s.field, s.voxels, s.grid);
  CHECK(b.p_present() == Approx(0.5));
  CHECK(b.residual_mass() == Approx(1.0));
  const std::vector<std::size_t> all{0, 1, 2, 3};
  CHECK(b.gain(all) == Approx(0.9));
  CHECK(b.observe_absent(all) == Approx(1.0));
  // π M / (π M + 1 − π) with M = 0.1: 0.05 / 0.55.
  CHECK(b.p_present() == Approx(0.05 / 0.55));
  CHECK(b.p_present() > PresenceOptions{}.no_threshold);
  CHECK(b.mass_seen() == Approx(1.0));
  b.observe_absent(all);
  CHECK(b.p_present() == Approx(0.005 / 0.505));
  CHECK(b.p_present() <= PresenceOptions{}.no_threshold);
}

TEST_CASE("a look over part of the field rules out only that part, each cell once") {
  Scene s(4, {3, 1, 0.5, 0.5});  // masses 0.6, 0.2, 0.1, 0.1
  PresenceBelief b(0.5, 0.9);
  b.set_field(s.field, s.voxels, s.grid);
  CHECK(b.mass(0) == Approx(0.6));
  const std::vector<std::size_t> first{0, 0, 0, 7};  // cell 7 lies outside the field
  CHECK(b.observe_absent(first) == Approx(0.6));
  CHECK(b.residual(0) == Approx(0.1));
  CHECK(b.residual(1) == 1.0);
  const double m = 0.6 * 0.1 + 0.4;
  CHECK(b.residual_mass() == Approx(m));
  CHECK(b.p_present() == Approx(0.5 * m / (0.5 * m + 0.5)));
  CHECK(b.mass_seen() == Approx(0.6));
  // The next look's gain counts the residual: cell 0 again is worth little, cell 1 more.
  CHECK(b.gain(std::vector<std::size_t>{0}) == Approx(0.9 * 0.06));
  CHECK(b.gain(std::vector<std::size_t>{1, 1}) == Approx(0.9 * 0.2));
  // The residual field scales each voxel by its column's residual.
  const world::InformationField r = b.residual_field(s.field, s.voxels, s.grid);
  REQUIRE(r.voxels.size() == 4);
  CHECK(r.total_weight == Approx(3 * 0.1 + 1 + 0.5 + 0.5));
}

TEST_CASE("a detection makes P(present) 1, a prior of 0 or 1 stays where it is") {
  Scene s(2, {1, 1});
  PresenceBelief b(0.3, 0.9);
  b.set_field(s.field, s.voxels, s.grid);
  CHECK(b.p_present() == Approx(0.3));
  b.observe_found();
  CHECK(b.found());
  CHECK(b.p_present() == 1.0);
  PresenceBelief certain(1.0, 0.9);
  certain.set_field(s.field, s.voxels, s.grid);
  certain.observe_absent(std::vector<std::size_t>{0, 1});
  CHECK(certain.p_present() == 1.0);
  PresenceBelief never(0.0, 0.9);
  never.set_field(s.field, s.voxels, s.grid);
  CHECK(never.p_present() == 0.0);
}

TEST_CASE("the field's masses follow M3D, the residuals of seen cells stay") {
  Scene s(4, {1, 1, 1, 1});
  PresenceBelief b(0.5, 0.5);
  b.set_field(s.field, s.voxels, s.grid);
  b.observe_absent(std::vector<std::size_t>{0});
  Scene fewer(2, {1, 1});  // M3D changed: only cells 0 and 1 keep field voxels
  b.set_field(fewer.field, fewer.voxels, fewer.grid);
  CHECK(b.mass(0) == Approx(0.5));
  CHECK(b.mass(3) == 0.0);
  CHECK(b.residual_mass() == Approx(0.5 * 0.5 + 0.5));
}

TEST_CASE("priors per target and location, and ranges per target, override the defaults") {
  PresenceOptions o;
  o.prior_by_target["food"] = 0.7;
  o.prior_by_location["kitchen"] = 0.2;
  CHECK(o.prior_for("kitchen", "food") == 0.2);
  CHECK(o.prior_for("lab", "food") == 0.7);
  CHECK(o.prior_for("lab", "stapler") == 0.5);
  CHECK(o.detection_range_for("person") == 15.0);
  CHECK(o.detection_range_for("stapler") == o.detection_range_m);
}

TEST_CASE("out-of-range priors, thresholds and recalls are refused with the field named") {
  const auto field_of = [](const PresenceOptions& o) { return o.validate() ? o.validate()->field : std::string(); };
  PresenceOptions o;
  CHECK_FALSE(o.validate());
  o.prior = 1.5;
  CHECK(field_of(o) == "prior");
  o = {};
  o.prior_by_target["food"] = -0.1;
  CHECK(field_of(o) == "prior_by_target.food");
  o = {};
  o.prior_by_location["kitchen"] = std::nan("");
  CHECK(field_of(o) == "prior_by_location.kitchen");
  o = {};
  o.no_threshold = 0;
  CHECK(field_of(o) == "no_threshold");
  o.no_threshold = 1;
  CHECK(field_of(o) == "no_threshold");
  o = {};
  o.recall = 0;
  CHECK(field_of(o) == "recall");
  o = {};
  o.max_looks = 0;
  CHECK(field_of(o) == "max_looks");
  CHECK_THROWS_AS(PresenceBelief(2.0, 0.9), InvalidArgument);
  CHECK_THROWS_AS(PresenceBelief(0.5, 0.0), InvalidArgument);
}

TEST_CASE("cells no permitted view can see are left out of the mass, and reported") {
  Scene s(4, {1, 1, 1, 1});
  PresenceBelief b(0.5, 0.9);
  const std::unordered_set<std::size_t> observable{0, 1, 2};  // cell 3 lies inside a wall
  b.set_field(s.field, s.voxels, s.grid, &observable);
  CHECK(b.unobservable_mass() == Approx(0.25));
  CHECK(b.mass(3) == 0.0);
  CHECK(b.mass(0) == Approx(1.0 / 3.0));
  b.observe_absent(std::vector<std::size_t>{0, 1, 2});
  b.observe_absent(std::vector<std::size_t>{0, 1, 2});
  CHECK(b.p_present() == Approx(0.005 / 0.505));
}

TEST_CASE("with no observable cell P(present) stays the prior: no look can say no") {
  Scene s(3, {1, 1, 1});
  PresenceBelief b(0.5, 0.9);
  const std::unordered_set<std::size_t> none;
  b.set_field(s.field, s.voxels, s.grid, &none);
  CHECK(b.unobservable_mass() == Approx(1.0));
  b.observe_absent(std::vector<std::size_t>{0, 1, 2});
  CHECK(b.p_present() == Approx(0.5));
}
