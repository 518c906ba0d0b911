#pragma once
// Evaluation of a labelled corpus on a knowledge base read from CSV, and the quality the corpus
// tests require (every metric at least 95 %).

#include <catch2/catch.hpp>

#include <filesystem>
#include <string>

#include "qaview/language/corpus.hpp"
#include "qaview/world/knowledge_base.hpp"

namespace qaview::test {

inline const std::filesystem::path kSource = QAVIEW_SOURCE_DIR;

inline language::CorpusEvaluation evaluate(const std::filesystem::path& kb_dir, const std::filesystem::path& corpus,
                                           const language::ParserOptions& options = {}) {
  const auto kb = world::KnowledgeBase::from_contents(
      world::read_knowledge_base_csv(kb_dir / "people.csv", kb_dir / "locations.csv", kb_dir / "targets.csv"));
  const language::QuestionParser parser(kb, options);
  return language::evaluate_corpus(parser, language::read_question_corpus(corpus));
}

inline void require_quality(const language::CorpusEvaluation& ev, std::size_t min_questions) {
  std::string misses;
  for (const auto& m : ev.misses) {
    misses.append("[").append(std::to_string(m.index)).append("] ").append(m.question);
    misses.append(" -> ").append(m.what).append("\n");
  }
  INFO(language::format_evaluation(ev) << misses);
  REQUIRE(ev.questions >= min_questions);
  CHECK(ev.accuracy() >= 0.95);
  CHECK(ev.precision() >= 0.95);
  CHECK(ev.recall() >= 0.95);
  CHECK(ev.descriptor_accuracy() >= 0.95);
  CHECK(ev.tense_accuracy() >= 0.95);
  CHECK(ev.true_positives + ev.true_negatives + ev.false_positives + ev.false_negatives == ev.questions);
}

}  // namespace qaview::test
