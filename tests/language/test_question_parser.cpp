// QuestionParser on a small in-memory knowledge base: each relation template, co-reference,
// default office, typos, tense, out-of-scope reasons, bad inputs, scores, threads.
#include <catch2/catch.hpp>

#include <string>
#include <thread>
#include <vector>

#include "qaview/core/error.hpp"
#include "qaview/language/question_parser.hpp"
#include "small_kb.hpp"

using namespace qaview;
using language::ParseResult;
using language::QuestionParser;
using language::Tense;
using language::Verdict;

namespace {

const QuestionParser& parser() {
  static const world::KnowledgeBase kb = test::small_kb();
  static const QuestionParser p(kb);
  return p;
}

/// Parses and checks the top descriptor.
ParseResult expect_top(const std::string& q, const std::string& location, const std::string& target) {
  INFO("question: " << q);
  ParseResult r = parser().parse(q);
  INFO("verdict: " << language::to_string(r.verdict) << ": " << r.reason << "\ntree: " << r.tree);
  REQUIRE(r.valid);
  REQUIRE(r.verdict == Verdict::Valid);
  REQUIRE(!r.descriptors.empty());
  CHECK(r.descriptors.front().location == location);
  CHECK(r.descriptors.front().target == target);
  return r;
}

Verdict verdict_of(const std::string& q) {
  const ParseResult r = parser().parse(q);
  INFO("question: " << q << "\nreason: " << r.reason << "\ntree: " << r.tree);
  CHECK_FALSE(r.valid);
  CHECK_FALSE(r.reason.empty());
  return r.verdict;
}

}  // namespace

TEST_CASE("existential template: is there X in/at L") {
  CHECK(expect_top("Is there food in the kitchen?", "kitchen", "food").relation == "existential");
  expect_top("Are there any letters in the mail room?", "mail", "mail");
  expect_top("Is there a stapler at the workshop?", "lab", "stapler");
  expect_top("there are snacks in the pantry, right?", "kitchen", "food");
}

TEST_CASE("presence template: is P in L, is anyone in L") {
  CHECK(expect_top("Is Ada in the lab?", "lab", "person").relation == "presence");
  expect_top("Is anyone in the meeting room?", "meeting", "person");
  expect_top("Is someone in room 11?", "r11", "person");
  expect_top("Is the stapler in the boardroom?", "meeting", "stapler");
  expect_top("Who is in the kitchen?", "kitchen", "person");
  expect_top("How many people are in the lab?", "lab", "person");
  expect_top("Anyone in the pantry?", "kitchen", "person");
  expect_top("Is somebody using the boardroom?", "meeting", "person");
  expect_top("Did someone leave a stapler in the lab?", "lab", "stapler");
  expect_top("Is Ada or Bruno in the boardroom?", "meeting", "person");
  expect_top("Is someone by the mailroom?", "mail", "person");
  CHECK(expect_top("Has anyone used the boardroom today?", "meeting", "person").tense == Tense::Past);
  CHECK(expect_top("Has Bruno come in yet?", "r11", "person").tense == Tense::Present);
}

TEST_CASE("state template: is L occupied / open / in use") {
  CHECK(expect_top("Is the meeting room occupied?", "meeting", "occupied").relation == "state");
  expect_top("Is the kitchen free?", "kitchen", "empty");
  expect_top("Is the lab open?", "lab", "door_open");
  expect_top("Is the boardroom in use?", "meeting", "occupied");
  expect_top("Is the boardroom being used?", "meeting", "occupied");  // English synonym of "in use"
  expect_top("Does the kitchen have snacks?", "kitchen", "food");
  expect_top("Is the boardroom occupied by anyone?", "meeting", "occupied");
  expect_top("Is the pantry vacant?", "kitchen", "empty");  // English synonyms of D's state names
  expect_top("Is the lab unlocked?", "lab", "door_open");
  expect_top("Is there a free stapler in the lab?", "lab", "stapler");  // attributive state word
}

