// QuestionParser: normalise → tokenise → tag → chunk (NP / PP / ADJP) → relation templates →
// grounding in D by string similarity → P(z | q).
#include "qaview/language/question_parser.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <set>
#include <unordered_map>
#include <unordered_set>

#include "language/detail/grounding.hpp"
#include "language/detail/lexicon.hpp"
#include "qaview/core/error.hpp"
#include "qaview/language/similarity.hpp"

namespace qaview::language {

using detail::Cls;
using detail::Name;

namespace {

template <std::size_t N>
bool contains(const std::string_view (&table)[N], std::string_view w) {
  return std::find(std::begin(table), std::end(table), w) != std::end(table);
}

bool all_digits(const std::string& s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](unsigned char c) { return c >= '0' && c <= '9'; });
}

bool alphabetic_ascii(const std::string& s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](unsigned char c) { return (c >= 'a' && c <= 'z'); });
}

// ---------------------------------------------------------------------------------------------
// Chunks

enum class CT {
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

struct NounPhrase {
  std::vector<std::string> head;       // content keys
  std::vector<std::string> possessor;  // "mike" in "mike's office" / "the office of mike"
  std::string poss_pronoun;            // his / her / their / my / your / our / its
  enum class Kind { Content, PersonPron, ThingPron, Pron } kind = Kind::Content;
  std::string pron;              // Pron: the pronoun
  bool possessive_only = false;  // "at mike's"
  bool determiner = false;       // starts with a determiner ("the kitchen big")
  bool plural_person = false;
};

struct Chunk {
  CT type = CT::Other;
  std::size_t begin = 0, end = 0;  // token span [begin, end)
  std::string word;                // key of the first token
  bool past = false;
  NounPhrase np;                         // NP, or the object of a LocPP
  std::vector<NounPhrase> alternatives;  // LocPP: further coordinated objects ("or in his office")
  std::vector<std::string> state;        // State: the state words
};

// ---------------------------------------------------------------------------------------------
// The outcome of template matching, before grounding.

struct Relation {
  std::string name;
  const NounPhrase* target = nullptr;                    // G as a noun phrase
  const Chunk* state = nullptr;                          // G as a state
  std::vector<const Chunk*> loc_pps;                     // L as prepositional phrases
  const NounPhrase* location_np = nullptr;               // L as a noun phrase
  std::vector<const NounPhrase*> location_alternatives;  // "check the library and the cafeteria"
  bool whole_building = false;                           // a search, not a look
  bool default_office = false;                           // only a person: look in their office
  bool past = false;
  std::string clause_label = "SQ";
  std::size_t clause_begin = 0;  // index into the filtered chunk list
};

struct Candidate {
  std::size_t index;
  double d;
};

}  // namespace

// ---------------------------------------------------------------------------------------------

struct QuestionParser::Impl {
  ParserOptions options;

  struct LocationInfo {
    std::string symbol;
    std::vector<Name> names;
  };
  struct TargetInfo {
    std::string symbol;
    world::TargetKind kind;
    std::vector<Name> names;
  };
  struct PersonInfo {
    std::string name;
    Name full;
    std::vector<Name> names;
    std::optional<std::string> office;
  };

  std::vector<LocationInfo> locations;
  std::vector<TargetInfo> targets;
  std::vector<PersonInfo> people;
  std::vector<std::vector<std::string>> state_phrases;  // token sequences of state names
  std::set<std::string> state_words;
  detail::TokenWeights location_weights, target_weights, person_weights;
  detail::Vocabulary vocabulary;  // distinct tokens of every name above
  std::unordered_map<std::string, std::pair<Cls, bool>> lexicon;
  std::unordered_set<std::string> kb_vocabulary;  // tokens of all names in D
  std::unordered_set<std::string> person_tokens;
  std::unordered_set<std::string> location_vocabulary;
  static constexpr double kBeta = 1.5;  // recall weight of the soft F-measure

  Impl(const world::KnowledgeBase& kb, ParserOptions opts);

  // Pipeline stages.
  void tag(std::vector<Token>& tokens, std::vector<Cls>& cls, std::vector<bool>& past) const;
  std::vector<Chunk> chunk(const std::vector<Token>& tokens, const std::vector<Cls>& cls,
                           const std::vector<bool>& past) const;
  std::size_t state_match(const std::vector<Token>& tokens, std::size_t i) const;
  std::optional<Relation> match(const std::vector<const Chunk*>& c, bool anywhere) const;
  std::optional<Relation> match_clause(const std::vector<const Chunk*>& c, std::size_t b, bool anywhere) const;
  std::optional<Relation> match_imperative(const std::vector<const Chunk*>& c, std::size_t b,
                                           const std::string& verb) const;

  // Grounding: the entries whose best name matches the phrase at least `min_similarity`, best
  // first (ties by `key`); the three kinds differ only in weights, beta, threshold and filter.
  template <class Entry, class Keep, class Key>
  std::vector<Candidate> ground(const std::vector<std::string>& tokens, const detail::TokenWeights& weights,
                                const std::vector<Entry>& entries, double beta, double min_similarity, Keep&& keep,
                                Key&& key) const;
  std::vector<Candidate> ground_locations(const std::vector<std::string>& tokens) const;
  std::vector<Candidate> ground_people(const std::vector<std::string>& tokens) const;
  std::vector<Candidate> ground_targets(const std::vector<std::string>& tokens, bool states_only) const;
  void resolve(const Relation& rel, ParseResult& out) const;
};

