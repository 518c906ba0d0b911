// QuestionParser::parse(text, asker): "my …" is the asker's (issue #13, "Who is asking"); an
// asker D does not know is reported, never a crash; parse stays const, noexcept, thread-safe.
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
using language::Verdict;

namespace {

/// The small knowledge base with a mailbox for Ada and for Bruno.
world::KnowledgeBase kb() {
  auto c = test::small_kb_contents();
  c.locations.push_back({"mb_ada", "mail", {"Ada's mailbox", "mailbox of Ada Quist"}});
  c.locations.push_back({"mb_bruno", "mail", {"Bruno Vale mailbox"}});
  return world::KnowledgeBase::from_contents(c);
}

const QuestionParser& parser() {
  static const world::KnowledgeBase k = kb();
  static const QuestionParser p(k);
  return p;
}

ParseResult top(const std::string& q, const std::string& asker, const std::string& location,
                const std::string& target) {
  ParseResult r = parser().parse(q, asker);
  INFO(q << " (asked by " << asker << ")\n" << language::to_json(r));
  REQUIRE(r.valid);
  CHECK(r.descriptors.front().location == location);
  CHECK(r.descriptors.front().target == target);
  return r;
}

ParseResult rejected(const std::string& q, const std::string& asker, Verdict verdict) {
  ParseResult r = parser().parse(q, asker);
  INFO(q << " (asked by " << asker << ")\n" << language::to_json(r));
  CHECK_FALSE(r.valid);
  CHECK(r.verdict == verdict);
  CHECK_FALSE(r.reason.empty());
  return r;
}

}  // namespace

static_assert(noexcept(std::declval<const QuestionParser&>().parse("", "")), "parse with an asker never throws");

TEST_CASE("my office, my mailbox, my door are the asker's") {
  auto r = top("Is anyone in my office?", "Bruno Vale", "r11", "person");
  CHECK(r.asker == "Bruno Vale");
  CHECK(r.asker_error.empty());
  CHECK(r.descriptors.front().location_via == language::MatchedVia::Reference);
  top("Is anyone in my office?", "Ada Quist", "r10", "person");
  top("Is there anything in my mailbox?", "Ada Quist", "mb_ada", "any");
  top("Is there anything in my mailbox?", "Bruno", "mb_bruno", "any");  // an alias only Bruno has
  CHECK(top("Is my office door open?", "Ada Quist", "r10", "door_open").part == "door");
  top("Is my door open?", "Bru", "r11", "door_open");
  top("Is Bruno in my office?", "Ada", "r10", "person");   // the target named, the place the asker's
  top("Is Bruno in his office?", "Ada", "r11", "person");  // his: the person named, not the asker
  top("Is there a stapler in my office?", "Ada", "r10", "stapler");
  CHECK(top("Is there food in the kitchen?", "Ada", "kitchen", "food").asker == "Ada Quist");  // not needed
}

TEST_CASE("without an asker 'my' stays unresolved, as before") {
  for (const char* q : {"Is anyone in my office?", "Is there anything in my mailbox?", "Is my door open?"}) {
    CHECK(rejected(q, "", Verdict::UnresolvedPronoun).asker.empty());
    CHECK(parser().parse(q).verdict == Verdict::UnresolvedPronoun);
  }
  CHECK(parser().parse("Is anyone in my office?", "   ").verdict == Verdict::UnresolvedPronoun);  // blank
}

TEST_CASE("an asker D does not know, or cannot tell apart, is reported") {
  auto r = rejected("Is anyone in my office?", "Zed Nobody", Verdict::UnknownAsker);
  CHECK(r.reason.find("'Zed Nobody' is not a person of the knowledge base") != std::string::npos);
  CHECK(r.asker.empty());
  CHECK_FALSE(r.asker_error.empty());
  CHECK(language::to_string(Verdict::UnknownAsker) == "unknown-asker");
  // Not needed by the question: still valid, the problem noted.
  r = top("Is there food in the kitchen?", "Zed Nobody", "kitchen", "food");
  CHECK(r.asker.empty());
  CHECK(r.asker_error.find("Zed Nobody") != std::string::npos);
  // Two people called Ada.
  auto c = test::small_kb_contents();
  c.people.push_back({"Ada Lind", {"Ada"}, std::string("r11")});
  const auto k = world::KnowledgeBase::from_contents(c);
  const QuestionParser p(k);
  const ParseResult two = p.parse("Is anyone in my office?", "Ada");
  CHECK(two.verdict == Verdict::UnknownAsker);
  CHECK(two.reason.find("Ada Lind or Ada Quist") != std::string::npos);
  CHECK(p.parse("Is anyone in my office?", "Ada Lind").descriptors.front().location == "r11");
  // The asker has no office, or no such place.
  CHECK(rejected("Is anyone in my office?", "Cleo", Verdict::NoOffice).reason.find("Cleo Marsh") != std::string::npos);
  CHECK(rejected("Is there anything in my mailbox?", "Cleo Marsh", Verdict::UnknownLocation).reason ==
        "the knowledge base has no mailbox of Cleo Marsh");
  // Odd bytes as an asker: no crash.
  CHECK_FALSE(parser().parse("Is anyone in my office?", std::string("\xff\0\xfe", 3)).valid);
}

TEST_CASE("the JSON names the asker") {
  const std::string j = language::to_json(parser().parse("Is anyone in my office?", "Ada"));
  CHECK(j.find("\"asker\": \"Ada Quist\"") != std::string::npos);
  CHECK(j.find("\"asker_error\": \"\"") != std::string::npos);
}

TEST_CASE("a parse written as JSON reads back as the same parse") {
  const ParseResult r = parser().parse("Is anyone in my office?", "Ada");
  REQUIRE(r.valid);
  const ParseResult back = language::parse_result_from_json(language::to_json(r));
  CHECK(language::to_json(back) == language::to_json(r));
  CHECK(back.valid);
  CHECK(back.asker == "Ada Quist");
  REQUIRE(back.descriptors.size() == r.descriptors.size());
  CHECK(back.descriptors.front().location == r.descriptors.front().location);
  CHECK(back.descriptors.front().score == r.descriptors.front().score);
  CHECK_THROWS_WITH(language::parse_result_from_json("{\"valid\": true}"), Catch::Contains("parse"));
  CHECK_THROWS_AS(language::parse_result_from_json("not json"), FormatError);
}

TEST_CASE("parse with askers is safe from several threads") {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"Ada Quist", "r10"}, {"Bruno Vale", "r11"}, {"Ada", "r10"}, {"Bru", "r11"}};
  std::vector<int> wrong(cases.size(), 0);
  std::vector<std::thread> threads;
  for (std::size_t t = 0; t < cases.size(); ++t)
    threads.emplace_back([&, t] {
      for (int rep = 0; rep < 100; ++rep) {
        const ParseResult r = parser().parse("Is anyone in my office?", cases[t].first);
        if (!r.valid || r.descriptors.front().location != cases[t].second) ++wrong[t];
      }
    });
  for (auto& th : threads) th.join();
  for (int w : wrong) CHECK(w == 0);
}
