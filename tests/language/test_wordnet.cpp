// The WordNet step on the real WordNet 3.0 data (skipped when /usr/share/wordnet is absent):
// the database reader, the targets' senses, matching unlisted nouns, and the parser with it.
#include <catch2/catch.hpp>

#include <string>
#include <thread>
#include <vector>

#include "language/detail/wordnet.hpp"
#include "language/detail/wordnet_targets.hpp"
#include "qaview/core/error.hpp"
#include "qaview/language/question_parser.hpp"
#include "small_kb.hpp"
#include "stage_support.hpp"

using namespace qaview;
using language::MatchedVia;
using language::ParseResult;
using language::QuestionParser;
using language::Verdict;
using language::detail::WordNetDatabase;

namespace {

const WordNetDatabase& database() {
  static const WordNetDatabase db = WordNetDatabase::load("/usr/share/wordnet");
  return db;
}

world::KnowledgeBase kb() {
  auto c = test::small_kb_contents();
  c.targets.push_back({"coffee", world::TargetKind::Object, {"coffee"}});
  c.people.push_back({"Rose Baker", {"Rose"}, std::string("r11")});
  return world::KnowledgeBase::from_contents(c);
}

const QuestionParser& parser() {
  static const world::KnowledgeBase k = kb();
  static const QuestionParser p(k);
  return p;
}

ParseResult top(const std::string& q, const std::string& location, const std::string& target) {
  ParseResult r = parser().parse(q);
  INFO(q << "\n" << language::to_json(r));
  REQUIRE(r.valid);
  CHECK(r.descriptors.front().location == location);
  CHECK(r.descriptors.front().target == target);
  return r;
}

std::vector<std::string> targets_of(const language::detail::WordNetTargets& wn,
                                    const language::detail::ParserTables& tables, const std::string& noun) {
  std::vector<std::string> out;
  for (const auto& m : wn.match(noun)) out.push_back(tables.targets[m.target].symbol);
  return out;
}

}  // namespace

TEST_CASE("the database: index, morphology, synsets, proper nouns, adjectives") {
  const auto& db = database();
  const auto doughnut = db.noun("doughnut");
  REQUIRE(doughnut);
  CHECK(doughnut->synsets.size() == 2);
  CHECK(doughnut->tagged == 0);
  CHECK_FALSE(db.noun("qwertyuiop"));
  CHECK(db.noun_base_forms("donuts") == std::vector<std::string>{"donut"});
  CHECK(db.noun_base_forms("geese") == std::vector<std::string>{"goose"});  // the exception list
  CHECK(db.noun_base_forms("boxes") == std::vector<std::string>{"box"});
  CHECK(db.noun_base_forms("qwertyuiops").empty());
  const auto friedcake = db.synset(doughnut->synsets[1]);
  CHECK(friedcake.lexfile == language::detail::kNounFood);
  CHECK(std::find(friedcake.words.begin(), friedcake.words.end(), "donut") != friedcake.words.end());
  REQUIRE(friedcake.hypernyms.size() == 1);
  CHECK(db.synset(friedcake.hypernyms[0]).words.front() == "friedcake");
  CHECK_THROWS_AS(db.synset(doughnut->synsets[1] + 1), FormatError);  // not the start of a synset line
  const auto franklin = db.noun("franklin");
  REQUIRE(franklin);
  CHECK(WordNetDatabase::proper_for(db.synset(franklin->synsets[0]), "franklin"));
  CHECK_FALSE(WordNetDatabase::proper_for(friedcake, "doughnut"));
  CHECK(db.adjective("nice"));
  CHECK_FALSE(db.adjective("stapler"));
}

TEST_CASE("loading a folder without the data names the missing file") {
  CHECK_THROWS_AS(WordNetDatabase::load("/nonexistent/wordnet"), IoError);
}

