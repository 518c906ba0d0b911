#pragma once
// Stage 1 of the question parser: tagging (a word class per token from the closed-class lexicon,
// with typo correction of function words) and chunking into noun phrases, locative PPs, state
// phrases (ADJP) and single function words.

#include <cstddef>
#include <string>
#include <vector>

#include "language/detail/lexicon.hpp"
#include "language/detail/parser_tables.hpp"
#include "qaview/language/text.hpp"

namespace qaview::language::detail {

/// The kind of a chunk.
enum class ChunkType {
  Be,
  Do,
  Have,
  Modal,
  There,
  Wh,
  NP,
  LocPP,
  Prep,
  Comp,
  Conj,
  FrameVerb,
  Verb,
  Particle,
  State,
  Punct,
  Adverb,
  Intj,
  Neg,
  Being,
  Other
};

/// A noun phrase: head words, possessor, possessive pronoun, or a pronoun.
struct NounPhrase {
  std::vector<std::string> head;       // content keys
  std::vector<std::string> possessor;  // "mike" in "mike's office" / "the office of mike"
  std::string poss_pronoun;            // his / her / their / my / your / our / its
  std::vector<std::string> part;       // a part of the place: "door" in "the door to the lab", "the lab's door"
  enum class Kind { Content, PersonPron, ThingPron, Pron } kind = Kind::Content;
  std::string pron;              // Pron: the pronoun
  bool possessive_only = false;  // "at mike's"
  bool determiner = false;       // starts with a determiner ("the kitchen big")
  bool plural_person = false;
};

/// A chunk: a span of tokens with its type and, for phrases, their parts.
struct Chunk {
  ChunkType type = ChunkType::Other;
  std::size_t begin = 0, end = 0;  // token span [begin, end)
  std::string word;                // key of the first token
  bool past = false;
  NounPhrase np;                         // NP, or the object of a LocPP
  std::vector<NounPhrase> alternatives;  // LocPP: further coordinated objects ("or in his office")
  std::vector<std::string> state;        // State: the state words
};

/// The word class of every token and whether it is a past-tense form.
struct Tags {
  std::vector<WordClass> word_class;
  std::vector<bool> past;
};

/// Tags the tokens. Misspelt closed-class words are corrected in place (their `key`), and the
/// period after a title ("Dr.") becomes a symbol.
Tags tag_tokens(std::vector<Token>& tokens, const ParserTables& tables);

/// Length in tokens of the longest state phrase of D starting at token i (0 when none); a
/// misspelt long state word counts ("ocupied").
std::size_t match_state_phrase(const std::vector<Token>& tokens, std::size_t i, const ParserTables& tables);

/// Groups tagged tokens into chunks, in order; symbols are dropped.
std::vector<Chunk> chunk_tokens(const std::vector<Token>& tokens, const Tags& tags, const ParserTables& tables);

}  // namespace qaview::language::detail