QuestionParser::Impl::Impl(const world::KnowledgeBase& kb, ParserOptions opts) : options(std::move(opts)) {
  for (const auto& e : detail::kLexicon) lexicon.emplace(std::string(e.word), std::make_pair(e.cls, e.past));
  const auto& contents = kb.contents();
  std::map<std::string, std::size_t> location_index;
  for (const auto& l : contents.locations) {
    LocationInfo info;
    info.symbol = l.symbol;
    for (const auto& n : l.names) {
      Name name = detail::make_name(n);
      if (!name.tokens.empty()) info.names.push_back(std::move(name));
    }
    Name sym = detail::make_name(l.symbol);  // the symbol itself is a name too ("cse101")
    if (!sym.tokens.empty()) info.names.push_back(std::move(sym));
    location_index[l.symbol] = locations.size();
    locations.push_back(std::move(info));
  }
  for (const auto& t : contents.targets) {
    TargetInfo info;
    info.symbol = t.symbol;
    info.kind = t.kind;
    for (const auto& n : t.names) {
      Name name = detail::make_name(n);
      if (name.tokens.empty()) continue;
      if (t.kind == world::TargetKind::State) {
        state_phrases.push_back(name.tokens);
        for (const auto& w : name.tokens) state_words.insert(w);
      }
      info.names.push_back(std::move(name));
    }
    Name sym = detail::make_name(t.symbol);
    if (!sym.tokens.empty()) info.names.push_back(std::move(sym));
    targets.push_back(std::move(info));
  }
  // English synonyms of the state names of D ("being used" for "in use"), unless already a name.
  std::set<std::string> target_names;
  for (const auto& t : targets)
    for (const auto& n : t.names) target_names.insert(n.joined);
  for (const auto& pair : detail::kStateSynonyms) {
    const std::string_view synonym = pair.second;  // (not a structured binding: captured below)
    const Name extra = detail::make_name(std::string(pair.first));
    if (target_names.contains(extra.joined)) continue;
    for (auto& t : targets) {
      if (t.kind != world::TargetKind::State) continue;
      const bool has = std::any_of(t.names.begin(), t.names.end(), [&](const Name& n) { return n.joined == synonym; });
      if (!has) continue;
      t.names.push_back(extra);
      state_phrases.push_back(extra.tokens);
      for (const auto& w : extra.tokens) state_words.insert(w);
      target_names.insert(extra.joined);
      break;
    }
  }
  for (const auto& p : contents.people) {
    PersonInfo info;
    info.name = p.name;
    info.full = detail::make_name(p.name);
    info.office = p.office;
    std::set<std::string> seen;
    auto add = [&](const Name& n) {
      if (!n.tokens.empty() && seen.insert(n.joined).second) info.names.push_back(n);
    };
    add(info.full);
    for (const auto& a : p.aliases) add(detail::make_name(a));
    // First and last names on their own ("Chung", "Michael"), one-word aliases with the last
    // name ("Mike Chung").
    if (info.full.tokens.size() > 1) {
      add(detail::make_name(info.full.tokens.front()));
      add(detail::make_name(info.full.tokens.back()));
      const std::size_t count = info.names.size();
      for (std::size_t k = 0; k < count; ++k)
        if (info.names[k].tokens.size() == 1 && info.names[k].tokens[0] != info.full.tokens.back()) {
          Name both = info.names[k];
          both.tokens.push_back(info.full.tokens.back());
          detail::prepare(both);
          add(both);
        }
    }
    for (const auto& n : info.names)
      for (const auto& w : n.tokens) person_tokens.insert(w);
    // Offices are also named after their occupants: "mike office", "michael chung office".
    if (p.office) {
      const auto it = location_index.find(*p.office);
      if (it != location_index.end()) {
        for (const auto& n : info.names) {
          Name office = n;
          office.tokens.push_back("office");
          detail::prepare(office);
          locations[it->second].names.push_back(std::move(office));
        }
      }
    }
    people.push_back(std::move(info));
  }
  std::vector<std::vector<Name>> groups;
  for (const auto& l : locations) groups.push_back(l.names);
  location_weights.build(groups);
  groups.clear();
  for (const auto& t : targets) groups.push_back(t.names);
  target_weights.build(groups);
  groups.clear();
  for (const auto& p : people) groups.push_back(p.names);
  person_weights.build(groups);
  for (auto& l : locations)
    for (auto& n : l.names) location_weights.apply(n);
  for (auto& t : targets)
    for (auto& n : t.names) target_weights.apply(n);
  for (auto& p : people)
    for (auto& n : p.names) person_weights.apply(n);
  for (auto& l : locations)
    for (auto& n : l.names) vocabulary.add(n);
  for (auto& t : targets)
    for (auto& n : t.names) vocabulary.add(n);
  for (auto& p : people)
    for (auto& n : p.names) vocabulary.add(n);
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

// ---------------------------------------------------------------------------------------------
// Tagging

void QuestionParser::Impl::tag(std::vector<Token>& tokens, std::vector<Cls>& cls, std::vector<bool>& past) const {
  cls.assign(tokens.size(), Cls::Unknown);
  past.assign(tokens.size(), false);
  for (std::size_t i = 0; i < tokens.size(); ++i) {
    Token& t = tokens[i];
    if (t.kind != TokenKind::Word) continue;
    if (all_digits(t.key)) {
      cls[i] = Cls::Number;
      continue;
    }
    auto it = lexicon.find(t.key);
    if (it == lexicon.end() && !kb_vocabulary.contains(t.key) && alphabetic_ascii(t.key) && t.key.size() >= 2) {
      // A misspelt closed-class word: an adjacent swap ("teh") or one missing letter ("ther").
      std::string fix;
      for (std::string_view cand : detail::kCorrectable) {
        if (cand.size() == t.key.size()) {
          for (std::size_t k = 0; k + 1 < cand.size(); ++k) {
            std::string swapped = t.key;
            std::swap(swapped[k], swapped[k + 1]);
            if (swapped == cand) {
              fix = cand;
              break;
            }
          }
        } else if (t.key.size() >= 3 && cand.size() == t.key.size() + 1 && edit_distance(cand, t.key) == 1) {
          fix = cand;
        }
        if (!fix.empty()) break;
      }
      if (!fix.empty()) {
        t.key = fix;
        it = lexicon.find(t.key);
      }
    }
    if (it != lexicon.end()) {
      cls[i] = it->second.first;
      past[i] = it->second.second;
    } else if (contains(detail::kTitles, t.key) && i + 1 < tokens.size() &&
               (tokens[i + 1].text == "." || person_tokens.contains(tokens[i + 1].key))) {
      cls[i] = Cls::Det;  // "Dr." / "Professor" before a name: like a determiner
      if (i + 1 < tokens.size() && tokens[i + 1].text == ".") tokens[i + 1].kind = TokenKind::Symbol;
    }
  }
  // Context: KB words used as nouns ("the robot lab", "print room"), "'s", "her", "there", "that".
  auto content_at = [&](std::size_t j) {
    return j < tokens.size() && tokens[j].kind == TokenKind::Word && (cls[j] == Cls::Unknown || cls[j] == Cls::Number);
  };
  for (std::size_t i = 0; i < tokens.size(); ++i) {
    if (tokens[i].kind != TokenKind::Word) continue;
    const Cls c = cls[i];
    const bool soft = c == Cls::Intj || c == Cls::Verb || c == Cls::FrameVerb || c == Cls::Particle ||
                      (c == Cls::Adverb && tokens[i].key != "please");
    if (soft && kb_vocabulary.contains(tokens[i].key)) {
      const bool after_det = i > 0 && (cls[i - 1] == Cls::Det || cls[i - 1] == Cls::PossPron || content_at(i - 1));
      const bool before_content = content_at(i + 1) || (i + 1 < tokens.size() && cls[i + 1] == Cls::Number);
      if (after_det || before_content) cls[i] = Cls::Unknown;
    }
  }
  for (std::size_t i = 0; i < tokens.size(); ++i) {
    if (tokens[i].kind != TokenKind::Word) continue;
    if (tokens[i].key == "her" && !(content_at(i + 1))) cls[i] = Cls::Pron;
    if (tokens[i].key == "that" && i > 0 && cls[i - 1] == Cls::FrameVerb) cls[i] = Cls::Comp;
  }
}

std::size_t QuestionParser::Impl::state_match(const std::vector<Token>& tokens, std::size_t i) const {
  std::size_t best = 0;
  for (const auto& phrase : state_phrases) {
    if (phrase.size() <= best || i + phrase.size() > tokens.size()) continue;
    bool ok = true;
    for (std::size_t k = 0; k < phrase.size() && ok; ++k) {
      const Token& t = tokens[i + k];
      if (t.kind != TokenKind::Word) {
        ok = false;
      } else if (t.key != phrase[k]) {
        // A misspelt state word ("ocupied"): long, same first letter, not a known other word.
        ok = phrase[k].size() >= 5 && t.key.size() >= 4 && t.key[0] == phrase[k][0] && !lexicon.contains(t.key) &&
             !contains(detail::kTimeWords, t.key) && !kb_vocabulary.contains(t.key) &&
             detail::token_similarity(t.key, phrase[k]) >= 0.8;
      }
    }
    if (ok) best = phrase.size();
  }
  return best;
}

// ---------------------------------------------------------------------------------------------
// Chunking

std::vector<Chunk> QuestionParser::Impl::chunk(const std::vector<Token>& tokens, const std::vector<Cls>& cls,
                                               const std::vector<bool>& past) const {
  std::vector<Chunk> out;
  const std::size_t n = tokens.size();
  auto is_word = [&](std::size_t j) { return j < n && tokens[j].kind == TokenKind::Word; };
  auto is_content = [&](std::size_t j) {
    return is_word(j) &&
           (cls[j] == Cls::Unknown || cls[j] == Cls::Number || cls[j] == Cls::PersonPron || cls[j] == Cls::ThingPron) &&
           tokens[j].key != "'s";
  };
  auto np_start = [&](std::size_t j) {
    return is_word(j) && (is_content(j) || cls[j] == Cls::Det || cls[j] == Cls::PossPron || cls[j] == Cls::Pron);
  };

  // Parses an NP at j; returns the end index (j when none). `in_pp` allows "at mike's".
  auto parse_np = [&](std::size_t j, bool in_pp, NounPhrase& np, auto& self) -> std::size_t {
    const std::size_t start = j;
    if (is_word(j) && cls[j] == Cls::Pron) {
      np.kind = NounPhrase::Kind::Pron;
      np.pron = tokens[j].key;
      return j + 1;
    }
    while (is_word(j) && (cls[j] == Cls::Det || cls[j] == Cls::PossPron)) {
      if (cls[j] == Cls::PossPron)
        np.poss_pronoun = tokens[j].key;
      else
        np.determiner = true;
      ++j;
    }
    std::size_t content = 0;
    while (is_content(j) || (is_word(j) && tokens[j].key == "'s" && content > 0)) {
      // A state phrase ends the NP when used predicatively ("the kitchen busy", "the lights on"),
      // not attributively ("any free seats").
      if (const std::size_t len = state_match(tokens, j); len > 0 && !is_content(j + len)) break;
      if (tokens[j].key == "'s") {
        // Possessive when a noun follows, or at the end of a PP ("at mike's"); else the verb "is".
        if (is_content(j + 1) && state_match(tokens, j + 1) == 0) {
          np.possessor.insert(np.possessor.end(), np.head.begin(), np.head.end());
          np.head.clear();
          ++j;
          continue;
        }
        if (in_pp && !(is_word(j + 1) && (cls[j + 1] == Cls::LocPrep || cls[j + 1] == Cls::Particle))) {
          np.possessor.insert(np.possessor.end(), np.head.begin(), np.head.end());
          np.head.clear();
          np.possessive_only = true;
          ++j;
        }
        break;
      }
      if (cls[j] == Cls::PersonPron)
        np.kind = NounPhrase::Kind::PersonPron;
      else if (cls[j] == Cls::ThingPron)
        np.kind = NounPhrase::Kind::ThingPron;
      else
        np.kind = NounPhrase::Kind::Content;
      np.head.push_back(tokens[j].key);
      ++content;
      ++j;
    }
    // "something to eat": an infinitival modifier of an indefinite pronoun.
    if (content == 1 && np.kind != NounPhrase::Kind::Content && is_word(j) && tokens[j].key == "to" && is_word(j + 1) &&
        (cls[j + 1] == Cls::Verb || cls[j + 1] == Cls::Unknown)) {
      np.head.push_back(tokens[j].key);
      np.head.push_back(tokens[j + 1].key);
      np.kind = NounPhrase::Kind::Content;
      j += 2;
    }
    if (content == 0 && !np.possessive_only) {
      // "his" alone etc.: not an NP.
      return start;
    }
    // "the office of mike" → possessor mike.
    if (is_word(j) && tokens[j].key == "of" && np_start(j + 1)) {
      NounPhrase of;
      const std::size_t e = self(j + 1, in_pp, of, self);
      if (e > j + 1 && of.kind != NounPhrase::Kind::Pron) {
        std::vector<std::string> poss = of.possessor;
        poss.insert(poss.end(), of.head.begin(), of.head.end());
        np.possessor.insert(np.possessor.begin(), poss.begin(), poss.end());
        if (np.poss_pronoun.empty()) np.poss_pronoun = of.poss_pronoun;
        j = e;
      }
    }
    return j;
  };

  auto is_time = [&](const NounPhrase& np) {
    return !np.head.empty() && np.possessor.empty() && contains(detail::kTimeWords, np.head.back());
  };
  auto past_np = [&](std::size_t b, std::size_t e) {
    for (std::size_t k = b; k < e; ++k)
      if (past[k]) return true;
    return false;
  };

  // A phrase over a time word ("at the moment", "this morning") is an adverbial, not a place.
  auto push_phrase = [&](Chunk c) {
    if (is_time(c.np)) {
      c.type = CT::Adverb;
      c.past = past_np(c.begin, c.end);
    }
    out.push_back(std::move(c));
  };
  std::size_t i = 0;
  while (i < n) {
    Chunk c;
    c.begin = i;
    c.word = tokens[i].key;
    if (tokens[i].kind == TokenKind::Symbol) {
      ++i;  // emoji and other symbols carry no grammar
      continue;
    }
    if (tokens[i].kind == TokenKind::Punctuation) {
      c.type = CT::Punct;
      c.end = ++i;
      out.push_back(std::move(c));
      continue;
    }
    // State words ("occupied", "in use", "the lights on"), with a leading determiner.
    std::size_t det = 0;
    while (is_word(i + det) && cls[i + det] == Cls::Det && det < 2) ++det;
    if (const std::size_t len = state_match(tokens, i + det); len > 0 && (det == 0 || !is_content(i + det + len))) {
      c.type = CT::State;
      for (std::size_t k = i + det; k < i + det + len; ++k) c.state.push_back(tokens[k].key);
      i += det + len;
      c.end = i;
      out.push_back(std::move(c));
      continue;
    }
    const Cls k = cls[i];
    if (k == Cls::Being && is_word(i + 1) && cls[i + 1] == Cls::Verb && tokens[i + 1].key.ends_with("ed")) {
      c.type = CT::State;  // "being used", "being cleaned"
      c.state = {tokens[i].key, tokens[i + 1].key};
      i += 2;
      c.end = i;
      out.push_back(std::move(c));
      continue;
    }
    if (k == Cls::LocPrep) {
      NounPhrase np;
      const std::size_t e = np_start(i + 1) ? parse_np(i + 1, true, np, parse_np) : i + 1;
      if (e > i + 1 && np.kind != NounPhrase::Kind::Pron) {
        c.type = CT::LocPP;
        c.np = std::move(np);
        i = e;
        // Coordination: "in the lab or (in) his office".
        while (is_word(i) && cls[i] == Cls::Conj) {
          std::size_t j = i + 1;
          if (is_word(j) && cls[j] == Cls::LocPrep) ++j;
          NounPhrase alt;
          const std::size_t e2 = np_start(j) ? parse_np(j, true, alt, parse_np) : j;
          if (e2 == j || alt.kind == NounPhrase::Kind::Pron) break;
          c.alternatives.push_back(std::move(alt));
          i = e2;
        }
        c.end = i;
        push_phrase(std::move(c));
        continue;
      }
      c.type = CT::Particle;  // "is mike in?"
      c.end = ++i;
      out.push_back(std::move(c));
      continue;
    }
    if (np_start(i) && (k != Cls::Det || np_start(i + 1) || is_content(i + 1))) {
      NounPhrase np;
      const std::size_t e = parse_np(i, false, np, parse_np);
      if (e > i) {
        c.type = CT::NP;
        c.np = std::move(np);
        i = e;
        c.end = i;
        push_phrase(std::move(c));
        continue;
      }
    }
    c.past = past[i];
    switch (k) {
      case Cls::Be:
        c.type = CT::Be;
        break;
      case Cls::Do:
        c.type = CT::Do;
        break;
      case Cls::Have:
        c.type = CT::Have;
        break;
      case Cls::Modal:
        c.type = CT::Modal;
        break;
      case Cls::There: {
        const bool next_be = is_word(i + 1) && (cls[i + 1] == Cls::Be || tokens[i + 1].key == "'s");
        const bool prev_aux = i > 0 && (cls[i - 1] == Cls::Be || cls[i - 1] == Cls::Being);
        c.type = (next_be || (prev_aux && (np_start(i + 1) || (is_word(i + 1) && cls[i + 1] == Cls::Being))))
                     ? CT::There
                     : CT::Particle;
        break;
      }
      case Cls::Wh:
        c.type = CT::Wh;
        break;
      case Cls::Prep:
        c.type = CT::Prep;
        break;
      case Cls::Comp:
        c.type = CT::Comp;
        break;
      case Cls::Conj:
        c.type = CT::Conj;
        break;
      case Cls::FrameVerb:
        c.type = CT::FrameVerb;
        break;
      case Cls::Verb:
        c.type = CT::Verb;
        break;
      case Cls::Particle:
        c.type = CT::Particle;
        break;
      case Cls::Adverb:
        c.type = CT::Adverb;
        break;
      case Cls::Intj:
        c.type = CT::Intj;
        break;
      case Cls::Neg:
        c.type = CT::Neg;
        break;
      case Cls::Being:
        c.type = CT::Being;
        break;
      default:
        c.type = tokens[i].key == "'s" ? CT::Be : CT::Other;
        break;
    }
    c.end = ++i;
    out.push_back(std::move(c));
  }
  return out;
}

// ---------------------------------------------------------------------------------------------
// Relation templates T_i

namespace {

/// Skips adverbial particles at the end of a clause ("there", "here", "right now").
std::size_t trim_end(const std::vector<const Chunk*>& c, std::size_t b) {
  std::size_t e = c.size();
  while (e > b && (c[e - 1]->type == CT::Particle && c[e - 1]->word != "in")) --e;
  return e;
}

}  // namespace

std::optional<Relation> QuestionParser::Impl::match_imperative(const std::vector<const Chunk*>& c, std::size_t b,
                                                               const std::string& verb) const {
  // VERB [in/into/at/on] NP [for NP] [LocPP]*  |  VERB for NP [LocPP]*
  Relation r;
  r.name = "imperative";
  r.clause_label = "VP";
  r.clause_begin = b;
  const NounPhrase* object = nullptr;
  const NounPhrase* sought = nullptr;
  for (std::size_t i = b; i < c.size(); ++i) {
    const Chunk* k = c[i];
    if (k->type == CT::NP && !object && k->np.kind != NounPhrase::Kind::Pron)
      object = &k->np;
    else if (k->type == CT::Conj && object && !sought && r.loc_pps.empty() && i + 1 < c.size() &&
             c[i + 1]->type == CT::NP && c[i + 1]->np.kind == NounPhrase::Kind::Content) {
      r.location_alternatives.push_back(&c[i + 1]->np);
      ++i;
    } else if (k->type == CT::NP && k->np.kind == NounPhrase::Kind::Pron)
      continue;  // "tell me", "for me"
    else if (k->type == CT::Prep && k->word == "for" && i + 1 < c.size() && c[i + 1]->type == CT::NP) {
      if (c[i + 1]->np.kind != NounPhrase::Kind::Pron) sought = &c[i + 1]->np;
      ++i;
    } else if (k->type == CT::LocPP)
      r.loc_pps.push_back(k);
    else if (k->type == CT::Particle || k->type == CT::Adverb || k->type == CT::Being)
      continue;
    else if (k->type == CT::Prep && (k->word == "at" || k->word == "to"))
      continue;
    else if (k->type == CT::State && object)
      r.state = k;
    else
      return std::nullopt;
  }
  const bool search = verb == "find" || verb == "search" || verb == "finding";
  if (!r.loc_pps.empty()) {
    r.target = sought ? sought : object;
    return r;
  }
  if (sought && object) {  // "check the kitchen for food"
    r.location_np = object;
    r.target = sought;
    return r;
  }
  if (sought || (object && search)) {  // "look for Tom", "find a stapler"
    r.target = sought ? sought : object;
    r.whole_building = true;
    r.name = "search";
    return r;
  }
  if (object) {
    if (r.state) {
      r.location_np = object;
      r.name = "imperative-state";
      return r;
    }
    r.location_np = object;  // "check the kitchen" (or a person: "check on Mike", resolved later)
    return r;
  }
  return std::nullopt;
}

std::optional<Relation> QuestionParser::Impl::match_clause(const std::vector<const Chunk*>& c, std::size_t b,
                                                           bool anywhere) const {
  const std::size_t e = trim_end(c, b);
  if (b >= e) return std::nullopt;
  auto type = [&](std::size_t i) { return i < e ? c[i]->type : CT::Other; };
  // Locative PPs from i to the end (optionally after participles "sitting", "working").
  // A modifier "for me", "from Mike", "by anyone" between the phrases.
  auto modifier = [&](std::size_t i) {
    return type(i) == CT::Prep && (c[i]->word == "for" || c[i]->word == "from" || c[i]->word == "by") &&
           type(i + 1) == CT::NP;
  };
  auto pps_to_end = [&](std::size_t i, Relation& r) {
    while (i < e && (type(i) == CT::Verb || type(i) == CT::Being || type(i) == CT::Particle || modifier(i)))
      i += modifier(i) ? 2 : 1;
    if (i >= e || type(i) != CT::LocPP) return false;
    for (; i < e; ++i) {
      if (type(i) == CT::LocPP)
        r.loc_pps.push_back(c[i]);
      else if (modifier(i))
        ++i;
      else if (type(i) != CT::Particle && type(i) != CT::Adverb)
        return false;
    }
    return true;
  };
  auto rest_is_particles = [&](std::size_t i) {
    for (; i < e; ++i) {
      if (modifier(i))
        ++i;
      else if (type(i) != CT::Particle && type(i) != CT::Adverb && type(i) != CT::Being)
        return false;
    }
    return true;
  };
  Relation r;
  r.clause_begin = b;
  const CT t0 = type(b);
  // A fronted PP: "in the kitchen, is there food?" — move it to the end.
  if (t0 == CT::LocPP && e - b > 2 && type(b + 1) != CT::LocPP) {  // (rotates once: no recursion loop)
    std::vector<const Chunk*> rotated(c.begin() + static_cast<std::ptrdiff_t>(b + 1),
                                      c.begin() + static_cast<std::ptrdiff_t>(e));
    rotated.push_back(c[b]);
    auto m = match_clause(rotated, 0, anywhere);
    if (m) {
      // Pointers refer to chunks, still valid; the index does not matter for output.
      m->clause_begin = b;
    }
    return m;
  }
  if (t0 == CT::Be || t0 == CT::Have || t0 == CT::Do) {
    r.past = c[b]->past;
    std::size_t i = b + 1;
    if (t0 == CT::Have && type(i) == CT::NP && type(i + 1) == CT::Being) {  // has anyone been in L
      r.past = true;
      r.name = "presence";
      r.target = &c[i]->np;
      if (pps_to_end(i + 2, r)) return r;
      return std::nullopt;
    }
    if (t0 == CT::Have && type(i) == CT::There && type(i + 1) == CT::Being && type(i + 2) == CT::NP) {
      r.past = true;
      r.name = "existential";
      r.target = &c[i + 2]->np;
      if (pps_to_end(i + 3, r)) return r;
      return std::nullopt;
    }
    if (t0 == CT::Do && type(i) == CT::NP && type(i + 1) == CT::Have && type(i + 2) == CT::NP) {
      // "does the kitchen have coffee", "do we have mail in the mail room"
      r.name = "possession";
      r.target = &c[i + 2]->np;
      if (c[i]->np.kind == NounPhrase::Kind::Pron) {
        if (pps_to_end(i + 3, r)) return r;
        return std::nullopt;
      }
      r.location_np = &c[i]->np;
      return rest_is_particles(i + 3) ? std::optional<Relation>(r) : std::nullopt;
    }
    if (t0 == CT::Do && type(i) == CT::NP && c[i]->np.kind == NounPhrase::Kind::Pron &&
        (type(i + 1) == CT::FrameVerb) && type(i + 2) == CT::NP) {
      // "do you see anyone in the lab"
      r.name = "presence";
      r.target = &c[i + 2]->np;
      if (pps_to_end(i + 3, r)) return r;
      return std::nullopt;
    }
    // A participle that is also a state name ("used") acts as the verb after has / did + subject.
    const bool verb_next = type(i + 1) == CT::Verb || (type(i + 1) == CT::State && c[i + 1]->state.size() == 1 &&
                                                       c[i + 1]->state[0].ends_with("ed"));
    if ((t0 == CT::Do || t0 == CT::Have) && type(i) == CT::NP && verb_next) {
      // "did someone leave medication in the drug room", "has anyone dropped off a parcel at L"
      std::size_t j = i + 2;
      if (type(j) == CT::Particle) ++j;
      if (type(j) == CT::NP && c[j]->np.kind != NounPhrase::Kind::Pron) {
        r.name = "object-placed";
        r.target = &c[j]->np;
        if (pps_to_end(j + 1, r)) return r;
        r.loc_pps.clear();
        if (rest_is_particles(j + 1) && c[j]->np.kind == NounPhrase::Kind::Content) {
          r.name = "presence";                // "has anyone used the phone booth", "did someone enter the lab"
          if (t0 == CT::Have) r.past = true;  // an activity before now: retrospective
          r.target = &c[i]->np;
          r.location_np = &c[j]->np;
          return r;
        }
      }
    }
    if (t0 == CT::Do && type(i) == CT::NP && (type(i + 1) == CT::Verb || type(i + 1) == CT::FrameVerb)) {
      // "did anyone come into the lab", "does anyone sit in room 101"
      r.name = "presence";
      r.target = &c[i]->np;
      if (pps_to_end(i + 2, r)) return r;
      return std::nullopt;
    }
    if (t0 == CT::Have && type(i) == CT::NP && type(i + 1) == CT::Verb) {  // "has the mail arrived in L"
      r.name = "presence";
      r.target = &c[i]->np;
      if (pps_to_end(i + 2, r)) return r;
      if (rest_is_particles(i + 2)) {  // "has Kwame come in yet?": about now, at their office
        r.name = "person";
        r.default_office = true;
        r.past = false;
        return r;
      }
      return std::nullopt;
    }
    if (t0 != CT::Be) return std::nullopt;
    if (type(i) == CT::Neg) ++i;
    if (type(i) == CT::There) {  // is there X in L
      r.name = "existential";
      if (type(i + 1) != CT::NP) return std::nullopt;
      r.target = &c[i + 1]->np;
      if (pps_to_end(i + 2, r)) return r;
      if (rest_is_particles(i + 2)) {
        r.whole_building = anywhere;
        return r;  // no location: reported by the grounding
      }
      return std::nullopt;
    }
    if (type(i) == CT::State && type(i + 1) == CT::LocPP) {  // are the lights on in the lab
      r.name = "state";
      r.state = c[i];
      if (pps_to_end(i + 1, r)) return r;
      return std::nullopt;
    }
    if (type(i) != CT::NP) return std::nullopt;
    const Chunk* subject = c[i];
    // "is Kwame or Ben in room 202": a coordinated subject; the first names the target kind.
    while (type(i + 1) == CT::Conj && type(i + 2) == CT::NP) i += 2;
    if (subject->np.kind == NounPhrase::Kind::Pron && subject->np.pron != "he" && subject->np.pron != "she" &&
        subject->np.pron != "they")
      return std::nullopt;  // "is it raining", "are you ok"
    std::size_t j = i + 1;
    if (type(j) == CT::Being) ++j;
    if (type(j) == CT::State) {  // is L occupied
      r.name = "state";
      r.state = c[j];
      r.location_np = &subject->np;
      std::size_t k = j + 1;
      while (type(k) == CT::LocPP && c[k]->word == "by") ++k;  // "occupied by anyone": the agent
      if (rest_is_particles(k)) return r;
      if (pps_to_end(j + 1, r)) {  // "is anyone busy in the lab" → the PP is the location
        r.location_np = nullptr;
        r.target = &subject->np;
        r.state = nullptr;
        r.name = "presence";
        return r;
      }
      return std::nullopt;
    }
    r.target = &subject->np;
    if (type(j) == CT::Verb && c[j]->word.ends_with("ing") && type(j + 1) == CT::NP && rest_is_particles(j + 2) &&
        c[j + 1]->np.kind == NounPhrase::Kind::Content) {
      r.name = "presence";  // "is somebody using exam room 1"
      r.location_np = &c[j + 1]->np;
      return r;
    }
    if (pps_to_end(j, r)) {
      r.name = "presence";
      return r;
    }
    if (rest_is_particles(j)) {
      r.name = "person";
      r.default_office = true;
      r.whole_building = anywhere;
      return r;
    }
    return std::nullopt;
  }
  if (t0 == CT::There && type(b + 1) == CT::Be) {  // (whether) there is X in L
    r.past = c[b + 1]->past;
    std::size_t i = b + 2;
    if (type(i) == CT::Neg) ++i;
    if (type(i) == CT::Being) {
      r.past = true;
      ++i;
    }
    if (type(i) != CT::NP) return std::nullopt;
    r.name = "existential";
    r.clause_label = "S";
    r.target = &c[i]->np;
    if (pps_to_end(i + 1, r)) return r;
    if (rest_is_particles(i + 1)) {
      r.whole_building = anywhere;
      return r;
    }
    return std::nullopt;
  }
  if (t0 == CT::State && type(b + 1) == CT::Be) {  // (whether) the lights are on in L
    r.past = c[b + 1]->past;
    r.name = "state";
    r.clause_label = "S";
    r.state = c[b];
    if (pps_to_end(b + 2, r)) return r;
    return std::nullopt;
  }
  if (t0 == CT::Wh) {
    const std::string& w = c[b]->word;
    r.clause_label = "SBARQ";
    if (w == "where") {
      r.name = "where";
      r.whole_building = true;
      for (std::size_t i = b + 1; i < e; ++i)
        if (type(i) == CT::NP && c[i]->np.kind != NounPhrase::Kind::Pron) {
          r.target = &c[i]->np;
          return r;
        }
      return std::nullopt;
    }
    if ((w == "who" || w == "what") && (type(b + 1) == CT::Be || type(b + 1) == CT::Have)) {
      r.past = c[b + 1]->past;
      std::size_t i = b + 2;
      if (type(i) == CT::Being) {
        r.past = true;
        ++i;
      }
      if (pps_to_end(i, r)) {
        r.name = w == "who" ? "who" : "what";
        return r;
      }
      return std::nullopt;
    }
    if (w == "how" && type(b + 1) == CT::NP) {  // how many people are (there) in L
      std::size_t i = b + 2;
      if (type(i) != CT::Be) return std::nullopt;
      r.past = c[i]->past;
      ++i;
      if (type(i) == CT::There) ++i;
      r.target = &c[b + 1]->np;
      r.name = "count";
      if (pps_to_end(i, r)) return r;
    }
    return std::nullopt;
  }
  if (t0 == CT::NP) {  // declarative (embedded) or fragment
    const Chunk* subject = c[b];
    if (subject->np.kind == NounPhrase::Kind::Pron && subject->np.pron != "he" && subject->np.pron != "she" &&
        subject->np.pron != "they")
      return std::nullopt;
    std::size_t j = b + 1;
    r.clause_label = "S";
    if (type(j) == CT::Be) {
      r.past = c[j]->past;
      ++j;
      if (type(j) == CT::Neg) ++j;
    } else if (type(j) == CT::Have && type(j + 1) == CT::Being) {
      r.past = true;
      j += 2;
    } else {
      r.clause_label = "FRAG";
    }
    if (type(j) == CT::Being) ++j;
    if (type(j) == CT::State) {
      r.name = "state";
      r.state = c[j];
      r.location_np = &subject->np;
      if (rest_is_particles(j + 1)) return r;
      return std::nullopt;
    }
    r.target = &subject->np;
    if (pps_to_end(j, r)) {
      r.name = r.clause_label == "FRAG" ? "fragment" : "presence";
      return r;
    }
    if (r.clause_label != "FRAG" && rest_is_particles(j)) {
      r.name = "person";
      r.default_office = true;
      return r;
    }
    return std::nullopt;
  }
  if (t0 == CT::Particle && c[b]->word == "out") return match_clause(c, b + 1, anywhere);
  return std::nullopt;
}

std::optional<Relation> QuestionParser::Impl::match(const std::vector<const Chunk*>& c, bool anywhere) const {
  if (c.empty()) return std::nullopt;
  // Frame: everything before "if/whether/that" is a polite or imperative frame made of modals,
  // pronouns and verbs of checking ("could you please check whether …", "I wonder if …").
  auto frame_like = [](const Chunk* k) {
    return k->type == CT::Modal || (k->type == CT::NP && k->np.kind == NounPhrase::Kind::Pron) ||
           k->type == CT::FrameVerb || k->type == CT::Do || k->type == CT::Be || k->type == CT::Have ||
           k->type == CT::Particle || k->type == CT::Conj || k->type == CT::Prep || k->type == CT::Verb ||
           k->type == CT::Being;
  };
  for (std::size_t k = 0; k < c.size() && k < 12; ++k) {
    if (c[k]->type == CT::Comp || (c[k]->type == CT::Wh && k > 0)) {
      bool frame = true;
      bool verb = k == 0;
      for (std::size_t j = 0; j < k && frame; ++j) {
        frame = frame_like(c[j]);
        verb = verb || c[j]->type == CT::FrameVerb;
      }
      if (frame && verb) {
        const std::size_t start = c[k]->type == CT::Comp ? k + 1 : k;
        auto m = match_clause(c, start, anywhere);
        if (!m && c[k]->type == CT::Comp) return std::nullopt;
        if (m) {
          if (m->clause_label == "SQ") m->clause_label = "S";
          return m;
        }
      }
      break;
    }
  }
  // Imperative: [modal you] [please] [go and / try to / mind] VERB …
  std::size_t i = 0;
  bool modal = false;
  if (c[i]->type == CT::Modal && i + 1 < c.size() && c[i + 1]->type == CT::NP &&
      c[i + 1]->np.kind == NounPhrase::Kind::Pron && (c[i + 1]->np.pron == "you" || c[i + 1]->np.pron == "u")) {
    i += 2;
    modal = true;
  }
  // "have a look", "take a look": the determiner was dropped, "look" is the verb.
  if (i + 1 < c.size() && (c[i]->type == CT::Have || (c[i]->type == CT::Verb && c[i]->word == "take")) &&
      c[i + 1]->type == CT::FrameVerb)
    ++i;
  std::string verb;
  std::size_t v = i;
  while (v < c.size() &&
         (c[v]->type == CT::FrameVerb || c[v]->type == CT::Conj || (c[v]->type == CT::Prep && c[v]->word == "to") ||
          (c[v]->type == CT::NP && c[v]->np.kind == NounPhrase::Kind::Pron && !verb.empty()) ||
          (c[v]->type == CT::Particle && !verb.empty()))) {
    if (c[v]->type == CT::FrameVerb) verb = c[v]->word;
    ++v;
  }
  if (!verb.empty() && verb != "go" && verb != "tell" && verb != "know" && verb != "let" && verb != "want" &&
      verb != "need" && verb != "ask" && verb != "say" && verb != "make" && verb != "try" && verb != "wonder" &&
      verb != "mind") {
    // Back up to the last verb so particles and prepositions after it stay with the object.
    std::size_t b = i;
    for (std::size_t k = i; k < v; ++k)
      if (c[k]->type == CT::FrameVerb) b = k + 1;
    if (auto m = match_imperative(c, b, verb)) return m;
  }
  if (modal || !verb.empty()) {
    // "can you tell me is there …" / "tell me who is in the lab"
    if (auto m = match_clause(c, v, anywhere)) return m;
    return std::nullopt;
  }
  return match_clause(c, 0, anywhere);
}

// ---------------------------------------------------------------------------------------------
// Grounding

template <class Entry, class Keep, class Key>
std::vector<Candidate> QuestionParser::Impl::ground(const std::vector<std::string>& tokens,
                                                    const detail::TokenWeights& weights,
                                                    const std::vector<Entry>& entries, double beta,
                                                    double min_similarity, Keep&& keep, Key&& key) const {
  std::vector<Candidate> out;
  if (tokens.empty()) return out;
  Name phrase = detail::make_phrase(tokens);
  weights.apply(phrase);
  detail::SimilarityCache cache(phrase, vocabulary);
  for (std::size_t i = 0; i < entries.size(); ++i) {
    if (!keep(entries[i])) continue;
    double best = 0.0;
    for (const Name& n : entries[i].names) best = std::max(best, detail::phrase_similarity(phrase, n, beta, cache));
    if (best >= min_similarity) out.push_back({i, best});
  }
  std::sort(out.begin(), out.end(), [&](const Candidate& a, const Candidate& b) {
    return a.d != b.d ? a.d > b.d : key(entries[a.index]) < key(entries[b.index]);
  });
  return out;
}

std::vector<Candidate> QuestionParser::Impl::ground_locations(const std::vector<std::string>& tokens) const {
  return ground(
      tokens, location_weights, locations, kBeta, options.min_location_similarity,
      [](const LocationInfo&) { return true; }, [](const LocationInfo& l) -> const std::string& { return l.symbol; });
}

std::vector<Candidate> QuestionParser::Impl::ground_people(const std::vector<std::string>& tokens) const {
  return ground(
      tokens, person_weights, people, 1.0, options.min_target_similarity, [](const PersonInfo&) { return true; },
      [](const PersonInfo& p) -> const std::string& { return p.name; });
}

std::vector<Candidate> QuestionParser::Impl::ground_targets(const std::vector<std::string>& tokens,
                                                            bool states_only) const {
  return ground(
      tokens, target_weights, targets, 1.0, options.min_target_similarity,
      [&](const TargetInfo& t) { return !states_only || t.kind == world::TargetKind::State; },
      [](const TargetInfo& t) -> const std::string& { return t.symbol; });
}

namespace {

std::vector<std::string> np_tokens(const NounPhrase& np) {
  std::vector<std::string> out = np.possessor;
  out.insert(out.end(), np.head.begin(), np.head.end());
  return out;
}

std::string np_text(const NounPhrase& np) {
  std::string s = np.poss_pronoun.empty() ? "" : np.poss_pronoun + " ";
  if (np.kind == NounPhrase::Kind::Pron) return np.pron;
  s += detail::join(np_tokens(np));
  return s;
}

void fail(ParseResult& out, Verdict v, std::string reason) {
  out.valid = false;
  out.verdict = v;
  out.reason = std::move(reason);
}

}  // namespace

void QuestionParser::Impl::resolve(const Relation& rel, ParseResult& out) const {
  out.relation = rel.name;
  out.tense = rel.past ? Tense::Past : out.tense;
  struct Target {
    std::string symbol;
    double d;
  };
  // --- G: the target, and the people mentioned (antecedents of his/her/their).
  std::vector<Target> tgt;
  std::vector<Candidate> persons;
  auto ground_np_target = [&](const NounPhrase& np) -> bool {
    if (np.kind == NounPhrase::Kind::PersonPron) {
      tgt.push_back({"person", 1.0});
      return true;
    }
    if (np.kind == NounPhrase::Kind::ThingPron) {
      tgt.push_back({"any", 1.0});
      return true;
    }
    if (np.kind == NounPhrase::Kind::Pron) {
      fail(out, Verdict::UnresolvedPronoun, "'" + np.pron + "' refers to nobody named in the question");
      return false;
    }
    auto toks = np_tokens(np);
    // "a free chair": the attributive state word does not name the object.
    std::vector<std::string> content;
    for (const auto& w : toks)
      if (!state_words.contains(w)) content.push_back(w);
    if (!content.empty() && content.size() < toks.size()) toks = content;
    persons = ground_people(toks);
    const auto objs = ground_targets(toks, false);
    if (!persons.empty()) tgt.push_back({"person", persons.front().d});
    for (const auto& o : objs) {
      const auto& sym = targets[o.index].symbol;
      auto it = std::find_if(tgt.begin(), tgt.end(), [&](const Target& t) { return t.symbol == sym; });
      if (it == tgt.end())
        tgt.push_back({sym, o.d});
      else
        it->d = std::max(it->d, o.d);
    }
    if (tgt.empty()) {
      fail(out, Verdict::UnknownTarget, "no person or target in the knowledge base matches '" + np_text(np) + "'");
      return false;
    }
    return true;
  };
  if (rel.target && !ground_np_target(*rel.target)) {
    // "Is the kitchen big?": a described thing, not a person whose office we could look into.
    if (rel.default_office && rel.target->determiner && out.verdict == Verdict::UnknownTarget)
      fail(out, Verdict::NotInformation,
           "not an information-checking question: '" + np_text(*rel.target) +
               "' is not a person, and no state of D is asked");
    return;
  }
  if (rel.state) {
    const auto st = ground_targets(rel.state->state, true);
    if (st.empty()) {
      fail(out, Verdict::UnknownTarget,
           "no state in the knowledge base matches '" + detail::join(rel.state->state) + "'");
      return;
    }
    for (const auto& s : st) tgt.push_back({targets[s.index].symbol, s.d});
  }
  if (!rel.target && !rel.state) tgt.push_back({rel.name == "who" ? "person" : "any", 1.0});
  std::stable_sort(tgt.begin(), tgt.end(), [](const Target& a, const Target& b) { return a.d > b.d; });

  // Persons mentioned elsewhere (possessors) also serve as antecedents.
  if (persons.empty() && rel.target && !rel.target->possessor.empty()) persons = ground_people(rel.target->possessor);
  const bool person_target = !persons.empty() && !tgt.empty() && tgt.front().symbol == "person";
  auto top_persons = [&]() {
    std::vector<Candidate> top;
    for (const auto& p : persons)
      if (p.d >= persons.front().d - 0.05) top.push_back(p);
    return top;
  };

  if (rel.whole_building) {
    if (rel.target && tgt.empty()) return;
    fail(out, Verdict::WholeBuilding,
         "searching the whole building" + (rel.target ? " for '" + np_text(*rel.target) + "'" : std::string()) +
             " is out of scope for a single viewpoint; name a location");
    return;
  }

  // --- L: the location phrases, with co-reference.
  struct Loc {
    std::size_t index;
    double d;
  };
  auto offices_of = [&](const std::vector<Candidate>& ps, std::vector<Loc>& locs) -> bool {
    for (const auto& p : ps) {
      if (!people[p.index].office) continue;
      const auto& sym = *people[p.index].office;
      for (std::size_t l = 0; l < locations.size(); ++l)
        if (locations[l].symbol == sym) locs.push_back({l, 1.0});
    }
    return !locs.empty();
  };
  bool unresolved = false;
  std::string unresolved_word;
  bool building = false;
  bool person_place = false;
  bool no_office = false;
  std::string no_office_person;
  auto ground_np_location = [&](const NounPhrase& np) -> std::vector<Loc> {
    std::vector<Loc> locs;
    std::vector<std::string> head = np.head;
    if (np.possessive_only || (head.empty() && !np.possessor.empty())) head = {"office"};
    const bool generic_head = !head.empty() && std::all_of(head.begin(), head.end(), [](const std::string& w) {
      return contains(detail::kOfficeHeads, w);
    });
    std::vector<std::vector<std::string>> phrases;
    const bool third_person = np.poss_pronoun == "his" || np.poss_pronoun == "her" || np.poss_pronoun == "their";
    auto owner_phrase = [&](const std::vector<std::string>& owner) {
      std::vector<std::string> p = owner;
      if (generic_head)
        p.push_back("office");
      else
        p.insert(p.end(), head.begin(), head.end());
      return p;
    };
    if (third_person) {
      if (persons.empty()) {
        unresolved = true;
        unresolved_word = np.poss_pronoun;
        return locs;
      }
      const auto top = top_persons();
      if (generic_head && std::none_of(top.begin(), top.end(),
                                       [&](const Candidate& p) { return people[p.index].office.has_value(); })) {
        no_office = true;  // "Is Anna in her office?" and D knows no office of hers
        no_office_person = people[top.front().index].name;
        return locs;
      }
      if (generic_head) {  // "his office": the office of the person meant, as D assigns it
        offices_of(top, locs);
        return locs;
      }
      for (const auto& p : top) phrases.push_back(owner_phrase(people[p.index].full.tokens));
    } else if (!np.poss_pronoun.empty() && np.poss_pronoun != "its") {
      unresolved = true;  // my / your / our: the robot does not know who is asking
      unresolved_word = np.poss_pronoun;
      return locs;
    } else if (!np.possessor.empty()) {
      const auto owners = ground_people(np.possessor);
      if (!owners.empty() && generic_head) {
        std::vector<Candidate> top;
        for (const auto& o : owners)
          if (o.d >= owners.front().d - 0.05) top.push_back(o);
        if (persons.empty()) persons = top;  // antecedent for later pronouns and messages
        if (!offices_of(top, locs)) {
          no_office = true;
          no_office_person = people[top.front().index].name;
        }
        return locs;
      } else {
        phrases.push_back(owner_phrase(np.possessor));
      }
    } else if (generic_head && person_target && head.size() == 1 && head[0] != "room") {
      // "is Mike in the office?" → his office
      for (const auto& p : top_persons()) phrases.push_back(owner_phrase(people[p.index].full.tokens));
      phrases.push_back(head);
    } else {
      // A person where a place was expected ("check on Aisha") means their office.
      const auto as_person = ground_people(head);
      if (!as_person.empty()) {
        const auto direct = ground_locations(head);
        if (direct.empty() || direct.front().d < as_person.front().d) {
          persons = as_person;
          person_place = true;
          if (offices_of(top_persons(), locs)) return locs;
          no_office = true;
          no_office_person = people[as_person.front().index].name;
          return locs;
        }
      }
      phrases.push_back(head);
    }
    for (const auto& ph : phrases) {
      for (const auto& cand : ground_locations(ph)) {
        auto it = std::find_if(locs.begin(), locs.end(), [&](const Loc& x) { return x.index == cand.index; });
        if (it == locs.end())
          locs.push_back({cand.index, cand.d});
        else
          it->d = std::max(it->d, cand.d);
      }
      const bool has_building_word =
          std::any_of(ph.begin(), ph.end(), [](const std::string& w) { return contains(detail::kBuildingWords, w); });
      if (has_building_word && (locs.empty() || locs.front().d < 0.9)) building = true;
    }
    std::stable_sort(locs.begin(), locs.end(), [](const Loc& a, const Loc& b) { return a.d > b.d; });
    return locs;
  };

  // Candidate location groups: one per coordinated alternative.
  std::vector<std::vector<Loc>> groups;
  if (rel.location_np) {
    const NounPhrase& lnp = *rel.location_np;
    // "is Mike busy?", "check on Mike": a person where a place was expected → their office.
    const auto as_person = lnp.kind == NounPhrase::Kind::Content && lnp.possessor.empty() && lnp.poss_pronoun.empty()
                               ? ground_people(lnp.head)
                               : std::vector<Candidate>{};
    std::vector<Loc> locs;
    if (lnp.kind == NounPhrase::Kind::Pron) {
      fail(out, Verdict::UnresolvedPronoun, "'" + lnp.pron + "' refers to nobody named in the question");
      return;
    }
    if (!as_person.empty()) {
      const auto direct = ground_locations(lnp.head);
      if (direct.empty() || direct.front().d < as_person.front().d) {
        persons = as_person;
        std::vector<Loc> off;
        if (!offices_of(top_persons(), off)) {
          fail(out, Verdict::NoOffice, "the knowledge base has no office for " + people[persons.front().index].name);
          return;
        }
        if (!rel.state || rel.name == "state") {
          tgt.clear();
          tgt.push_back({"person", as_person.front().d});
        }
        groups.push_back(off);
      }
    }
    if (groups.empty()) {
      std::vector<std::string> keep_state_words;
      NounPhrase trimmed = lnp;
      if (rel.state) {  // "is the lab door open" → location "lab"
        std::vector<std::string> h;
        for (const auto& w : trimmed.head)
          if (!state_words.contains(w) || location_vocabulary.contains(w)) h.push_back(w);
        if (!h.empty()) trimmed.head = h;
      }
      groups.push_back(ground_np_location(trimmed));
    }
    for (const NounPhrase* alt : rel.location_alternatives) groups.push_back(ground_np_location(*alt));
  }
  // Several PPs: alternatives of a coordinated PP are separate locations; otherwise the
  // best-grounded PP wins (the others are modifiers such as "on the second floor").
  std::vector<std::vector<Loc>> best_pp;
  double best_pp_d = -1.0;
  for (const Chunk* pp : rel.loc_pps) {
    std::vector<std::vector<Loc>> g;
    g.push_back(ground_np_location(pp->np));
    for (const auto& alt : pp->alternatives) g.push_back(ground_np_location(alt));
    // A coordinated phrase may itself be one name ("copy and print room"): prefer it when better.
    double d = 0.0;
    for (const auto& x : g)
      if (!x.empty()) d = std::max(d, x.front().d);
    if (d > best_pp_d) {
      best_pp_d = d;
      best_pp = std::move(g);
    }
  }
  for (auto& g : best_pp) groups.push_back(std::move(g));

  if (rel.default_office && groups.empty()) {
    if (persons.empty() || tgt.empty() || tgt.front().symbol != "person") {
      fail(out, Verdict::NotInformation, "names no location and no person to look for");
      return;
    }
    std::vector<Loc> off;
    if (!offices_of(top_persons(), off)) {
      fail(out, Verdict::NoOffice,
           "the knowledge base has no office for " + people[persons.front().index].name +
               "; searching the whole building is out of scope");
      return;
    }
    groups.push_back(off);
    tgt = {{"person", persons.front().d}};
  }
  if (person_place && tgt.size() == 1 && tgt.front().symbol == "any") tgt.front().symbol = "person";
  // Drop empty groups (alternatives that ground to nothing).
  std::vector<std::vector<Loc>> grounded;
  for (auto& g : groups)
    if (!g.empty()) grounded.push_back(std::move(g));
  if (grounded.empty()) {
    if (no_office) {
      fail(out, Verdict::NoOffice, "the knowledge base has no office for " + no_office_person);
    } else if (building) {
      fail(out, Verdict::WholeBuilding, "searching the whole building is out of scope for a single viewpoint");
    } else if (unresolved) {
      fail(out, Verdict::UnresolvedPronoun, "'" + unresolved_word + "' refers to nobody named in the question");
    } else if (groups.empty()) {
      fail(out, Verdict::UnknownLocation, "the question names no location");
    } else {
      fail(out, Verdict::UnknownLocation, "no location in the knowledge base matches the question");
    }
    return;
  }
  // The combined score d(L, A(l)) + d(G, B(t)) over the candidates.
  auto descriptors_of = [&](const std::vector<Loc>& locs) {
    std::vector<ScoredDescriptor> ds;
    for (const auto& l : locs)
      for (const auto& t : tgt) {
        ScoredDescriptor d;
        d.location = locations[l.index].symbol;
        d.target = t.symbol;
        d.similarity = l.d + t.d;
        ds.push_back(std::move(d));
      }
    std::sort(ds.begin(), ds.end(), [](const ScoredDescriptor& a, const ScoredDescriptor& b) {
      if (a.similarity != b.similarity) return a.similarity > b.similarity;
      if (a.location != b.location) return a.location < b.location;
      return a.target < b.target;
    });
    return ds;
  };
  // Distinct best locations of the groups.
  std::vector<ScoredDescriptor> all;
  std::set<std::string> distinct;
  for (const auto& g : grounded) distinct.insert(locations[g.front().index].symbol);
  if (grounded.size() > 1 && distinct.size() > 1) {
    for (const auto& g : grounded) {
      auto ds = descriptors_of(g);
      if (!ds.empty() && std::none_of(all.begin(), all.end(),
                                      [&](const ScoredDescriptor& x) { return x.location == ds.front().location; }))
        all.push_back(ds.front());
    }
    double sum = 0.0;
    for (const auto& d : all) sum += d.similarity;
    for (auto& d : all) d.score = sum > 0 ? d.similarity / sum : 0.0;
    out.descriptors = std::move(all);
    std::string names;
    for (const auto& d : out.descriptors) names += (names.empty() ? "" : ", ") + d.location;
    fail(out, Verdict::SeveralLocations,
         "the question names several locations (" + names + "); ask about each separately");
    return;
  }
  all = descriptors_of(grounded.front());
  if (all.size() > options.max_descriptors) all.resize(options.max_descriptors);
  double sum = 0.0;
  for (const auto& d : all) sum += d.similarity;
  for (auto& d : all) d.score = sum > 0 ? d.similarity / sum : 0.0;
  out.descriptors = std::move(all);
  out.valid = true;
  out.verdict = Verdict::Valid;
  out.reason.clear();
}

// ---------------------------------------------------------------------------------------------
// Output helpers

namespace {

std::string penn_tag(const Token& t, Cls c, bool past, bool person, bool state) {
  if (t.kind == TokenKind::Punctuation)
    return t.text == "," ? "," : (t.text == "?" || t.text == "." || t.text == "!") ? "." : ":";
  if (t.kind == TokenKind::Symbol) return "SYM";
  if (t.key == "'s" && c == Cls::Unknown) return "POS";
  switch (c) {
    case Cls::Det:
      return "DT";
    case Cls::PossPron:
      return "PRP$";
    case Cls::Pron:
      return "PRP";
    case Cls::PersonPron:
    case Cls::ThingPron:
      return "NN";
    case Cls::Be:
    case Cls::Do:
    case Cls::Have:
      return past ? "VBD" : "VBZ";
    case Cls::Modal:
      return "MD";
    case Cls::There:
      return "EX";
    case Cls::Wh:
      return (t.key == "who" || t.key == "what" || t.key == "whom") ? "WP" : "WRB";
    case Cls::LocPrep:
    case Cls::Prep:
    case Cls::Comp:
      return t.key == "to" ? "TO" : "IN";
    case Cls::Conj:
      return "CC";
    case Cls::FrameVerb:
    case Cls::Verb:
      return t.key.ends_with("ing") ? "VBG" : past ? "VBD" : "VB";
    case Cls::Particle:
      return "RP";
    case Cls::Adverb:
    case Cls::Neg:
      return "RB";
    case Cls::Intj:
      return "UH";
    case Cls::Being:
      return past ? "VBN" : "VBG";
    case Cls::Number:
      return "CD";
    case Cls::Unknown:
      break;
  }
  if (state) return "JJ";
  return person ? "NNP" : "NN";
}

std::string leaf(const Token& t) {
  return "(" + t.tag + " " + t.text + ")";
}

std::string render_chunk(const Chunk& c, const std::vector<Token>& tokens) {
  std::string inner;
  for (std::size_t k = c.begin; k < c.end; ++k) {
    if (tokens[k].kind == TokenKind::Symbol) continue;
    if (!inner.empty()) inner += ' ';
    inner += leaf(tokens[k]);
  }
  switch (c.type) {
    case CT::NP:
      return "(NP " + inner + ")";
    case CT::State:
      return "(ADJP " + inner + ")";
    case CT::LocPP: {
      // (PP (IN in) (NP …)) with coordinated parts kept flat inside.
      std::string s = "(PP " + leaf(tokens[c.begin]) + " (NP";
      for (std::size_t k = c.begin + 1; k < c.end; ++k)
        if (tokens[k].kind != TokenKind::Symbol) s += " " + leaf(tokens[k]);
      return s + "))";
    }
    case CT::Adverb:
      return c.end - c.begin > 1 ? "(ADVP " + inner + ")" : inner;
    default:
      return inner;
  }
}

}  // namespace

// ---------------------------------------------------------------------------------------------

QuestionParser::QuestionParser(const world::KnowledgeBase& knowledge, ParserOptions options) {
  if (const std::string why = options.validate(); !why.empty()) throw InvalidArgument("ParserOptions", why);
  impl_ = std::make_unique<Impl>(knowledge, std::move(options));
}
QuestionParser::QuestionParser(QuestionParser&&) noexcept = default;
QuestionParser& QuestionParser::operator=(QuestionParser&&) noexcept = default;
QuestionParser::~QuestionParser() = default;

const ParserOptions& QuestionParser::options() const noexcept {
  return impl_->options;
}

std::string ParserOptions::validate() const {
  if (!(min_location_similarity > 0.0 && min_location_similarity <= 1.0))
    return "min_location_similarity: must be in (0, 1]";
  if (!(min_target_similarity > 0.0 && min_target_similarity <= 1.0)) return "min_target_similarity: must be in (0, 1]";
  if (max_input_bytes == 0) return "max_input_bytes: must be > 0";
  if (max_descriptors == 0) return "max_descriptors: must be > 0";
  return {};
}

ParseResult QuestionParser::parse(std::string_view text) const noexcept {
  ParseResult out;
  try {
    const Impl& im = *impl_;
    if (text.size() > im.options.max_input_bytes) {
      fail(out, Verdict::TooLong,
           "the question is " + std::to_string(text.size()) + " bytes long; at most " +
               std::to_string(im.options.max_input_bytes) + " are accepted");
      return out;
    }
    const NormalizedText norm = normalize_text(text);
    out.normalized = norm.text;
    out.tokens = tokenize(norm.text);
    std::vector<Cls> cls;
    std::vector<bool> past;
    im.tag(out.tokens, cls, past);
    const std::vector<Chunk> chunks = im.chunk(out.tokens, cls, past);
    // Tags for output.
    for (std::size_t i = 0; i < out.tokens.size(); ++i) {
      Token& t = out.tokens[i];
      const bool person = im.person_tokens.contains(t.key);
      const bool state = im.state_words.contains(t.key);
      t.tag = penn_tag(t, cls[i], past[i], person, state);
    }
    for (const Chunk& c : chunks)
      if (c.type == CT::State)
        for (std::size_t k = c.begin; k < c.end; ++k)
          if (cls[k] != Cls::Det) out.tokens[k].tag = "JJ";
    const bool any_word =
        std::any_of(out.tokens.begin(), out.tokens.end(), [](const Token& t) { return t.kind == TokenKind::Word; });
    if (!any_word) {
      fail(out, Verdict::Empty,
           norm.replaced > 0 ? "no words (only invalid UTF-8 bytes, replaced)" : "no words in the question");
      out.tree = "(ROOT)";
      return out;
    }
    if (im.locations.empty()) {
      fail(out, Verdict::NoKnowledge, "the knowledge base has no locations");
      return out;
    }
    // Sentences: split at . ! ?; the first one that is a valid question wins, otherwise the one
    // whose failure is most specific.
    bool past_adverb = false;
    bool anywhere = false;
    for (std::size_t i = 0; i < out.tokens.size(); ++i) {
      if (out.tokens[i].kind == TokenKind::Word && cls[i] == Cls::Adverb && past[i]) past_adverb = true;
      if (out.tokens[i].key == "anywhere" || out.tokens[i].key == "somewhere" || out.tokens[i].key == "everywhere")
        anywhere = true;
    }
    std::vector<std::vector<const Chunk*>> sentences(1);
    std::vector<std::vector<const Chunk*>> sentence_all(1);
    std::vector<std::vector<std::size_t>> restarts(1);  // clause starts after a comma ("excuse me, is …")
    for (const Chunk& c : chunks) {
      sentence_all.back().push_back(&c);
      if (c.type == CT::Punct && (c.word == "?" || c.word == "." || c.word == "!")) {
        sentences.emplace_back();
        sentence_all.emplace_back();
        restarts.emplace_back();
        continue;
      }
      if (c.type == CT::Punct && c.word == "," && !sentences.back().empty() && restarts.back().size() < 3)
        restarts.back().push_back(sentences.back().size());
      if (c.type == CT::Punct || c.type == CT::Intj || c.type == CT::Neg || c.type == CT::Other ||
          (c.type == CT::Adverb))
        continue;
      sentences.back().push_back(&c);
    }
    std::optional<ParseResult> best_failure;
    int best_rank = -1;
    std::string tree_inner;
    for (std::size_t s = 0; s < sentences.size(); ++s) {
      // "… or not?": a dangling conjunction at the end carries nothing.
      while (!sentences[s].empty() && sentences[s].back()->type == CT::Conj) sentences[s].pop_back();
      if (sentences[s].empty()) continue;
      auto rel = im.match(sentences[s], anywhere);
      std::vector<const Chunk*> tail;
      for (std::size_t k = 0; !rel && k < restarts[s].size(); ++k) {
        tail.assign(sentences[s].begin() + static_cast<std::ptrdiff_t>(restarts[s][k]), sentences[s].end());
        if (tail.empty()) break;
        rel = im.match(tail, anywhere);
      }
      const std::vector<const Chunk*>& clause_chunks = rel && !tail.empty() ? tail : sentences[s];
      ParseResult attempt = out;
      if (!rel) {
        fail(attempt, Verdict::NotInformation, "not an information-checking question: no relation template fits");
        if (best_rank < 0) {
          best_rank = 0;
          best_failure = std::move(attempt);
        }
        continue;
      }
      if (past_adverb) rel->past = true;
      attempt.tense = Tense::Present;
      im.resolve(*rel, attempt);
      // Tree of this sentence: chunks before the clause as a frame, then the clause.
      std::string frame, clause;
      const Chunk* clause_first = rel->clause_begin < clause_chunks.size() ? clause_chunks[rel->clause_begin] : nullptr;
      bool in_clause = false;
      for (const Chunk* c : sentence_all[s]) {
        if (c == clause_first) in_clause = true;
        std::string& dst = in_clause ? clause : frame;
        if (!dst.empty()) dst += ' ';
        dst += render_chunk(*c, out.tokens);
      }
      attempt.tree = "(ROOT " + (frame.empty() ? "" : "(VP " + frame + " ") + "(" + rel->clause_label + " " + clause +
                     ")" + (frame.empty() ? "" : ")") + ")";
      if (attempt.valid) return attempt;
      const int rank = attempt.verdict == Verdict::SeveralLocations || attempt.verdict == Verdict::WholeBuilding ? 3
                       : attempt.verdict == Verdict::NotInformation                                              ? 1
                                                                                                                 : 2;
      if (rank > best_rank) {
        best_rank = rank;
        best_failure = std::move(attempt);
      }
    }
    if (best_failure) {
      if (best_failure->tree.empty()) {
        std::string all;
        for (const Chunk& c : chunks) all += (all.empty() ? "" : " ") + render_chunk(c, out.tokens);
        best_failure->tree = "(ROOT (FRAG " + all + "))";
      }
      return std::move(*best_failure);
    }
    fail(out, Verdict::NotInformation, "not an information-checking question: only greetings or fillers");
    out.tree = "(ROOT)";
    return out;
  } catch (const std::exception& e) {
    ParseResult err;
    fail(err, Verdict::NotInformation, std::string("could not parse: ") + e.what());
    return err;
  } catch (...) {
    ParseResult err;
    fail(err, Verdict::NotInformation, "could not parse");
    return err;
  }
}

std::string_view to_string(Tense tense) noexcept {
  return tense == Tense::Past ? "past" : "present";
}

std::string_view to_string(Verdict v) noexcept {
  switch (v) {
    case Verdict::Valid:
      return "valid";
    case Verdict::Empty:
      return "empty";
    case Verdict::TooLong:
      return "too-long";
    case Verdict::NotInformation:
      return "not-information";
    case Verdict::UnknownLocation:
      return "unknown-location";
    case Verdict::UnknownTarget:
      return "unknown-target";
    case Verdict::UnresolvedPronoun:
      return "unresolved-pronoun";
    case Verdict::NoOffice:
      return "no-office";
    case Verdict::WholeBuilding:
      return "whole-building";
    case Verdict::SeveralLocations:
      return "several-locations";
    case Verdict::NoKnowledge:
      return "no-knowledge";
  }
  return "unknown";
}

}  // namespace qaview::language
