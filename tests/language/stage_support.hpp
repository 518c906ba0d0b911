#pragma once
// Helpers for the unit tests of the parser's stages (src/language/detail/): the tables of the
// small knowledge base, and a question run through normalisation, tagging and chunking.

#include <string>
#include <vector>

#include "language/detail/chunker.hpp"
#include "language/detail/parser_tables.hpp"
#include "qaview/language/text.hpp"
#include "small_kb.hpp"

namespace qaview::test {

/// The parser tables of small_kb() with default options (built once).
inline const language::detail::ParserTables& small_tables() {
  static const world::KnowledgeBase kb = small_kb();
  static const language::detail::ParserTables tables(kb, language::ParserOptions{});
  return tables;
}

/// A question after tokenising, tagging and chunking.
struct Chunked {
  std::vector<language::Token> tokens;
  language::detail::Tags tags;
  std::vector<language::detail::Chunk> chunks;

  /// The chunks the relation templates see: without punctuation, interjections, negations,
  /// adverbs and other words (as QuestionParser::parse filters them; one sentence only).
  std::vector<const language::detail::Chunk*> clause() const {
    using language::detail::ChunkType;
    std::vector<const language::detail::Chunk*> out;
    for (const auto& c : chunks)
      if (c.type != ChunkType::Punct && c.type != ChunkType::Intj && c.type != ChunkType::Neg &&
          c.type != ChunkType::Other && c.type != ChunkType::Adverb)
        out.push_back(&c);
    return out;
  }
  /// The chunk types in order.
  std::vector<language::detail::ChunkType> types() const {
    std::vector<language::detail::ChunkType> out;
    for (const auto& c : chunks) out.push_back(c.type);
    return out;
  }
};

inline Chunked chunk_question(const std::string& question,
                              const language::detail::ParserTables& tables = small_tables()) {
  Chunked c;
  c.tokens = language::tokenize(language::normalize_text(question).text);
  c.tags = language::detail::tag_tokens(c.tokens, tables);
  c.chunks = language::detail::chunk_tokens(c.tokens, c.tags, tables);
  return c;
}

}  // namespace qaview::test
