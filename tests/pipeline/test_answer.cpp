// answer(): the facade scores exactly as the scorer does, combines descriptors by Eq. 3 / Eq. 2,
// refuses invalid questions, and serialises itself.
#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include "example_scene.hpp"
#include "qaview/base/scene_field.hpp"
#include "qaview/core/error.hpp"
#include "qaview/pipeline/answer.hpp"

using namespace qaview;
using test::example_scene;

namespace {

double score_of(const visibility::ScoreResult& r, int viewpoint_id) {
  for (const auto& v : r.ranked)
    if (v.viewpoint_id == viewpoint_id) return v.score;
  FAIL("no viewpoint " << viewpoint_id);
  return 0;
}

}  // namespace

TEST_CASE("a descriptor scores exactly as ViewpointScorer on the scene") {
  const world::Descriptor z{"kitchen", "food"};
  const auto r = pipeline::answer(example_scene(), base::Query::about(z));
  REQUIRE(r.valid());
  REQUIRE(r.descriptors.size() == 1);
  CHECK(r.descriptors[0].probability == 1.0);
  const visibility::ViewpointScorer scorer(example_scene().voxels, example_scene().topomap.viewpoints(),
                                           example_scene().camera);
  const auto direct = scorer.score(base::scene_field(example_scene(), example_scene().voxels, z));
  REQUIRE(r.score.ranked.size() == direct.ranked.size());
  for (std::size_t i = 0; i < direct.ranked.size(); ++i) {
    CHECK(r.score.ranked[i].viewpoint_id == direct.ranked[i].viewpoint_id);
    CHECK(r.score.ranked[i].score == direct.ranked[i].score);  // bit-identical
  }
  REQUIRE(r.score.best);
  CHECK(r.score.status == visibility::ScoreStatus::Ok);
  CHECK(r.rays_per_viewpoint == 10000u);
}

TEST_CASE("a state of a place without a prior is weighed by where people would be") {
  // "occupied" / "empty" are targets of kind state with no prior in the example building.
  const auto& s = example_scene();
  const auto occupied = base::scene_field(s, s.voxels, {"conference_room", "occupied"});
  const auto person = base::scene_field(s, s.voxels, {"conference_room", "person"});
  CHECK(occupied.voxels.size() > 0);
  CHECK(occupied.voxels.size() == person.voxels.size());
  CHECK(occupied.total_weight == person.total_weight);
  CHECK(base::scene_field(s, s.voxels, {"conference_room", "empty"}).total_weight == person.total_weight);
  const auto r = pipeline::answer(s, base::Query::ask("Was the breakout area occupied?"));
  REQUIRE(r.valid());
  CHECK(r.descriptors.front().descriptor.target == "occupied");
  CHECK(r.score.best);
  CHECK(base::field_descriptor(s, {"conference_room", "empty"}) == world::Descriptor{"conference_room", "person"});
  CHECK(base::field_descriptor(s, {"kitchen", "food"}) == world::Descriptor{"kitchen", "food"});
  // An object without a prior is still refused.
  CHECK_THROWS_AS(base::scene_field(s, s.voxels, {"conference_room", "no_such_target"}), InvalidArgument);
}

