#pragma once
// Stage 2 of the question parser: the relation templates T_i. A sentence's chunks are matched
// against the question forms the parser knows (existential, presence, state, possession,
// person only, fragments, imperatives, embedded clauses after a polite frame); the result names
// which phrase is the target G and which the location L, before anything is grounded in D.

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "language/detail/chunker.hpp"

namespace qaview::language::detail {

/// The outcome of template matching. Pointers refer to the chunks passed to match_relation.
struct Relation {
  std::string name;                                      // the template, e.g. "existential"
  const NounPhrase* target = nullptr;                    // G as a noun phrase
  const Chunk* state = nullptr;                          // G as a state
  std::vector<const Chunk*> loc_pps;                     // L as prepositional phrases
  const NounPhrase* location_np = nullptr;               // L as a noun phrase
  std::vector<const NounPhrase*> location_alternatives;  // "check the library and the cafeteria"
  bool whole_building = false;                           // a search, not a look
  bool default_office = false;                           // only a person: look in their office
  bool past = false;
  std::string clause_label = "SQ";  // Penn label of the clause in the tree
  std::size_t clause_begin = 0;     // index into the chunk list of the first chunk of the clause
  std::vector<std::string> part;    // the state asked is of this part of L ("blinds")
};

/// Matches one sentence (its chunks without punctuation, interjections, negations and adverbs).
/// `anywhere`: the question says "anywhere" / "somewhere" / "everywhere". nullopt when no
/// template fits.
std::optional<Relation> match_relation(const std::vector<const Chunk*>& chunks, bool anywhere);

/// Why a sentence (the same chunks) is not a check although it may name people and places:
/// a hypothetical ("what if …", "suppose …", "if …, would …"), a request for advice ("should I
/// …", "recommend", "a good idea"), an opinion ("do you think …", "in your opinion"). The
/// reason, or "" when it is none of these.
std::string not_a_check(const std::vector<const Chunk*>& chunks, const std::vector<Token>& tokens);

}  // namespace qaview::language::detail
