#pragma once
// Grounding of the words of a location phrase L in D with qualifiers D cannot resolve: words the
// names of D do not contain ("second-floor", "downstairs", "big") are set aside; with one
// candidate left the location is grounded and the qualifier reported unverified; with several,
// the one whose names contain the qualifier wins ("the second kitchen" → "kitchen 2"), else
// the phrase is ambiguous between them.

#include <string>
#include <vector>

#include "language/detail/parser_tables.hpp"
#include "qaview/language/question_parser.hpp"

namespace qaview::language::detail {

/// The readings of a location phrase.
struct LocationGrounding {
  std::vector<Candidate> candidates;  // best first; empty when none or ambiguous
  std::vector<Qualifier> qualifiers;  // the words set aside
  std::vector<Candidate> ambiguous;   // the candidates the qualifiers could not choose between
};

/// Grounds the head words of a location phrase (no possessor, no pronoun).
LocationGrounding ground_location_words(const std::vector<std::string>& words, const ParserTables& tables);

/// Whether a name of `location` contains `word`: the same token, a typo of it (token similarity
/// ≥ `typo`), the number of an ordinal ("second" and "2"), or every part of a hyphenated word.
bool names_contain(const LocationEntry& location, const std::string& word, double typo);

}  // namespace qaview::language::detail
