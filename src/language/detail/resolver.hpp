#pragma once
// Stage 3 of the question parser: resolution. The phrases a relation template picked out are
// grounded in D (targets, people, locations by the similarity d), pronouns and possessives are
// resolved to the people mentioned (his / her / their, "Mike's office", "the office of Mike"),
// a person alone means their office, and the verdict is decided: a valid question gets its
// ranked descriptors P(z | q), an invalid one the verdict and reason.

#include <string>

#include "language/detail/parser_tables.hpp"
#include "language/detail/relation_templates.hpp"
#include "qaview/language/question_parser.hpp"

namespace qaview::language::detail {

/// Marks `out` as not valid with verdict `verdict` and `reason`.
void reject(ParseResult& out, Verdict verdict, std::string reason);

/// Grounds `relation` in D and fills `out`: relation, tense (past when the relation is), the
/// verdict, the reason and the descriptors (at most `max_descriptors`, scores summing to 1).
void resolve(const Relation& relation, const ParserTables& tables, std::size_t max_descriptors, ParseResult& out);

}  // namespace qaview::language::detail