TEST_CASE("imperative and polite forms") {
  expect_top("Check whether there is mail in the mail room.", "mail", "mail");
  expect_top("Can you see if Bruno is in the lab?", "lab", "person");
  expect_top("Could you look in the kitchen for snacks?", "kitchen", "food");
  expect_top("Could you please check whether anyone is in the workshop?", "lab", "person");
  expect_top("Would you mind checking if the boardroom is busy?", "meeting", "occupied");
  expect_top("I wonder if Ada is in room 10.", "r10", "person");
  expect_top("Please check the pantry.", "kitchen", "any");
  expect_top("Have a look in the boardroom, please.", "meeting", "any");
  expect_top("Excuse me, is Ada in the kitchen?", "kitchen", "person");
  expect_top("Could you check on Bruno?", "r11", "person");
}

TEST_CASE("co-reference: his / her / their refer to the person mentioned") {
  CHECK(expect_top("Is Ada Quist in her office?", "r10", "person").descriptors.size() == 1);
  expect_top("Is Bruno in his office?", "r11", "person");
  expect_top("Is Ada in Bruno's office?", "r11", "person");
  expect_top("Is Bru in the office of Ada?", "r10", "person");
  expect_top("Is Ada in the office?", "r10", "person");  // "the office" of the person named
  CHECK(verdict_of("Is there mail in his office?") == Verdict::UnresolvedPronoun);
  CHECK(verdict_of("Is there mail in my office?") == Verdict::UnresolvedPronoun);
  CHECK(verdict_of("Is he in the lab?") == Verdict::UnresolvedPronoun);
}

TEST_CASE("default office when only the person is named") {
  CHECK(expect_top("Is Ada in?", "r10", "person").relation == "person");
  expect_top("Is Bruno Vale around?", "r11", "person");
  expect_top("is bru here", "r11", "person");
  CHECK(verdict_of("Is Cleo in?") == Verdict::NoOffice);
  CHECK(verdict_of("Is Dmitri in?") == Verdict::UnknownTarget);
}

TEST_CASE("typos, case and Unicode") {
  expect_top("Is Bruon in his ofice?", "r11", "person");
  expect_top("Is teh kitchn ocupied?", "kitchen", "occupied");
  expect_top("Is ther any fod in the pantyr?", "kitchen", "food");
  expect_top("IS ANYONE IN THE MAILROOM", "mail", "person");
  expect_top("is the boardrom free", "meeting", "empty");
  // Fullwidth and typographic forms are normalised (NFC + case folding).
  expect_top("Is Ada\u2019s office open?", "r10", "door_open");
}

TEST_CASE("tense: present and past (retrospective)") {
  CHECK(expect_top("Is the kitchen occupied?", "kitchen", "occupied").tense == Tense::Present);
  auto r = expect_top("Was the kitchen occupied?", "kitchen", "occupied");
  CHECK(r.tense == Tense::Past);
  CHECK(r.retrospective());
  CHECK(expect_top("Were there snacks in the pantry?", "kitchen", "food").tense == Tense::Past);
  CHECK(expect_top("Has anyone been in the lab today?", "lab", "person").tense == Tense::Past);
  CHECK(expect_top("Was Ada in her office yesterday?", "r10", "person").tense == Tense::Past);
  CHECK(expect_top("Is Ada in her office yesterday?", "r10", "person").tense == Tense::Past);
  CHECK(expect_top("Can you check whether Bruno was in the lab?", "lab", "person").tense == Tense::Past);
  CHECK(expect_top("Is anyone in the lab at the moment?", "lab", "person").tense == Tense::Present);
}

TEST_CASE("out of scope: the whole building and several locations") {
  CHECK(verdict_of("Where is Ada?") == Verdict::WholeBuilding);
  CHECK(verdict_of("Is Ada in the building?") == Verdict::WholeBuilding);
  CHECK(verdict_of("Is there food anywhere?") == Verdict::WholeBuilding);
  CHECK(verdict_of("Can you find Bruno?") == Verdict::WholeBuilding);
  CHECK(verdict_of("Do you know where Ada is?") == Verdict::WholeBuilding);
  const ParseResult r = parser().parse("Is Ada in the lab or in her office?");
  REQUIRE(r.verdict == Verdict::SeveralLocations);
  CHECK_FALSE(r.valid);
  REQUIRE(r.descriptors.size() == 2);
  CHECK(r.descriptors[0].descriptor() == world::Descriptor{"lab", "person"});
  CHECK(r.descriptors[1].descriptor() == world::Descriptor{"r10", "person"});
  const ParseResult k = parser().parse("Is there food in the kitchen or the boardroom?");
  REQUIRE(k.verdict == Verdict::SeveralLocations);
  REQUIRE(k.descriptors.size() == 2);
  CHECK(k.descriptors[1].descriptor() == world::Descriptor{"meeting", "food"});
  const ParseResult c = parser().parse("Check the lab and the kitchen.");
  REQUIRE(c.verdict == Verdict::SeveralLocations);
  CHECK(c.descriptors.size() == 2);
}

