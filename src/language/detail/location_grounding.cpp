// Grounding of location phrases with qualifiers (see location_grounding.hpp).
#include "language/detail/location_grounding.hpp"

#include <algorithm>

namespace qaview::language::detail {

namespace {

constexpr double kNearBest = 0.1;  // candidates this close to the best are all in question

bool all_digits(const std::string& s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](unsigned char c) { return c >= '0' && c <= '9'; });
}

std::string_view ordinal_number(std::string_view w) {
  for (const auto& [word, number] : kOrdinals)
    if (word == w) return number;
  return {};
}

/// `word` against one token of D: equal, misspelt (token similarity at least the grounding
/// threshold), or the ordinal of a number.
bool same_word(const std::string& word, const std::string& token, double typo) {
  if (word == token) return true;
  if (const auto number = ordinal_number(word); !number.empty()) return token == number;
  return !all_digits(token) && token_similarity(word, token) >= typo;
}

template <class Tokens>
bool tokens_contain(const Tokens& tokens, const std::string& word, double typo) {
  if (std::find(tokens.begin(), tokens.end(), word) != tokens.end()) return true;  // the common case, cheaply
  if (std::any_of(tokens.begin(), tokens.end(), [&](const std::string& t) { return same_word(word, t, typo); }))
    return true;
  // "second-floor": each part.
  if (word.find('-') == std::string::npos) return false;
  std::size_t start = 0;
  while (start <= word.size()) {
    const std::size_t dash = std::min(word.find('-', start), word.size());
    const std::string part = word.substr(start, dash - start);
    if (!part.empty() &&
        std::none_of(tokens.begin(), tokens.end(), [&](const std::string& t) { return same_word(part, t, typo); }))
      return false;
    start = dash + 1;
  }
  return true;
}

/// Words that may qualify a place: not numbers, not generic heads ("office", "room"), not the
/// building, not people's names.
bool may_qualify(const std::string& w, const ParserTables& tables) {
  return !all_digits(w) && !in_table(kOfficeHeads, w) && !in_table(kBuildingWords, w) &&
         !tables.person_tokens.contains(w);
}

}  // namespace

bool names_contain(const LocationEntry& location, const std::string& word, double typo) {
  return std::any_of(location.names.begin(), location.names.end(),
                     [&](const Name& n) { return tokens_contain(n.tokens, word, typo); });
}

LocationGrounding ground_location_words(const std::vector<std::string>& words, const ParserTables& tables) {
  LocationGrounding g;
  const double typo = tables.min_location_similarity;
  g.candidates = tables.ground_locations(words);
  // The words the names do not contain: those of the best reading, or of any location of D.
  std::vector<std::string> unknown;
  for (const auto& w : words) {
    if (!may_qualify(w, tables)) continue;
    const bool known = g.candidates.empty() ? tokens_contain(tables.location_vocabulary, w, typo)
                                            : names_contain(tables.locations[g.candidates.front().index], w, typo);
    if (!known) unknown.push_back(w);
  }
  if (unknown.empty()) return g;
  std::vector<std::string> core;
  for (const auto& w : words)
    if (std::find(unknown.begin(), unknown.end(), w) == unknown.end()) core.push_back(w);
  // Only a generic head left ("room" of "the meeting room"): the words set aside named the place.
  if (std::all_of(core.begin(), core.end(), [](const std::string& w) { return in_table(kOfficeHeads, w); })) return g;
  // The places in question: those whose names contain every remaining word ("kitchen" and
  // "kitchen 2", the three "… hallway"), else those about as similar as the best.
  const auto candidates = tables.ground_locations(core, 1e-9);
  std::vector<Candidate> near;
  for (const auto& c : candidates)
    if (std::all_of(core.begin(), core.end(),
                    [&](const std::string& w) { return names_contain(tables.locations[c.index], w, typo); }))
      near.push_back(c);
  if (near.empty())
    for (const auto& c : candidates)
      if (c.similarity >= typo && c.similarity >= candidates.front().similarity - kNearBest) near.push_back(c);
  if (near.empty()) return g;
  auto contained = [&](const Candidate& c) {
    std::size_t count = 0;
    for (const auto& w : unknown) count += names_contain(tables.locations[c.index], w, typo) ? 1 : 0;
    return count;
  };
  std::size_t most = 0;
  for (const auto& c : near) most = std::max(most, contained(c));
  std::vector<Candidate> winners;
  for (const auto& c : near)
    if (contained(c) == most) winners.push_back(c);
  if (near.size() > 1 && winners.size() > 1) {  // several places, nothing in D tells which
    g.candidates.clear();
    g.ambiguous = winners;
    for (const auto& w : unknown) g.qualifiers.push_back({w, false});
    return g;
  }
  if (near.size() > 1) {
    g.candidates = winners;  // the one whose names contain the qualifier
  } else if (g.candidates.empty()) {
    g.candidates = near;
  }
  const LocationEntry& chosen = tables.locations[g.candidates.front().index];
  for (const auto& w : unknown) g.qualifiers.push_back({w, names_contain(chosen, w, typo)});
  return g;
}

}  // namespace qaview::language::detail
