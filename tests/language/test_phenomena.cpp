// Issue #16 without WordNet (use_wordnet = false, so the results do not depend on the data being
// installed): modifiers on the target, how each phrase matched, parts and features of a place,
// qualifiers D cannot resolve, and what is not an information check.
#include <catch2/catch.hpp>

#include <string>
#include <vector>

#include "qaview/language/question_parser.hpp"
#include "small_kb.hpp"

using namespace qaview;
using language::MatchedVia;
using language::ParseResult;
using language::QuestionParser;
using language::Verdict;

namespace {

language::ParserOptions no_wordnet() {
  language::ParserOptions o;
  o.use_wordnet = false;
  return o;
}

/// The small knowledge base plus coffee, and (with `two_kitchens`) a second kitchen upstairs.
world::KnowledgeBase kb(bool two_kitchens) {
  auto c = test::small_kb_contents();
  c.targets.push_back({"coffee", world::TargetKind::Object, {"coffee"}});
  if (two_kitchens) c.locations.push_back({"kitchen2", "kitchen", {"kitchen 2", "upstairs kitchen"}});
  return world::KnowledgeBase::from_contents(c);
}

const QuestionParser& parser() {
  static const world::KnowledgeBase k = kb(false);
  static const QuestionParser p(k, no_wordnet());
  return p;
}

const QuestionParser& two_kitchens() {
  static const world::KnowledgeBase k = kb(true);
  static const QuestionParser p(k, no_wordnet());
  return p;
}

ParseResult top(const QuestionParser& p, const std::string& q, const std::string& location, const std::string& target) {
  ParseResult r = p.parse(q);
  INFO(q << "\n" << language::to_json(r));
  REQUIRE(r.valid);
  CHECK(r.descriptors.front().location == location);
  CHECK(r.descriptors.front().target == target);
  return r;
}

ParseResult rejected(const QuestionParser& p, const std::string& q, Verdict verdict) {
  ParseResult r = p.parse(q);
  INFO(q << "\n" << language::to_json(r));
  CHECK_FALSE(r.valid);
  CHECK(r.verdict == verdict);
  CHECK_FALSE(r.reason.empty());
  return r;
}

}  // namespace

TEST_CASE("a modifier on the target keeps the head noun and is reported") {
  CHECK(top(parser(), "Is there fresh coffee in the kitchen?", "kitchen", "coffee").modifiers ==
        std::vector<std::string>{"fresh"});
  CHECK(top(parser(), "Are there any leftover snacks in the pantry?", "kitchen", "food").modifiers ==
        std::vector<std::string>{"leftover"});
  CHECK(top(parser(), "Is there some warm coffee in the boardroom?", "meeting", "coffee").modifiers ==
        std::vector<std::string>{"warm"});
  CHECK(top(parser(), "Is the big stapler in the lab?", "lab", "stapler").modifiers == std::vector<std::string>{"big"});
  CHECK(top(parser(), "Is there a hot fresh coffee in the lab?", "lab", "coffee").modifiers ==
        std::vector<std::string>{"hot", "fresh"});
  // No modifier when the phrase is a name, and names of people are never set aside.
  CHECK(top(parser(), "Is there coffee in the kitchen?", "kitchen", "coffee").modifiers.empty());
  CHECK(top(parser(), "Is Bruno Vael in his office?", "r11", "person").modifiers.empty());  // a typo, not a modifier
  rejected(parser(), "Is there a fresh giraffe in the kitchen?", Verdict::UnknownTarget);
}

