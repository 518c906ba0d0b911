// detail::resolve: grounding of a relation in D, co-reference, default office, verdicts and
// the normalised descriptors.
#include <catch2/catch.hpp>

#include <string>

#include "language/detail/relation_templates.hpp"
#include "language/detail/resolver.hpp"
#include "stage_support.hpp"

using namespace qaview;
using language::ParseResult;
using language::Verdict;
using test::chunk_question;

namespace {

ParseResult resolve(const std::string& question, std::size_t max_descriptors = 8,
                    const language::detail::ParserTables& tables = test::small_tables()) {
  const auto c = chunk_question(question, tables);
  const auto relation = language::detail::match_relation(c.clause(), false);
  ParseResult out;
  INFO(question);
  REQUIRE(relation);
  const language::detail::ResolveContext context{tables, nullptr, 0.8, max_descriptors};
  language::detail::resolve(*relation, context, out);
  return out;
}

}  // namespace

TEST_CASE("reject sets the verdict and the reason") {
  ParseResult r;
  r.valid = true;
  language::detail::reject(r, Verdict::UnknownTarget, "why");
  CHECK_FALSE(r.valid);
  CHECK(r.verdict == Verdict::UnknownTarget);
  CHECK(r.reason == "why");
}

TEST_CASE("a grounded relation is valid, with the relation, tense and descriptors summing to 1") {
  auto r = resolve("Is there food in the pantry?");
  REQUIRE(r.valid);
  CHECK(r.verdict == Verdict::Valid);
  CHECK(r.reason.empty());
  CHECK(r.relation == "existential");
  REQUIRE(r.descriptors.size() == 1);
  CHECK(r.descriptors[0].descriptor() == world::Descriptor{"kitchen", "food"});
  CHECK(r.descriptors[0].similarity == Approx(2.0));
  CHECK(r.descriptors[0].score == Approx(1.0));
  r = resolve("Was the lab open?");
  REQUIRE(r.valid);
  CHECK(r.tense == language::Tense::Past);
}

TEST_CASE("co-reference: his / her, X's office, a person where a place was expected") {
  CHECK(resolve("Is Ada in her office?").descriptors.front().location == "r10");
  CHECK(resolve("Is Ada in Bruno's office?").descriptors.front().location == "r11");
  const auto check_on = resolve("Could you check on Bruno?");
  REQUIRE(check_on.valid);
  CHECK(check_on.descriptors.front().descriptor() == world::Descriptor{"r11", "person"});
  CHECK(resolve("Is Bruno in?").descriptors.front().location == "r11");  // default office
}

TEST_CASE("verdicts of relations that cannot be grounded") {
  CHECK(resolve("Is there mail in his office?").verdict == Verdict::UnresolvedPronoun);
  CHECK(resolve("Is there mail in my office?").verdict == Verdict::UnresolvedPronoun);
  CHECK(resolve("Is Cleo in her office?").verdict == Verdict::NoOffice);
  CHECK(resolve("Is Cleo in?").verdict == Verdict::NoOffice);
  CHECK(resolve("Is there a giraffe in the kitchen?").verdict == Verdict::UnknownTarget);
  CHECK(resolve("Is there food in the garage?").verdict == Verdict::UnknownLocation);
  CHECK(resolve("Is Ada in the building?").verdict == Verdict::WholeBuilding);
  CHECK(resolve("Where is Ada?").verdict == Verdict::WholeBuilding);
  CHECK(resolve("Is the kitchen big?").verdict == Verdict::NotInformation);
  const auto several = resolve("Is Ada in the lab or in her office?");
  REQUIRE(several.verdict == Verdict::SeveralLocations);
  REQUIRE(several.descriptors.size() == 2);
  CHECK(several.descriptors[0].score + several.descriptors[1].score == Approx(1.0));
  for (const auto& r : {resolve("Is Cleo in?"), several}) {
    CHECK_FALSE(r.valid);
    CHECK_FALSE(r.reason.empty());
  }
}

TEST_CASE("ambiguous names keep every reading, up to max_descriptors") {
  auto contents = test::small_kb_contents();
  contents.people.push_back({"Ada Lind", {"Ada"}, std::string("r11")});
  const auto kb = world::KnowledgeBase::from_contents(contents);
  const language::detail::ParserTables tables(kb, language::ParserOptions{});
  auto r = resolve("Is Ada in her office?", 8, tables);
  REQUIRE(r.valid);
  REQUIRE(r.descriptors.size() == 2);
  CHECK(r.descriptors[0].location == "r10");  // equal scores: ties by symbol
  CHECK(r.descriptors[1].location == "r11");
  r = resolve("Is Ada in her office?", 1, tables);
  REQUIRE(r.valid);
  REQUIRE(r.descriptors.size() == 1);
  CHECK(r.descriptors[0].score == Approx(1.0));
}
