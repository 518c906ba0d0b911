#include "language/detail/parser_tables.hpp"

#include <algorithm>
#include <map>

namespace qaview::language::detail {

namespace {

void add_location_names(const world::KnowledgeBaseContents& contents, ParserTables& t,
                        std::map<std::string, std::size_t>& location_index) {
  for (const auto& l : contents.locations) {
    LocationEntry entry;
    entry.symbol = l.symbol;
    for (const auto& n : l.names) {
      Name name = make_name(n);
      if (name.tokens.empty()) continue;
      entry.primary.push_back(entry.names.empty());
      entry.names.push_back(std::move(name));
    }
    Name sym = make_name(l.symbol);  // the symbol itself is a name too ("cse101")
    if (!sym.tokens.empty()) {
      entry.names.push_back(std::move(sym));
      entry.primary.push_back(true);
    }
    location_index[l.symbol] = t.locations.size();
    t.locations.push_back(std::move(entry));
  }
}

void add_target_names(const world::KnowledgeBaseContents& contents, ParserTables& t) {
  for (const auto& target : contents.targets) {
    TargetEntry entry;
    entry.symbol = target.symbol;
    entry.kind = target.kind;
    for (const auto& n : target.names) {
      Name name = make_name(n);
      if (name.tokens.empty()) continue;
      if (target.kind == world::TargetKind::State) {
        t.state_phrases.push_back(name.tokens);
        for (const auto& w : name.tokens) t.state_words.insert(w);
      }
      entry.primary.push_back(entry.names.empty());
      entry.names.push_back(std::move(name));
    }
    Name sym = make_name(target.symbol);
    if (!sym.tokens.empty()) {
      entry.names.push_back(std::move(sym));
      entry.primary.push_back(true);
    }
    t.targets.push_back(std::move(entry));
  }
  // English synonyms of the state names of D ("being used" for "in use"), unless already a name.
  std::set<std::string> target_names;
  for (const auto& target : t.targets)
    for (const auto& n : target.names) target_names.insert(n.joined);
  for (const auto& pair : kStateSynonyms) {
    const std::string_view synonym = pair.second;  // (not a structured binding: captured below)
    const Name extra = make_name(std::string(pair.first));
    if (target_names.contains(extra.joined)) continue;
    for (auto& target : t.targets) {
      if (target.kind != world::TargetKind::State) continue;
      const bool has =
          std::any_of(target.names.begin(), target.names.end(), [&](const Name& n) { return n.joined == synonym; });
      if (!has) continue;
      target.names.push_back(extra);
      target.primary.push_back(false);
      t.state_phrases.push_back(extra.tokens);
      for (const auto& w : extra.tokens) t.state_words.insert(w);
      target_names.insert(extra.joined);
      break;
    }
  }
}

void add_people(const world::KnowledgeBaseContents& contents, ParserTables& t,
                const std::map<std::string, std::size_t>& location_index) {
  for (const auto& p : contents.people) {
    PersonEntry entry;
    entry.name = p.name;
    entry.full = make_name(p.name);
    entry.office = p.office;
    std::set<std::string> seen;
    auto add = [&](const Name& n) {
      if (n.tokens.empty() || !seen.insert(n.joined).second) return;
      entry.primary.push_back(entry.names.empty());  // the full name comes first
      entry.names.push_back(n);
    };
    add(entry.full);
    for (const auto& a : p.aliases) add(make_name(a));
    // First and last names on their own ("Chung", "Michael"), one-word aliases with the last
    // name ("Mike Chung").
    if (entry.full.tokens.size() > 1) {
      add(make_name(entry.full.tokens.front()));
      add(make_name(entry.full.tokens.back()));
      const std::size_t count = entry.names.size();
      for (std::size_t k = 0; k < count; ++k)
        if (entry.names[k].tokens.size() == 1 && entry.names[k].tokens[0] != entry.full.tokens.back()) {
          Name both = entry.names[k];
          both.tokens.push_back(entry.full.tokens.back());
          prepare(both);
          add(both);
        }
    }
    for (const auto& n : entry.names)
      for (const auto& w : n.tokens) t.person_tokens.insert(w);
    // Offices are also named after their occupants: "mike office", "michael chung office".
    if (p.office) {
      const auto it = location_index.find(*p.office);
      if (it != location_index.end()) {
        for (const auto& n : entry.names) {
          Name office = n;
          office.tokens.push_back("office");
          prepare(office);
          t.locations[it->second].names.push_back(std::move(office));
          t.locations[it->second].primary.push_back(false);
        }
      }
    }
    t.people.push_back(std::move(entry));
  }
}

template <class Entry>
void build_weights(const std::vector<Entry>& entries, TokenWeights& weights) {
  std::vector<std::vector<Name>> groups;
  for (const auto& e : entries) groups.push_back(e.names);
  weights.build(groups);
}

// Weights the names of every entry and gives their tokens ids in the vocabulary.
template <class Entry>
void weigh_and_index(std::vector<Entry>& entries, const TokenWeights& weights, Vocabulary& vocabulary) {
  for (auto& e : entries)
    for (auto& n : e.names) {
      weights.apply(n);
      vocabulary.add(n);
    }
}

// The entries whose best name matches the phrase at least `min_similarity`, best first (ties by
// `key`); the three kinds differ only in weights, beta, threshold and filter.
template <class Entry, class Keep, class Key>
std::vector<Candidate> ground(const std::vector<std::string>& tokens, const TokenWeights& weights,
                              const Vocabulary& vocabulary, const std::vector<Entry>& entries, double beta,
                              double min_similarity, Keep&& keep, Key&& key) {
  std::vector<Candidate> out;
  if (tokens.empty()) return out;
  Name phrase = make_phrase(tokens);
  weights.apply(phrase);
  SimilarityCache cache(phrase, vocabulary);
  for (std::size_t i = 0; i < entries.size(); ++i) {
    if (!keep(entries[i])) continue;
    double best = 0.0;
    bool primary = false;
    for (std::size_t k = 0; k < entries[i].names.size(); ++k) {
      const double s = phrase_similarity(phrase, entries[i].names[k], beta, cache);
      if (s > best || (s == best && entries[i].primary[k] && !primary)) {
        best = s;
        primary = entries[i].primary[k];
      }
    }
    if (best >= min_similarity)
      out.push_back({i, best, best < 1.0 ? MatchedVia::Fuzzy : primary ? MatchedVia::Name : MatchedVia::Alias});
  }
  std::sort(out.begin(), out.end(), [&](const Candidate& a, const Candidate& b) {
    return a.similarity != b.similarity ? a.similarity > b.similarity : key(entries[a.index]) < key(entries[b.index]);
  });
  return out;
}

}  // namespace

ParserTables::ParserTables(const world::KnowledgeBase& knowledge, const ParserOptions& options)
    : min_location_similarity(options.min_location_similarity), min_target_similarity(options.min_target_similarity) {
  for (const auto& e : kLexicon) lexicon.emplace(std::string(e.word), std::make_pair(e.word_class, e.past));
  const auto& contents = knowledge.contents();
  std::map<std::string, std::size_t> location_index;
  add_location_names(contents, *this, location_index);
  add_target_names(contents, *this);
  add_people(contents, *this, location_index);
  build_weights(locations, location_weights);
  build_weights(targets, target_weights);
  build_weights(people, person_weights);
  weigh_and_index(locations, location_weights, vocabulary);
  weigh_and_index(targets, target_weights, vocabulary);
  weigh_and_index(people, person_weights, vocabulary);
  for (const auto& l : locations)
    for (const auto& n : l.names)
      for (const auto& w : n.tokens) {
        kb_vocabulary.insert(w);
        location_vocabulary.insert(w);
      }
  for (const auto& t : targets)
    for (const auto& n : t.names)
      for (const auto& w : n.tokens) kb_vocabulary.insert(w);
  for (const auto& w : person_tokens) kb_vocabulary.insert(w);
}

std::vector<Candidate> ParserTables::ground_locations(const std::vector<std::string>& tokens) const {
  return ground_locations(tokens, min_location_similarity);
}

std::vector<Candidate> ParserTables::ground_locations(const std::vector<std::string>& tokens,
                                                      double min_similarity) const {
  return ground(
      tokens, location_weights, vocabulary, locations, kLocationBeta, min_similarity,
      [](const LocationEntry&) { return true; }, [](const LocationEntry& l) -> const std::string& { return l.symbol; });
}

std::vector<Candidate> ParserTables::ground_people(const std::vector<std::string>& tokens) const {
  return ground(
      tokens, person_weights, vocabulary, people, 1.0, min_target_similarity, [](const PersonEntry&) { return true; },
      [](const PersonEntry& p) -> const std::string& { return p.name; });
}

std::vector<Candidate> ParserTables::ground_targets(const std::vector<std::string>& tokens, bool states_only) const {
  return ground(
      tokens, target_weights, vocabulary, targets, 1.0, min_target_similarity,
      [&](const TargetEntry& t) { return !states_only || t.kind == world::TargetKind::State; },
      [](const TargetEntry& t) -> const std::string& { return t.symbol; });
}

}  // namespace qaview::language::detail
