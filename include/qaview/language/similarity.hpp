#pragma once
/// @file
/// String similarity d used to ground question phrases in the names of the knowledge base:
/// normalised optimal-string-alignment (Damerau–Levenshtein with adjacent transpositions).

#include <cstddef>
#include <string_view>

namespace qaview::language {

/// Optimal-string-alignment edit distance (insert, delete, substitute, swap two adjacent
/// characters; each costs 1) between two UTF-8 strings, counted in code points.
std::size_t edit_distance(std::string_view a, std::string_view b);

/// Similarity in [0, 1]: 1 − edit_distance(a, b) / max(|a|, |b|) (code points); 1 for two empty strings.
/// Robust to typos: "kitchn" vs "kitchen" = 0.857, "conferance" vs "conference" = 0.9.
double string_similarity(std::string_view a, std::string_view b);

}  // namespace qaview::language