TEST_CASE("an ambiguous question weighs both descriptors: max (Eq. 3), sum (Eq. 2), best") {
  const auto q = base::Query::ask("Is Mike in his office?");
  pipeline::AnswerOptions max, sum, best;
  sum.combination = base::Combination::Sum;
  best.combination = base::Combination::Best;
  const auto rm = pipeline::answer(example_scene(), q, max);
  const auto rs = pipeline::answer(example_scene(), q, sum);
  const auto rb = pipeline::answer(example_scene(), q, best);
  REQUIRE(rm.valid());
  REQUIRE(rm.descriptors.size() == 2);  // two people called Mike, two offices
  CHECK(rb.descriptors.size() == 1);
  CHECK(rm.descriptors[0].probability + rm.descriptors[1].probability == Approx(1.0));
  // Each descriptor alone, to check the combination viewpoint by viewpoint.
  std::vector<visibility::ScoreResult> alone;
  for (const auto& d : rm.descriptors)
    alone.push_back(pipeline::answer(example_scene(), base::Query::about(d.descriptor)).score);
  for (const auto& v : rm.score.ranked) {
    const double a = score_of(alone[0], v.viewpoint_id) * rm.descriptors[0].probability;
    const double b = score_of(alone[1], v.viewpoint_id) * rm.descriptors[1].probability;
    CHECK(v.score == std::max(a, b));
    CHECK(score_of(rs.score, v.viewpoint_id) == Approx(a + b).epsilon(1e-12));
    CHECK(score_of(rb.score, v.viewpoint_id) == score_of(alone[0], v.viewpoint_id));
  }
  // Each office has its own v*; the combined v* is one of them.
  REQUIRE(rm.descriptors[0].best);
  REQUIRE(rm.descriptors[1].best);
  REQUIRE(rm.score.best);
  CHECK((rm.score.best->viewpoint_id == rm.descriptors[0].best->viewpoint_id ||
         rm.score.best->viewpoint_id == rm.descriptors[1].best->viewpoint_id));
}

TEST_CASE("a question that is not one a viewpoint answers scores nothing") {
  const auto r = pipeline::answer(example_scene(), base::Query::ask("What time is it?"));
  CHECK_FALSE(r.valid());
  REQUIRE(r.parse);
  CHECK(r.parse->verdict == language::Verdict::NotInformation);
  CHECK(r.score.ranked.empty());
  const auto j = nlohmann::json::parse(pipeline::to_json(r));
  CHECK(j["status"] == "not_a_question");
  CHECK(j["valid"] == false);
  CHECK_THROWS_AS(pipeline::answer_figure(example_scene(), r), InvalidArgument);
}

TEST_CASE("bad queries are typed errors") {
  CHECK_THROWS_AS(pipeline::answer(example_scene(), base::Query{}), InvalidArgument);
  CHECK_THROWS_WITH(pipeline::answer(example_scene(), base::Query::about({"no_such_room", "any"})),
                    Catch::Contains("no_such_room"));
  CHECK_THROWS_AS(base::combine_scores({}, {}, base::Combination::Max), InvalidArgument);
}

TEST_CASE("to_json and to_text describe the answer") {
  const auto r = pipeline::answer(example_scene(), base::Query::ask("Is there food in the kitchen?"));
  REQUIRE(r.valid());
  const auto j = nlohmann::json::parse(pipeline::to_json(r));
  CHECK(j["status"] == "ok");
  CHECK(j["location"] == "kitchen");
  CHECK(j["target"] == "food");
  CHECK(j["viewpoints"].size() == r.score.ranked.size());
  CHECK(j["best"]["viewpoint_id"] == r.score.best->viewpoint_id);
  CHECK(j["parse"]["valid"] == true);
  CHECK(j["descriptors"][0]["probability"] == 1.0);
  CHECK(j["combination"] == "max");
  const std::string text = pipeline::to_text(r, 3);
  CHECK_THAT(text, Catch::StartsWith("location kitchen, target food:"));
  CHECK_THAT(text, Catch::Contains("  3. viewpoint"));
  const auto img = pipeline::answer_figure(example_scene(), r);
  CHECK(img.width() > 100);
}

TEST_CASE("the facade parses a question once, with its asker") {
  const auto r = pipeline::answer(example_scene(), base::Query::ask("Is my office empty?", "Michael Chung"));
  REQUIRE(r.parse);
  INFO(r.parse->reason);
  REQUIRE(r.valid());
  CHECK(r.parse->asker == "Michael Chung");
  REQUIRE_FALSE(r.descriptors.empty());
  CHECK(r.descriptors.front().descriptor.location == "cse101");
  CHECK_FALSE(pipeline::answer(example_scene(), base::Query::ask("Is my office empty?")).valid());
}
