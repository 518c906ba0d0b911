#include "qaview/base/query.hpp"

#include "qaview/core/error.hpp"

namespace qaview::base {

Query parse_query(const Scene& scene, Query query, const language::ParserOptions& parser) {
  if (query.resolved()) return query;
  if (query.question.empty()) throw InvalidArgument("Query", "give a question or a descriptor");
  if (!scene.world) throw InvalidArgument("Query::question", "a question needs a world (its knowledge base)");
  query.parse = language::QuestionParser(scene.world->knowledge, parser).parse(query.question, query.asker);
  return query;
}

std::vector<language::ScoredDescriptor> query_descriptors(const Query& query) {
  if (query.parse) return query.parse->valid ? query.parse->descriptors : std::vector<language::ScoredDescriptor>{};
  if (!query.question.empty())
    throw InvalidArgument("Query::parse", "the question was not parsed: call base::parse_query where it arrives");
  if (!query.descriptor) throw InvalidArgument("Query", "give a question or a descriptor");
  language::ScoredDescriptor d;
  d.location = query.descriptor->location;
  d.target = query.descriptor->target;
  d.score = 1.0;
  d.similarity = 2.0;
  return {d};
}

}  // namespace qaview::base