TEST_CASE("matched_via says how each phrase matched D") {
  auto r = top(parser(), "Is there food in the kitchen?", "kitchen", "food");
  CHECK(r.descriptors.front().location_via == MatchedVia::Name);
  CHECK(r.descriptors.front().target_via == MatchedVia::Name);
  r = top(parser(), "Are there snacks in the pantry?", "kitchen", "food");
  CHECK(r.descriptors.front().location_via == MatchedVia::Alias);
  CHECK(r.descriptors.front().target_via == MatchedVia::Alias);
  r = top(parser(), "Is there fod in the kitchn?", "kitchen", "food");
  CHECK(r.descriptors.front().location_via == MatchedVia::Fuzzy);
  CHECK(r.descriptors.front().target_via == MatchedVia::Fuzzy);
  r = top(parser(), "Is Ada Quist in her office?", "r10", "person");
  CHECK(r.descriptors.front().location_via == MatchedVia::Reference);
  CHECK(r.descriptors.front().target_via == MatchedVia::Name);
  CHECK(top(parser(), "Is Ada in?", "r10", "person").descriptors.front().target_via == MatchedVia::Alias);
  CHECK(top(parser(), "Is anyone in the lab?", "lab", "person").descriptors.front().target_via == MatchedVia::Implied);
  CHECK(top(parser(), "Please check the pantry.", "kitchen", "any").descriptors.front().target_via ==
        MatchedVia::Implied);
  const std::string json = language::to_json(r);
  CHECK(json.find("\"matched_via\": {\n        \"location\": \"reference\",\n        \"target\": \"name\"") !=
        std::string::npos);
  CHECK(language::to_string(MatchedVia::WordNet) == "wordnet");
}

TEST_CASE("parts and features of a place ground to (place, state)") {
  CHECK(top(parser(), "Is the door to the lab open?", "lab", "door_open").part == "door");
  CHECK(top(parser(), "Is the window of the mail room open?", "mail", "door_open").part == "window");
  CHECK(top(parser(), "Is the boardroom's door open?", "meeting", "door_open").part == "door");
  CHECK(top(parser(), "Is the boardroom door open?", "meeting", "door_open").part == "door");
  CHECK(top(parser(), "Is Bruno's door open?", "r11", "door_open").part == "door");
  CHECK(top(parser(), "Is the door of Ada's office open?", "r10", "door_open").part == "door");
  CHECK(top(parser(), "Are the blinds in the meeting room open?", "meeting", "door_open").part == "blinds");
  CHECK(top(parser(), "Is the window open in the lab?", "lab", "door_open").part == "window");
  // A door as the thing looked for is a target, not a part of the place.
  CHECK(rejected(parser(), "Is there a door in the lab?", Verdict::UnknownTarget).part.empty());
  CHECK(top(parser(), "Is the lab open?", "lab", "door_open").part.empty());
}

TEST_CASE("qualifiers D cannot resolve: one candidate, the one named, or ambiguous") {
  auto r = top(parser(), "Is there food in the second-floor kitchen?", "kitchen", "food");
  REQUIRE(r.qualifiers.size() == 1);
  CHECK(r.qualifiers[0].text == "second-floor");
  CHECK_FALSE(r.qualifiers[0].verified);
  r = top(parser(), "Is anyone in the lab downstairs?", "lab", "person");
  REQUIRE(r.qualifiers.size() == 1);
  CHECK(r.qualifiers[0].text == "downstairs");
  r = top(parser(), "Is the big boardroom busy?", "meeting", "occupied");
  REQUIRE(r.qualifiers.size() == 1);
  CHECK(r.qualifiers[0].text == "big");
  CHECK(top(parser(), "Is there food in the kitchen?", "kitchen", "food").qualifiers.empty());
  CHECK(top(parser(), "Is there food in the kitchn?", "kitchen", "food").qualifiers.empty());  // a typo
  // Two kitchens: the qualifier chooses, through a name or an ordinal, or the question is ambiguous.
  CHECK(
      top(two_kitchens(), "Is there food in the upstairs kitchen?", "kitchen2", "food").qualifiers.empty());  // a name
  CHECK(top(two_kitchens(), "Is there food in the kitchen upstairs?", "kitchen2", "food").qualifiers.empty());
  r = top(two_kitchens(), "Is there food in the second kitchen?", "kitchen2", "food");
  REQUIRE(r.qualifiers.size() == 1);
  CHECK(r.qualifiers[0].verified);
  r = rejected(two_kitchens(), "Is there food in the big kitchen?", Verdict::Ambiguous);
  REQUIRE(r.descriptors.size() == 2);
  CHECK(r.descriptors[0].location != r.descriptors[1].location);
  CHECK(r.reason.find("'big'") != std::string::npos);
  CHECK(language::to_string(Verdict::Ambiguous) == "ambiguous");
  CHECK(top(two_kitchens(), "Is there food in the kitchen?", "kitchen", "food").qualifiers.empty());
}

