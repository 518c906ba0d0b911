// Grounding of target phrases (see target_grounding.hpp).
#include "language/detail/target_grounding.hpp"

#include <algorithm>

namespace qaview::language::detail {

namespace {

bool all_digits(const std::string& s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](unsigned char c) { return c >= '0' && c <= '9'; });
}

/// Words that may be set aside as a modifier: not a number, not a name of a person of D nor a
/// typo of one ("Mikee Chung" is not a Chung called "mikee").
bool droppable(const std::string& w, const ParserTables& tables) {
  if (all_digits(w) || tables.person_tokens.contains(w)) return false;
  return std::none_of(tables.person_tokens.begin(), tables.person_tokens.end(),
                      [&](const std::string& p) { return token_similarity(w, p) >= tables.min_target_similarity; });
}

/// People and targets of D by their names.
TargetGrounding by_name(const std::vector<std::string>& words, const ParserTables& tables) {
  TargetGrounding g;
  g.persons = tables.ground_people(words);
  if (!g.persons.empty()) g.targets.push_back({"person", g.persons.front().similarity, g.persons.front().via});
  for (const auto& o : tables.ground_targets(words, false)) {
    const auto& symbol = tables.targets[o.index].symbol;
    auto it =
        std::find_if(g.targets.begin(), g.targets.end(), [&](const TargetReading& t) { return t.symbol == symbol; });
    if (it == g.targets.end()) {
      g.targets.push_back({symbol, o.similarity, o.via});
    } else if (o.similarity > it->similarity) {
      it->similarity = o.similarity;
      it->via = o.via;
    }
  }
  return g;
}

double best_similarity(const TargetGrounding& g) {
  double best = 0.0;
  for (const auto& t : g.targets) best = std::max(best, t.similarity);
  return best;
}

std::vector<std::string> slice(const std::vector<std::string>& words, std::size_t begin, std::size_t end) {
  return {words.begin() + static_cast<std::ptrdiff_t>(begin), words.begin() + static_cast<std::ptrdiff_t>(end)};
}

}  // namespace

TargetGrounding ground_target_words(const std::vector<std::string>& words, const ParserTables& tables,
                                    const WordNetTargets* wordnet, double wordnet_similarity) {
  TargetGrounding g = by_name(words, tables);
  const std::size_t n = words.size();
  // Leading modifiers: the rest names an entity exactly ("fresh coffee", "any leftover pizza",
  // "a pizza box"); a short rest matched only roughly would be a guess ("to eat" is not "seats").
  if (n > 1 && (g.targets.empty() || best_similarity(g) < 1.0)) {
    for (std::size_t k = 1; k < n && droppable(words[k - 1], tables); ++k) {
      TargetGrounding rest = by_name(slice(words, k, n), tables);
      if (rest.targets.empty() || best_similarity(rest) < 1.0) continue;
      rest.modifiers = slice(words, 0, k);
      return rest;
    }
  }
  if (!g.targets.empty() || !wordnet || n == 0) return g;
  // WordNet: the longest phrase ending at the head noun that WordNet relates to a target. Names of
  // people and places of D are never looked up ("Rose", "lounge").
  const std::string& head = words.back();
  if (tables.person_tokens.contains(head) || tables.location_vocabulary.contains(head)) return g;
  for (std::size_t k = 0; k < n && (k == 0 || droppable(words[k - 1], tables)); ++k) {
    std::string lemma;
    for (std::size_t i = k; i < n; ++i) lemma += (lemma.empty() ? "" : "_") + words[i];
    const auto matches = wordnet->match(lemma);
    if (matches.empty()) continue;
    for (const auto& m : matches)
      g.targets.push_back({tables.targets[m.target].symbol, wordnet_similarity - 0.02 * static_cast<double>(m.depth),
                           MatchedVia::WordNet});
    g.modifiers = slice(words, 0, k);
    return g;
  }
  return g;
}

bool is_quality_word(const std::string& word, const ParserTables& tables, const WordNetTargets* wordnet) {
  if (tables.kb_vocabulary.contains(word) || tables.state_words.contains(word) || in_table(kPlaceWords, word))
    return false;
  return in_table(kQualityWords, word) || (wordnet && wordnet->is_adjective(word));
}

}  // namespace qaview::language::detail