TEST_CASE("questions that are not information-checking") {
  for (const char* q : {"What time is it?", "Tell me a joke.", "How are you?", "Go to the kitchen.",
                        "Open the door please.", "Who is Ada Quist?", "Is it raining?", "Hello!", "Is Ada a professor?",
                        "Is the kitchen big?", "Can you bring me a coffee?"})
    CHECK(verdict_of(q) == Verdict::NotInformation);
  CHECK(verdict_of("Is there a giraffe in the kitchen?") == Verdict::UnknownTarget);
  CHECK(verdict_of("Is there food in the garage?") == Verdict::UnknownLocation);
  CHECK(verdict_of("Is there food?") == Verdict::UnknownLocation);
  // One substituted letter in a short word is another word, not a typo ("lap" is not "lab").
  CHECK(verdict_of("Is Ada in the lap?") == Verdict::UnknownLocation);
  CHECK(verdict_of("Is Ava in?") == Verdict::UnknownTarget);
  CHECK(verdict_of("Is Cleo in her office?") == Verdict::NoOffice);
  CHECK(verdict_of("Is Cleo's office open?") == Verdict::NoOffice);
  CHECK(verdict_of("Is there food at Cleo's?") == Verdict::NoOffice);
  CHECK(verdict_of("Could you check on Cleo?") == Verdict::NoOffice);
}

TEST_CASE("bad input never throws and gives a reason") {
  CHECK(verdict_of("") == Verdict::Empty);
  CHECK(verdict_of("   \t\n  ") == Verdict::Empty);
  CHECK(verdict_of("?!...") == Verdict::Empty);
  CHECK(verdict_of("\xF0\x9F\x98\x80\xF0\x9F\x98\x80") == Verdict::Empty);  // emoji only
  CHECK(verdict_of("\xff\xfe\xfd") == Verdict::Empty);                      // invalid UTF-8 only
  CHECK(verdict_of(std::string(100 * 1024, 'a')) == Verdict::TooLong);
  std::string nul_inside = "Is Ada";
  nul_inside += '\0';
  nul_inside += " in?";
  CHECK(parser().parse(nul_inside).valid);  // control chars are spaces
  CHECK(parser().parse("Is\x01 Ada\x1b in\t?").valid);
  CHECK(parser().parse("Is Ada in? \xF0\x9F\x98\x80").valid);  // emoji ignored
  const ParseResult r = parser().parse("Is \xC3 Ada in?");     // truncated sequence replaced
  CHECK(r.valid);
  CHECK(r.normalized.find("\xEF\xBF\xBD") != std::string::npos);
  // Fronted PPs are rotated once, not forever (found by the fuzzer).
  const ParseResult runs = parser().parse("at the lab in the kitchen in the pantry at the mailroom");
  CHECK_FALSE(runs.valid);
  CHECK(runs.verdict == Verdict::NotInformation);
  CHECK(expect_top("In the kitchen, is there food?", "kitchen", "food").valid);
  // A long but acceptable run of words does not blow up.
  std::string many;
  for (int i = 0; i < 150; ++i) many += "is ";
  CHECK_FALSE(parser().parse(many).valid);
}

TEST_CASE("knowledge bases without people or without locations") {
  auto contents = test::small_kb_contents();
  contents.people.clear();
  const auto kb = world::KnowledgeBase::from_contents(contents);
  const QuestionParser p(kb);
  CHECK(p.parse("Is anyone in the kitchen?").valid);
  const ParseResult r = p.parse("Is Ada in?");
  CHECK_FALSE(r.valid);
  CHECK(r.verdict == Verdict::UnknownTarget);
  const auto empty = world::KnowledgeBase::from_contents({});
  const QuestionParser q(empty);
  const ParseResult e = q.parse("Is anyone in the kitchen?");
  CHECK_FALSE(e.valid);
  CHECK(e.verdict == Verdict::NoKnowledge);
}

