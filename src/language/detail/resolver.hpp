#pragma once
// Stage 3 of the question parser: resolution. The phrases a relation template picked out are
// grounded in D (targets, people, locations by the similarity d), pronouns and possessives are
// resolved to the people mentioned (his / her / their, "Mike's office", "the office of Mike"),
// a person alone means their office, and the verdict is decided: a valid question gets its
// ranked descriptors P(z | q), an invalid one the verdict and reason.

#include <optional>
#include <string>
#include <string_view>

#include "language/detail/parser_tables.hpp"
#include "language/detail/relation_templates.hpp"
#include "language/detail/wordnet_targets.hpp"
#include "qaview/language/question_parser.hpp"

namespace qaview::language::detail {

/// Marks `out` as not valid with verdict `verdict` and `reason`.
void reject(ParseResult& out, Verdict verdict, std::string reason);

/// The person asking, resolved against the people of D once per question.
struct Asker {
  std::optional<std::size_t> person;  // index into ParserTables::people; nullopt: none given, or not found
  std::string given;                  // the name as given ("" when none)
  std::string problem;                // why `given` is not one person of D ("" when it is, or none given)
};

/// Resolves an asker's name like a person named in a question; the near-best readings must be
/// exactly one person.
Asker find_asker(std::string_view name, const ParserTables& tables);

/// What resolution reads besides the relation.
struct ResolveContext {
  const ParserTables& tables;
  const LazyWordNet* wordnet = nullptr;  // nullptr: no WordNet step; loaded on the first unknown noun
  double wordnet_similarity = 0.8;       // ParserOptions::wordnet_similarity
  std::size_t max_descriptors = 8;       // ParserOptions::max_descriptors
  const Asker* asker = nullptr;          // "my" is theirs; nullptr: no asker
};

/// Grounds `relation` in D and fills `out`: relation, tense (past when the relation is), the
/// verdict, the reason, the descriptors (at most max_descriptors, scores summing to 1), the
/// target's modifiers, the location's qualifiers and the part asked about.
void resolve(const Relation& relation, const ResolveContext& context, ParseResult& out);

}  // namespace qaview::language::detail
