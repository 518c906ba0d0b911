#pragma once
// Stage 4 of the question parser: the output. Penn Treebank part-of-speech tags for the tokens
// and the phrase-structure tree in Penn bracket notation, from the chunks and the clause the
// relation template found.

#include <string>
#include <vector>

#include "language/detail/chunker.hpp"
#include "qaview/language/text.hpp"

namespace qaview::language::detail {

/// The Penn tag of one token of word class `word_class`; `person` and `state` say whether it is
/// a token of a person's name or of a state name of D.
std::string penn_tag(const Token& token, WordClass word_class, bool past, bool person, bool state);

/// Sets `tokens[i].tag` for every token (state phrases are adjectives, JJ).
void tag_for_output(std::vector<Token>& tokens, const Tags& tags, const std::vector<Chunk>& chunks,
                    const ParserTables& tables);

/// One chunk in bracket notation: "(NP (DT the) (NN kitchen))".
std::string render_chunk(const Chunk& chunk, const std::vector<Token>& tokens);

/// The tree of a sentence whose clause starts at chunk `clause_first` (nullptr: no clause):
/// the chunks before it as a frame VP, the clause labelled `clause_label`.
std::string sentence_tree(const std::vector<const Chunk*>& sentence, const Chunk* clause_first,
                          const std::string& clause_label, const std::vector<Token>& tokens);

/// All chunks as one fragment: "(ROOT (FRAG …))".
std::string fragment_tree(const std::vector<Chunk>& chunks, const std::vector<Token>& tokens);

}  // namespace qaview::language::detail
