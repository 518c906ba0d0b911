#pragma once
/// @file
/// What a question asks, as it travels from where it arrives (a tool, the web API, an embedding
/// program) to the loop that answers it: the text, who asks, and its one parse. A question is
/// parsed once, with its asker, where its text arrives (base::parse_query); everything
/// downstream (the closed loop, the queue's worker, the memory's recall) reads that parse and
/// never parses the text again.
///
/// ```cpp
/// const base::Query q = base::parse_query(scene, base::Query::ask("Is my office empty?", "Michael Chung"));
/// if (q.parse->valid) executor.run(q, robot);  // (cse101, empty): the asker's office
/// ```

#include <optional>
#include <string>
#include <vector>

#include "qaview/base/scene.hpp"
#include "qaview/language/question_parser.hpp"
#include "qaview/world/information_field.hpp"

namespace qaview::base {

/// What to answer: a question (with its asker and, once parsed, its parse) or a descriptor.
struct Query {
  std::string question;                         ///< the text asked; empty when a descriptor is given
  std::optional<world::Descriptor> descriptor;  ///< used when `question` is empty
  std::string asker;                            ///< who asks (a person of D), for "my office"; may be empty
  /// The parse of `question` with `asker` (parse_query): set once where the text arrives, then
  /// carried with the query. Empty for a descriptor, or a question not parsed yet.
  std::optional<language::ParseResult> parse;

  /// A question, asked by `asker` (empty: nobody in particular); not parsed yet.
  static Query ask(std::string question, std::string asker = {}) {
    return Query{std::move(question), std::nullopt, std::move(asker), std::nullopt};
  }
  /// A descriptor z = (l, t), asked directly (nothing to parse).
  static Query about(world::Descriptor z) { return Query{{}, std::move(z), {}, std::nullopt}; }

  /// True when nothing is left to parse: a descriptor, or a question whose parse is set.
  bool resolved() const noexcept { return parse.has_value() || (question.empty() && descriptor.has_value()); }
};

/// `query` with its parse: a question not parsed yet is parsed once against the scene's
/// knowledge base with its asker (language::QuestionParser::parse(text, asker)); a query that is
/// already resolved is returned as it is. Throws InvalidArgument (`Query::question`) when a
/// question is asked of a scene without a world (no knowledge base), (`Query`) when the query is
/// empty, and for invalid parser options.
Query parse_query(const Scene& scene, Query query, const language::ParserOptions& parser = {});

/// The descriptors a resolved query asks about, with P(z | q): the given descriptor
/// (probability 1), or the parse's descriptors; an invalid parse gives none. Throws
/// InvalidArgument (`Query::parse`) for a question that was not parsed (call parse_query where
/// the text arrives), (`Query`) for an empty query.
std::vector<language::ScoredDescriptor> query_descriptors(const Query& query);

}  // namespace qaview::base