TEST_CASE("ambiguous names give a distribution sorted by score") {
  auto contents = test::small_kb_contents();
  contents.people.push_back({"Ada Lind", {"Ada"}, std::string("r11")});
  const auto kb = world::KnowledgeBase::from_contents(contents);
  const QuestionParser p(kb);
  const ParseResult r = p.parse("Is Ada in her office?");
  REQUIRE(r.valid);
  REQUIRE(r.descriptors.size() == 2);
  CHECK(r.descriptors[0].score == Approx(0.5));
  CHECK(r.descriptors[1].score == Approx(0.5));
  const ParseResult full = p.parse("Is Ada Lind in her office?");
  REQUIRE(full.valid);
  CHECK(full.descriptors.front().location == "r11");
  double sum = 0.0;
  for (std::size_t i = 0; i < full.descriptors.size(); ++i) {
    sum += full.descriptors[i].score;
    if (i > 0) CHECK(full.descriptors[i - 1].score >= full.descriptors[i].score);
  }
  CHECK(sum == Approx(1.0));
}

TEST_CASE("tokens, tags and the phrase-structure tree") {
  const ParseResult r = parser().parse("Is Ada in her office?");
  REQUIRE(r.tokens.size() == 6);
  const std::vector<std::string> tags = {"VBZ", "NNP", "IN", "PRP$", "NN", "."};
  for (std::size_t i = 0; i < tags.size(); ++i) CHECK(r.tokens[i].tag == tags[i]);
  CHECK(r.tree == "(ROOT (SQ (VBZ is) (NP (NNP ada)) (PP (IN in) (NP (PRP$ her) (NN office))) (. ?)))");
  const ParseResult s = parser().parse("Is the kitchen occupied?");
  CHECK(s.tree == "(ROOT (SQ (VBZ is) (NP (DT the) (NN kitchen)) (ADJP (JJ occupied)) (. ?)))");
  const ParseResult j = parser().parse("Could you check if there is food in the kitchen?");
  CHECK(j.tree.find("(S (EX there) (VBZ is) (NP (NN food)) (PP (IN in) (NP (DT the) (NN kitchen)))") !=
        std::string::npos);
}

TEST_CASE("JSON output names every field") {
  const std::string j = language::to_json(parser().parse("Was the lab open?"));
  for (const char* key : {"\"valid\": true", "\"tense\": \"past\"", "\"location\": \"lab\"",
                          "\"target\": \"door_open\"", "\"score\": 1.0", "\"tree\""})
    CHECK(j.find(key) != std::string::npos);
}

TEST_CASE("parse is safe from several threads") {
  const std::vector<std::string> qs = {"Is Ada in?", "Is there food in the kitchen?", "Was the lab open?",
                                       "Where is Bruno?", "Is Bruon in his ofice?"};
  std::vector<ParseResult> serial;
  for (const auto& q : qs) serial.push_back(parser().parse(q));
  std::vector<std::thread> threads;
  std::vector<int> mismatches(4, 0);
  for (int t = 0; t < 4; ++t)
    threads.emplace_back([&, t] {
      for (int rep = 0; rep < 50; ++rep)
        for (std::size_t i = 0; i < qs.size(); ++i) {
          const ParseResult r = parser().parse(qs[i]);
          if (r.valid != serial[i].valid || r.tree != serial[i].tree ||
              r.descriptors.size() != serial[i].descriptors.size())
            ++mismatches[t];
        }
    });
  for (auto& th : threads) th.join();
  for (int m : mismatches) CHECK(m == 0);
}

TEST_CASE("invalid options are rejected at construction, naming the field") {
  const auto kb = test::small_kb();
  language::ParserOptions o;
  CHECK(o.validate().empty());
  o.min_location_similarity = 0.0;
  CHECK(o.validate().find("min_location_similarity") != std::string::npos);
  CHECK_THROWS_AS(QuestionParser(kb, o), InvalidArgument);
  o = {};
  o.max_descriptors = 0;
  CHECK_THROWS_AS(QuestionParser(kb, o), InvalidArgument);
  o = {};
  o.max_input_bytes = 10;
  const QuestionParser p(kb, o);
  CHECK(p.parse("Is there food in the kitchen?").verdict == Verdict::TooLong);
}
