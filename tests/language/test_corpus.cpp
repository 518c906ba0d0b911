// The labelled corpora: the held-out corpora (other made-up buildings) must keep every metric at
// or above 95 %, the development corpus too (with WordNet: test_corpus_wordnet.cpp; here without
// it, where only its questions about nouns D does not list may be missed).
#include <catch2/catch.hpp>

#include <filesystem>

#include "corpus_support.hpp"
#include "qaview/core/error.hpp"
#include "qaview/language/corpus.hpp"
#include "qaview/world/knowledge_base.hpp"

using namespace qaview;

using test::evaluate;
using test::kSource;
using test::require_quality;

TEST_CASE("development corpus without the WordNet step: no false positive, descriptors >= 95 %") {
  language::ParserOptions off;
  off.use_wordnet = false;
  const auto ev = evaluate(kSource / "examples/building/data", kSource / "examples/corpus/questions.json", off);
  INFO(language::format_evaluation(ev));
  REQUIRE(ev.questions >= 300);
  CHECK(ev.false_positives == 0);
  CHECK(ev.descriptor_accuracy() >= 0.95);
  CHECK(ev.tense_accuracy() >= 0.95);
  CHECK(ev.recall() >= 0.85);  // the questions about nouns D does not list need WordNet
}

TEST_CASE("held-out corpus on a made-up institute floor: every metric >= 95 %") {
  require_quality(evaluate(kSource / "examples/corpus/heldout", kSource / "examples/corpus/heldout/questions.json"),
                  40);
}

TEST_CASE("held-out corpus on a made-up clinic: every metric >= 95 %") {
  require_quality(
      evaluate(kSource / "examples/corpus/heldout-clinic", kSource / "examples/corpus/heldout-clinic/questions.json"),
      40);
}

TEST_CASE("evaluation counts: hand-made corpus with one of each outcome") {
  world::KnowledgeBaseContents c;
  c.locations = {{"k", "kitchen", {"kitchen"}}, {"l", "lab", {"lab"}}, {"o", "office", {"office 1"}}};
  c.targets = {{"food", world::TargetKind::Object, {"food"}}};
  c.people = {{"Ann Lee", {"Ann"}, std::string("o")}};
  const auto kb = world::KnowledgeBase::from_contents(c);
  const language::QuestionParser parser(kb);
  const auto corpus = language::parse_question_corpus(R"([
    {"q": "Is there food in the kitchen?", "valid": true, "expect": [["k", "food"]], "tense": "present"},
    {"q": "Is there food in the lab?", "valid": true, "expect": [["k", "food"]], "tense": "past"},
    {"q": "What time is it?", "valid": false, "expect": [], "tense": null},
    {"q": "Is there food in the lab?", "valid": false, "expect": [], "tense": null},
    {"q": "Hello", "valid": true, "expect": [["k", "any"]], "tense": null},
    {"q": "Is there food in my office?", "asker": "Ann", "valid": true, "expect": [["o", "food"]]}
  ])");
  const auto ev = language::evaluate_corpus(parser, corpus);
  REQUIRE(corpus[5].asker == "Ann");
  CHECK(corpus[0].asker.empty());
  CHECK(ev.true_positives == 3);  // the asker's office
  CHECK(ev.true_negatives == 1);
  CHECK(ev.false_positives == 1);
  CHECK(ev.false_negatives == 1);
  CHECK(ev.descriptor_correct == 2);
  CHECK(ev.tense_labelled == 2);
  CHECK(ev.tense_correct == 1);
  CHECK(ev.accuracy() == Approx(4.0 / 6.0));
  CHECK(ev.precision() == Approx(3.0 / 4.0));
  CHECK(ev.recall() == Approx(3.0 / 4.0));
  CHECK(ev.descriptor_accuracy() == Approx(2.0 / 3.0));
}

TEST_CASE("corpus format errors name the entry and key") {
  auto where = [](const std::string& json) {
    try {
      language::parse_question_corpus(json, "c.json");
    } catch (const FormatError& e) {
      return e.where();
    }
    return std::string("no error");
  };
  CHECK(where("{}") == "top level");
  CHECK(where("[{\"valid\": true}]") == "[0].q");
  CHECK(where("[{\"q\": \"x\"}]") == "[0].valid");
  CHECK(where("[{\"q\": \"x\", \"valid\": true, \"expect\": []}]") == "[0].expect");
  CHECK(where("[{\"q\": \"x\", \"valid\": false, \"expect\": [[\"a\"]]}]") == "[0].expect[0]");
  CHECK(where("[{\"q\": \"x\", \"valid\": false, \"tense\": \"future\"}]") == "[0].tense");
  CHECK(where("[{\"q\": \"x\", \"valid\": false, \"colour\": 1}]") == "[0].colour");
  CHECK(where("[{\"q\": \"x\", \"valid\": false, \"asker\": 1}]") == "[0].asker");
  CHECK(where("[{\"q\": ").find("byte") == 0);
  CHECK_THROWS_AS(language::read_question_corpus("/nonexistent/corpus.json"), IoError);
}

TEST_CASE("an empty evaluation shows its rates as not applicable, not as 0.0 %") {
  const std::string text = language::format_evaluation(language::CorpusEvaluation{});
  INFO(text);
  CHECK(text.find("0.0 %") == std::string::npos);
  CHECK(text.find("valid-question accuracy: n/a (no cases)") != std::string::npos);
  CHECK(text.find("parse time: n/a (no questions)") != std::string::npos);
}
