// Tagging and chunking (see chunker.hpp).
#include "language/detail/chunker.hpp"

#include <algorithm>

#include "qaview/language/similarity.hpp"

namespace qaview::language::detail {

namespace {

bool all_digits(const std::string& s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](unsigned char c) { return c >= '0' && c <= '9'; });
}

bool alphabetic_ascii(const std::string& s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](unsigned char c) { return (c >= 'a' && c <= 'z'); });
}

}  // namespace

Tags tag_tokens(std::vector<Token>& tokens, const ParserTables& tables) {
  Tags tags;
  std::vector<WordClass>& classes = tags.word_class;
  std::vector<bool>& past = tags.past;
  classes.assign(tokens.size(), WordClass::Unknown);
  past.assign(tokens.size(), false);
  for (std::size_t i = 0; i < tokens.size(); ++i) {
    Token& t = tokens[i];
    if (t.kind != TokenKind::Word) continue;
    if (all_digits(t.key)) {
      classes[i] = WordClass::Number;
      continue;
    }
    auto it = tables.lexicon.find(t.key);
    // (Words of quality, place and parts are English words, not typos: "cold" is not "could".)
    if (it == tables.lexicon.end() && !tables.kb_vocabulary.contains(t.key) && alphabetic_ascii(t.key) &&
        t.key.size() >= 2 && !in_table(kQualityWords, t.key) && !in_table(kPlaceWords, t.key) &&
        !in_table(kStructureWords, t.key)) {
      // A misspelt closed-class word: an adjacent swap ("teh") or one missing letter ("ther").
      std::string fix;
      for (std::string_view cand : kCorrectable) {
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
        it = tables.lexicon.find(t.key);
      }
    }
    if (it != tables.lexicon.end()) {
      classes[i] = it->second.first;
      past[i] = it->second.second;
    } else if (in_table(kTitles, t.key) && i + 1 < tokens.size() &&
               (tokens[i + 1].text == "." || tables.person_tokens.contains(tokens[i + 1].key))) {
      classes[i] = WordClass::Det;  // "Dr." / "Professor" before a name: like a determiner
      if (i + 1 < tokens.size() && tokens[i + 1].text == ".") tokens[i + 1].kind = TokenKind::Symbol;
    }
  }
  // Context: KB words used as nouns ("the robot lab", "print room"), "'s", "her", "there", "that".
  auto content_at = [&](std::size_t j) {
    return j < tokens.size() && tokens[j].kind == TokenKind::Word &&
           (classes[j] == WordClass::Unknown || classes[j] == WordClass::Number);
  };
  for (std::size_t i = 0; i < tokens.size(); ++i) {
    if (tokens[i].kind != TokenKind::Word) continue;
    const WordClass c = classes[i];
    const bool soft = c == WordClass::Intj || c == WordClass::Verb || c == WordClass::FrameVerb ||
                      c == WordClass::Particle || (c == WordClass::Adverb && tokens[i].key != "please");
    if (soft && tables.kb_vocabulary.contains(tokens[i].key)) {
      const bool after_det =
          i > 0 && (classes[i - 1] == WordClass::Det || classes[i - 1] == WordClass::PossPron || content_at(i - 1));
      const bool before_content = content_at(i + 1) || (i + 1 < tokens.size() && classes[i + 1] == WordClass::Number);
      if (after_det || before_content) classes[i] = WordClass::Unknown;
    }
  }
  for (std::size_t i = 0; i < tokens.size(); ++i) {
    if (tokens[i].kind != TokenKind::Word) continue;
    if (tokens[i].key == "her" && !(content_at(i + 1))) classes[i] = WordClass::Pron;
    if (tokens[i].key == "that" && i > 0 && classes[i - 1] == WordClass::FrameVerb) classes[i] = WordClass::Comp;
  }
  return tags;
}