TEST_CASE("targets' senses and matching: synonyms and kinds, nearest first, rare senses ignored") {
  const auto k = kb();
  const language::detail::ParserTables tables(k, language::ParserOptions{});
  const language::detail::WordNetTargets wn(database(), tables, 6);
  CHECK(wn.anchor_count() > 3);
  CHECK(targets_of(wn, tables, "doughnut") == std::vector<std::string>{"food"});
  CHECK(targets_of(wn, tables, "bagel") == std::vector<std::string>{"food"});
  const auto espresso = targets_of(wn, tables, "espresso");
  REQUIRE(espresso.size() == 2);
  CHECK(espresso[0] == "coffee");  // espresso → coffee (1 step) → beverage → food (3 steps)
  CHECK(espresso[1] == "food");
  CHECK(targets_of(wn, tables, "student") == std::vector<std::string>{"person"});
  CHECK(targets_of(wn, tables, "visitor") == std::vector<std::string>{"person"});
  CHECK(targets_of(wn, tables, "unicorn").empty());
  CHECK(targets_of(wn, tables, "dog").empty());       // its hot-dog and frump senses are rare
  CHECK(targets_of(wn, tables, "monitor").empty());   // one sense in seven is a person
  CHECK(targets_of(wn, tables, "franklin").empty());  // a proper noun
  CHECK(targets_of(wn, tables, "giraffe").empty());
  CHECK(targets_of(wn, tables, "tiger").empty());  // its first sense is "a fierce person", but it is an animal
  CHECK(targets_of(wn, tables, "man") == std::vector<std::string>{"person"});  // Homo is an animal too
  // The depth limit: a doughnut is 4 steps below "food".
  const language::detail::WordNetTargets shallow(database(), tables, 2);
  CHECK(targets_of(shallow, tables, "doughnut").empty());
  CHECK(wn.is_adjective("nice"));
  CHECK(wn.is_adjective("friendly"));
  CHECK_FALSE(wn.is_adjective("paper"));
  CHECK_FALSE(wn.is_adjective("kitchen"));
}

TEST_CASE("the parser relates unlisted nouns to targets, below a listed name") {
  REQUIRE(parser().wordnet_available());
  CHECK(parser().wordnet_status().empty());
  auto r = top("Are there donuts in the pantry?", "kitchen", "food");
  CHECK(r.descriptors.front().target_via == MatchedVia::WordNet);
  CHECK(r.descriptors.front().similarity <
        top("Are there snacks in the pantry?", "kitchen", "food").descriptors.front().similarity);
  r = top("Is there an espresso in the kitchen?", "kitchen", "coffee");
  REQUIRE(r.descriptors.size() == 2);
  CHECK(r.descriptors[1].target == "food");
  CHECK(r.descriptors[0].score > r.descriptors[1].score);
  top("Is there a student in the lab?", "lab", "person");
  CHECK(top("Are there fresh bagels in the kitchen?", "kitchen", "food").modifiers ==
        std::vector<std::string>{"fresh"});
  const auto json = language::to_json(r);
  CHECK(json.find("\"target\": \"wordnet\"") != std::string::npos);
}

TEST_CASE("WordNet keeps precision: unrelated nouns, people's and places' names stay themselves") {
  for (const char* q :
       {"Is there a unicorn in the kitchen?", "Is there a dog in the lab?", "Is there a monitor in the boardroom?",
        "Is Franklin in the lab?", "Is there a pantry in the lab?"}) {
    const ParseResult r = parser().parse(q);
    INFO(q << "\n" << r.reason);
    CHECK(r.verdict == Verdict::UnknownTarget);
  }
  // Rose is a person of D, not the flower; the lab's "workshop" is a place, not a target.
  auto r = top("Is Rose in the lab?", "lab", "person");
  CHECK(r.descriptors.front().target_via == MatchedVia::Alias);
  CHECK(parser().parse("Is there a workshop in the kitchen?").verdict == Verdict::UnknownTarget);
}

TEST_CASE("with WordNet an adjective said of a person is a quality") {
  const ParseResult r = parser().parse("Is Ada sleepy?");  // not in the built-in list of qualities
  CHECK(r.verdict == Verdict::NotInformation);
  CHECK(r.reason.find("quality") != std::string::npos);
}

TEST_CASE("the first parses that need WordNet may run on several threads at once") {
  const auto k = kb();
  const QuestionParser fresh(k);  // not loaded yet
  std::vector<ParseResult> results(4);
  std::vector<std::thread> threads;
  for (std::size_t t = 0; t < results.size(); ++t)
    threads.emplace_back([&, t] { results[t] = fresh.parse("Are there donuts in the pantry?"); });
  for (auto& th : threads) th.join();
  for (const auto& r : results) {
    REQUIRE(r.valid);
    CHECK(r.descriptors.front().descriptor() == world::Descriptor{"kitchen", "food"});
    CHECK(r.descriptors.front().target_via == MatchedVia::WordNet);
  }
}