TEST_CASE("qualities, opinions, hypotheticals and advice are not information checks") {
  for (const char* q : {"Is Ada nice?", "Is Bruno friendly?", "Is Ada Quist smart?", "Is the pantry clean?"}) {
    const auto r = rejected(parser(), q, Verdict::NotInformation);
    CHECK(r.reason.find("quality") != std::string::npos);
  }
  CHECK(rejected(parser(), "Is the coffee in the kitchen good?", Verdict::NotInformation).reason.find("opinion") !=
        std::string::npos);
  rejected(parser(), "Is Ada a good teacher?", Verdict::NotInformation);
  for (const char* q : {"What if there is no food in the kitchen?", "If Ada were in her office, would she answer?",
                        "Would Bruno be in his office if I called?", "Suppose the lab is empty, is Ada in?"})
    CHECK(rejected(parser(), q, Verdict::NotInformation).reason.find("hypothetical") != std::string::npos);
  for (const char* q : {"Should I check the kitchen for snacks?", "Is it a good idea to look in the lab?",
                        "What do you recommend in the kitchen?", "Shall we look in the boardroom?"})
    CHECK(rejected(parser(), q, Verdict::NotInformation).reason.find("advice") != std::string::npos);
  for (const char* q : {"Do you think the lab is busy?", "Do you like the boardroom?", "In your opinion, is Ada in?"})
    CHECK(rejected(parser(), q, Verdict::NotInformation).reason.find("opinion") != std::string::npos);
  // Checks that look alike stay checks.
  top(parser(), "Could you check if Ada is in?", "r10", "person");
  top(parser(), "Can you tell me if there is food in the kitchen?", "kitchen", "food");
  top(parser(), "I wonder if Bruno is in his office.", "r11", "person");
  top(parser(), "Is Ada busy?", "r10", "person");
  top(parser(), "Is Ada in?", "r10", "person");
}

TEST_CASE("has there been X in L is an existential question about the past") {
  const auto r = top(parser(), "Has there been mail in the mail room?", "mail", "mail");
  CHECK(r.relation == "existential");
  CHECK(r.tense == language::Tense::Past);
  CHECK(top(parser(), "Have there been any snacks in the pantry today?", "kitchen", "food").retrospective());
}

TEST_CASE("without WordNet an unlisted noun stays unknown, and the accessor says why") {
  const auto& p = parser();
  CHECK_FALSE(p.wordnet_available());
  CHECK(p.wordnet_status().find("use_wordnet") != std::string::npos);
  rejected(p, "Are there donuts in the pantry?", Verdict::UnknownTarget);
  language::ParserOptions missing;
  missing.wordnet_dir = "/nonexistent/wordnet";
  const auto k = kb(false);
  const QuestionParser q(k, missing);
  CHECK_FALSE(q.wordnet_available());
  CHECK(q.wordnet_status().find("/nonexistent/wordnet") != std::string::npos);
  const auto r = rejected(q, "Are there donuts in the pantry?", Verdict::UnknownTarget);
  CHECK(r.reason.find("WordNet") != std::string::npos);
  top(q, "Is there food in the kitchen?", "kitchen", "food");  // the rest works
  language::ParserOptions bad;
  bad.wordnet_max_depth = -1;
  CHECK(bad.validate().find("wordnet_max_depth") == 0);
  bad = {};
  bad.wordnet_similarity = 1.0;
  CHECK(bad.validate().find("wordnet_similarity") == 0);
  bad = {};
  bad.wordnet_dir.clear();
  CHECK(bad.validate().find("wordnet_dir") == 0);
}