std::size_t match_state_phrase(const std::vector<Token>& tokens, std::size_t i, const ParserTables& tables) {
  std::size_t best = 0;
  for (const auto& phrase : tables.state_phrases) {
    if (phrase.size() <= best || i + phrase.size() > tokens.size()) continue;
    bool ok = true;
    for (std::size_t k = 0; k < phrase.size() && ok; ++k) {
      const Token& t = tokens[i + k];
      if (t.kind != TokenKind::Word) {
        ok = false;
      } else if (t.key != phrase[k]) {
        // A misspelt state word ("ocupied"): long, same first letter, not a known other word.
        ok = phrase[k].size() >= 5 && t.key.size() >= 4 && t.key[0] == phrase[k][0] &&
             !tables.lexicon.contains(t.key) && !in_table(kTimeWords, t.key) && !tables.kb_vocabulary.contains(t.key) &&
             token_similarity(t.key, phrase[k]) >= 0.8;
      }
    }
    if (ok) best = phrase.size();
  }
  return best;
}

// ---------------------------------------------------------------------------------------------
// Chunking

std::vector<Chunk> chunk_tokens(const std::vector<Token>& tokens, const Tags& tags, const ParserTables& tables) {
  const std::vector<WordClass>& classes = tags.word_class;
  const std::vector<bool>& past = tags.past;
  std::vector<Chunk> out;
  const std::size_t n = tokens.size();
  auto is_word = [&](std::size_t j) { return j < n && tokens[j].kind == TokenKind::Word; };
  auto is_content = [&](std::size_t j) {
    return is_word(j) &&
           (classes[j] == WordClass::Unknown || classes[j] == WordClass::Number ||
            classes[j] == WordClass::PersonPron || classes[j] == WordClass::ThingPron) &&
           tokens[j].key != "'s";
  };
  auto np_start = [&](std::size_t j) {
    return is_word(j) && (is_content(j) || classes[j] == WordClass::Det || classes[j] == WordClass::PossPron ||
                          classes[j] == WordClass::Pron);
  };

  // Parses an NP at j; returns the end index (j when none). `in_pp` allows "at mike's".
  auto parse_np = [&](std::size_t j, bool in_pp, NounPhrase& np, auto& self) -> std::size_t {
    const std::size_t start = j;
    if (is_word(j) && classes[j] == WordClass::Pron) {
      np.kind = NounPhrase::Kind::Pron;
      np.pron = tokens[j].key;
      return j + 1;
    }
    while (is_word(j) && (classes[j] == WordClass::Det || classes[j] == WordClass::PossPron)) {
      if (classes[j] == WordClass::PossPron)
        np.poss_pronoun = tokens[j].key;
      else
        np.determiner = true;
      ++j;
    }
    std::size_t content = 0;
    while (is_content(j) || (is_word(j) && tokens[j].key == "'s" && content > 0)) {
      // A state phrase ends the NP when used predicatively ("the kitchen busy", "the lights on"),
      // not attributively ("any free seats").
      if (const std::size_t len = match_state_phrase(tokens, j, tables); len > 0 && !is_content(j + len)) break;
      if (tokens[j].key == "'s") {
        // Possessive when a noun follows, or at the end of a PP ("at mike's"); else the verb "is".
        if (is_content(j + 1) && match_state_phrase(tokens, j + 1, tables) == 0) {
          np.possessor.insert(np.possessor.end(), np.head.begin(), np.head.end());
          np.head.clear();
          ++j;
          continue;
        }
        // "the lab's door closed": a part of the place, then its state (a state name of D).
        if (is_word(j + 1) && in_table(kStructureWords, tokens[j + 1].key) &&
            match_state_phrase(tokens, j + 1, tables) > 0) {
          np.part = {tokens[j + 1].key};
          ++j;
          break;
        }
        if (in_pp &&
            !(is_word(j + 1) && (classes[j + 1] == WordClass::LocPrep || classes[j + 1] == WordClass::Particle))) {
          np.possessor.insert(np.possessor.end(), np.head.begin(), np.head.end());
          np.head.clear();
          np.possessive_only = true;
          ++j;
        }
        break;
      }
      if (classes[j] == WordClass::PersonPron)
        np.kind = NounPhrase::Kind::PersonPron;
      else if (classes[j] == WordClass::ThingPron)
        np.kind = NounPhrase::Kind::ThingPron;
      else
        np.kind = NounPhrase::Kind::Content;
      np.head.push_back(tokens[j].key);
      ++content;
      ++j;
    }
    // "the lab door", "Mike's door", "the conference room's window", "my door": the last word is
    // a part of the place the others name (a possessive alone: the owner's office).
    if (np.part.empty() && !np.head.empty() && in_table(kStructureWords, np.head.back()) &&
        (np.head.size() > 1 || !np.possessor.empty() || !np.poss_pronoun.empty())) {  // also "his door"
      np.part = {np.head.back()};
      np.head.pop_back();
      if (np.head.empty()) std::swap(np.head, np.possessor);
    }
    // "something to eat": an infinitival modifier of an indefinite pronoun.
    if (content == 1 && np.kind != NounPhrase::Kind::Content && is_word(j) && tokens[j].key == "to" && is_word(j + 1) &&
        (classes[j + 1] == WordClass::Verb || classes[j + 1] == WordClass::Unknown)) {
      np.head.push_back(tokens[j].key);
      np.head.push_back(tokens[j + 1].key);
      np.kind = NounPhrase::Kind::Content;
      j += 2;
    }
    // "my door open" (a state name of D that begins with a part: "door open"): the owner's part;
    // the state phrase stays for the next chunk.
    if (content == 0 && !np.poss_pronoun.empty() && is_word(j) && in_table(kStructureWords, tokens[j].key) &&
        match_state_phrase(tokens, j, tables) > 0) {
      np.part = {tokens[j].key};
      return j;
    }
    if (content == 0 && !np.possessive_only) {
      // "his" alone etc.: not an NP.
      return start;
    }
    // "the door to the lab", "the window of the mail room": a part of the place that follows.
    const bool only_parts = !np.head.empty() && std::all_of(np.head.begin(), np.head.end(), [](const std::string& w) {
      return in_table(kStructureWords, w);
    });
    if (only_parts && np.part.empty() && np.possessor.empty() && is_word(j) &&
        (tokens[j].key == "to" || tokens[j].key == "of" || tokens[j].key == "into" || tokens[j].key == "for") &&
        np_start(j + 1)) {
      NounPhrase place;
      const std::size_t e = self(j + 1, in_pp, place, self);
      if (e > j + 1 && place.kind == NounPhrase::Kind::Content && place.part.empty()) {
        place.part = std::move(np.head);
        place.determiner = place.determiner || np.determiner;
        if (place.poss_pronoun.empty()) place.poss_pronoun = np.poss_pronoun;
        np = std::move(place);
        return e;
      }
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
    return !np.head.empty() && np.possessor.empty() && in_table(kTimeWords, np.head.back());
  };
  auto past_np = [&](std::size_t b, std::size_t e) {
    for (std::size_t k = b; k < e; ++k)
      if (past[k]) return true;
    return false;
  };

  // A phrase over a time word ("at the moment", "this morning") is an adverbial, not a place.
  auto push_phrase = [&](Chunk c) {
    if (is_time(c.np)) {
      c.type = ChunkType::Adverb;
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
      c.type = ChunkType::Punct;
      c.end = ++i;
      out.push_back(std::move(c));
      continue;
    }
    // State words ("occupied", "in use", "the lights on"), with a leading determiner.
    std::size_t det = 0;
    while (is_word(i + det) && classes[i + det] == WordClass::Det && det < 2) ++det;
    if (const std::size_t len = match_state_phrase(tokens, i + det, tables);
        len > 0 && (det == 0 || !is_content(i + det + len))) {
      c.type = ChunkType::State;
      for (std::size_t k = i + det; k < i + det + len; ++k) c.state.push_back(tokens[k].key);
      i += det + len;
      c.end = i;
      out.push_back(std::move(c));
      continue;
    }
    const WordClass k = classes[i];
    if (k == WordClass::Being && is_word(i + 1) && classes[i + 1] == WordClass::Verb &&
        tokens[i + 1].key.ends_with("ed")) {
      c.type = ChunkType::State;  // "being used", "being cleaned"
      c.state = {tokens[i].key, tokens[i + 1].key};
      i += 2;
      c.end = i;
      out.push_back(std::move(c));
      continue;
    }
    if (k == WordClass::LocPrep) {
      NounPhrase np;
      const std::size_t e = np_start(i + 1) ? parse_np(i + 1, true, np, parse_np) : i + 1;
      if (e > i + 1 && np.kind != NounPhrase::Kind::Pron) {
        c.type = ChunkType::LocPP;
        c.np = std::move(np);
        i = e;
        // Coordination: "in the lab or (in) his office".
        while (is_word(i) && classes[i] == WordClass::Conj) {
          std::size_t j = i + 1;
          if (is_word(j) && classes[j] == WordClass::LocPrep) ++j;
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
      c.type = ChunkType::Particle;  // "is mike in?"
      c.end = ++i;
      out.push_back(std::move(c));
      continue;
    }
    if (np_start(i) && (k != WordClass::Det || np_start(i + 1) || is_content(i + 1))) {
      NounPhrase np;
      const std::size_t e = parse_np(i, false, np, parse_np);
      if (e > i) {
        c.type = ChunkType::NP;
        c.np = std::move(np);
        i = e;
        c.end = i;
        push_phrase(std::move(c));
        continue;
      }
    }
    c.past = past[i];
    switch (k) {
      case WordClass::Be:
        c.type = ChunkType::Be;
        break;
      case WordClass::Do:
        c.type = ChunkType::Do;
        break;
      case WordClass::Have:
        c.type = ChunkType::Have;
        break;
      case WordClass::Modal:
        c.type = ChunkType::Modal;
        break;
      case WordClass::There: {
        const bool next_be = is_word(i + 1) && (classes[i + 1] == WordClass::Be || tokens[i + 1].key == "'s");
        // "is there", "has there been", "was there being …"
        const bool prev_aux = i > 0 && (classes[i - 1] == WordClass::Be || classes[i - 1] == WordClass::Being ||
                                        classes[i - 1] == WordClass::Have);
        c.type = (next_be || (prev_aux && (np_start(i + 1) || (is_word(i + 1) && classes[i + 1] == WordClass::Being))))
                     ? ChunkType::There
                     : ChunkType::Particle;
        break;
      }
      case WordClass::Wh:
        c.type = ChunkType::Wh;
        break;
      case WordClass::Prep:
        c.type = ChunkType::Prep;
        break;
      case WordClass::Comp:
        c.type = ChunkType::Comp;
        break;
      case WordClass::Conj:
        c.type = ChunkType::Conj;
        break;
      case WordClass::FrameVerb:
        c.type = ChunkType::FrameVerb;
        break;
      case WordClass::Verb:
        c.type = ChunkType::Verb;
        break;
      case WordClass::Particle:
        c.type = ChunkType::Particle;
        break;
      case WordClass::Adverb:
        c.type = ChunkType::Adverb;
        break;
      case WordClass::Intj:
        c.type = ChunkType::Intj;
        break;
      case WordClass::Neg:
        c.type = ChunkType::Neg;
        break;
      case WordClass::Being:
        c.type = ChunkType::Being;
        break;
      default:
        c.type = tokens[i].key == "'s" ? ChunkType::Be : ChunkType::Other;
        break;
    }
    c.end = ++i;
    out.push_back(std::move(c));
  }
  return out;
}

}  // namespace qaview::language::detail
