#pragma once
// Grounding of the words of a target phrase G in D, in three steps tried in order: the names
// of people and targets; the same without leading modifiers D does not model ("fresh coffee"
// → coffee, modifier "fresh"); WordNet relations of the head noun to the targets' names
// ("doughnuts" → food). Also the test for words of quality ("nice", "good").

#include <string>
#include <vector>

#include "language/detail/parser_tables.hpp"
#include "language/detail/wordnet_targets.hpp"
#include "qaview/language/question_parser.hpp"

namespace qaview::language::detail {

/// A target symbol G may mean, with d(G, B(t)) and how it matched.
struct TargetReading {
  std::string symbol;
  double similarity = 0.0;
  MatchedVia via = MatchedVia::Name;
};

/// The readings of a target phrase.
struct TargetGrounding {
  std::vector<TargetReading> targets;  // `person` for people; not sorted
  std::vector<Candidate> persons;      // the people the phrase names, best first
  std::vector<std::string> modifiers;  // leading words set aside
};

/// Grounds `words` (the phrase's content words). `wordnet` nullptr: no WordNet step.
/// `wordnet_similarity`: d of a WordNet synonym, lowered by 0.02 per hypernym step.
TargetGrounding ground_target_words(const std::vector<std::string>& words, const ParserTables& tables,
                                    const WordNetTargets* wordnet, double wordnet_similarity);

/// Whether `word` is an adjective of quality or opinion: in kQualityWords, or (with WordNet)
/// mainly an adjective. Not for names of D or state words.
bool is_quality_word(const std::string& word, const ParserTables& tables, const WordNetTargets* wordnet);

}  // namespace qaview::language::detail
