// detail::match_relation: which template fires and which phrases it names as target G and
// location L, before grounding.
#include <catch2/catch.hpp>

#include <optional>
#include <string>
#include <vector>

#include "language/detail/relation_templates.hpp"
#include "stage_support.hpp"

using namespace qaview;
using language::detail::Relation;
using test::chunk_question;
using test::Chunked;

namespace {

/// The relation of a one-sentence question (the chunks stay alive in `held`).
std::optional<Relation> relation_of(const std::string& question, Chunked& held, bool anywhere = false) {
  held = chunk_question(question);
  return language::detail::match_relation(held.clause(), anywhere);
}

std::vector<std::string> head_of(const language::detail::NounPhrase* np) {
  return np ? np->head : std::vector<std::string>{"<none>"};
}

}  // namespace

TEST_CASE("existential: is there X in L, there is X in L, has there been X in L") {
  Chunked c;
  auto r = relation_of("Is there food in the kitchen?", c);
  REQUIRE(r);
  CHECK(r->name == "existential");
  CHECK(head_of(r->target) == std::vector<std::string>{"food"});
  REQUIRE(r->loc_pps.size() == 1);
  CHECK(r->loc_pps[0]->np.head == std::vector<std::string>{"kitchen"});
  CHECK(r->location_np == nullptr);
  CHECK_FALSE(r->past);
  CHECK(r->clause_label == "SQ");
  r = relation_of("Were there snacks in the pantry?", c);
  REQUIRE(r);
  CHECK(r->past);
  r = relation_of("Has anyone been in the lab?", c);
  REQUIRE(r);
  CHECK(r->name == "presence");
  CHECK(r->past);
  r = relation_of("Is there food anywhere?", c, true);
  REQUIRE(r);
  CHECK(r->whole_building);
}

TEST_CASE("presence, person-only and fragments") {
  Chunked c;
  auto r = relation_of("Is Ada in the lab?", c);
  REQUIRE(r);
  CHECK(r->name == "presence");
  CHECK(head_of(r->target) == std::vector<std::string>{"ada"});
  r = relation_of("Is Ada in?", c);
  REQUIRE(r);
  CHECK(r->name == "person");
  CHECK(r->default_office);
  r = relation_of("Anyone in the pantry?", c);
  REQUIRE(r);
  CHECK(r->name == "fragment");
  CHECK(r->clause_label == "FRAG");
  r = relation_of("Who is in the kitchen?", c);
  REQUIRE(r);
  CHECK(r->name == "who");
  CHECK(r->target == nullptr);
  CHECK(r->clause_label == "SBARQ");
  r = relation_of("How many people are in the lab?", c);
  REQUIRE(r);
  CHECK(r->name == "count");
  r = relation_of("Is somebody using the boardroom?", c);
  REQUIRE(r);
  CHECK(r->name == "presence");
  CHECK(head_of(r->location_np) == std::vector<std::string>{"boardroom"});
  r = relation_of("Has anyone used the boardroom?", c);
  REQUIRE(r);
  CHECK(r->past);
}

TEST_CASE("state and possession") {
  Chunked c;
  auto r = relation_of("Is the meeting room occupied?", c);
  REQUIRE(r);
  CHECK(r->name == "state");
  REQUIRE(r->state);
  CHECK(r->state->state == std::vector<std::string>{"occupied"});
  CHECK(head_of(r->location_np) == std::vector<std::string>{"meeting", "room"});
  r = relation_of("Is anyone busy in the lab?", c);  // the PP is the location, the subject the target
  REQUIRE(r);
  CHECK(r->name == "presence");
  CHECK(r->state == nullptr);
  CHECK(head_of(r->target) == std::vector<std::string>{"anyone"});
  CHECK(r->loc_pps.size() == 1);
  r = relation_of("Does the kitchen have snacks?", c);
  REQUIRE(r);
  CHECK(r->name == "possession");
  CHECK(head_of(r->target) == std::vector<std::string>{"snacks"});
  CHECK(head_of(r->location_np) == std::vector<std::string>{"kitchen"});
}

TEST_CASE("imperatives, searches and frames before an embedded clause") {
  Chunked c;
  auto r = relation_of("Check the kitchen for snacks.", c);
  REQUIRE(r);
  CHECK(r->name == "imperative");
  CHECK(r->clause_label == "VP");
  CHECK(head_of(r->location_np) == std::vector<std::string>{"kitchen"});
  CHECK(head_of(r->target) == std::vector<std::string>{"snacks"});
  r = relation_of("Find a stapler.", c);
  REQUIRE(r);
  CHECK(r->name == "search");
  CHECK(r->whole_building);
  r = relation_of("Could you check whether anyone is in the lab?", c);
  REQUIRE(r);
  CHECK(r->name == "presence");
  CHECK(r->clause_label == "S");  // embedded
  r = relation_of("Check the lab and the kitchen.", c);
  REQUIRE(r);
  CHECK(r->location_alternatives.size() == 1);
  r = relation_of("In the kitchen, is there food?", c);  // a fronted PP is moved to the end
  REQUIRE(r);
  CHECK(r->name == "existential");
  REQUIRE(r->loc_pps.size() == 1);
  CHECK(r->loc_pps[0]->np.head == std::vector<std::string>{"kitchen"});
}

TEST_CASE("no template fits what is not a check") {
  Chunked c;
  for (const char* q :
       {"What time is it?", "Tell me a joke.", "Is it raining?", "How are you?", "Go to the kitchen."}) {
    INFO(q);
    CHECK_FALSE(relation_of(q, c));
  }
  CHECK_FALSE(language::detail::match_relation({}, false));
}
