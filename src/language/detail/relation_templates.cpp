// The relation templates T_i (see relation_templates.hpp).
#include "language/detail/relation_templates.hpp"

#include <algorithm>

namespace qaview::language::detail {

namespace {

/// "the door", "the windows": a noun phrase made only of parts of a place.
bool only_parts(const NounPhrase& np) {
  return np.kind == NounPhrase::Kind::Content && np.possessor.empty() && !np.head.empty() &&
         std::all_of(np.head.begin(), np.head.end(), [](const std::string& w) { return in_table(kStructureWords, w); });
}

/// Skips adverbial particles at the end of a clause ("there", "here", "right now").
std::size_t trim_end(const std::vector<const Chunk*>& c, std::size_t b) {
  std::size_t e = c.size();
  while (e > b && (c[e - 1]->type == ChunkType::Particle && c[e - 1]->word != "in")) --e;
  return e;
}

std::optional<Relation> match_imperative(const std::vector<const Chunk*>& c, std::size_t b, const std::string& verb) {
  // VERB [in/into/at/on] NP [for NP] [LocPP]*  |  VERB for NP [LocPP]*
  Relation r;
  r.name = "imperative";
  r.clause_label = "VP";
  r.clause_begin = b;
  const NounPhrase* object = nullptr;
  const NounPhrase* sought = nullptr;
  for (std::size_t i = b; i < c.size(); ++i) {
    const Chunk* k = c[i];
    if (k->type == ChunkType::NP && !object && k->np.kind != NounPhrase::Kind::Pron)
      object = &k->np;
    else if (k->type == ChunkType::Conj && object && !sought && r.loc_pps.empty() && i + 1 < c.size() &&
             c[i + 1]->type == ChunkType::NP && c[i + 1]->np.kind == NounPhrase::Kind::Content) {
      r.location_alternatives.push_back(&c[i + 1]->np);
      ++i;
    } else if (k->type == ChunkType::NP && k->np.kind == NounPhrase::Kind::Pron)
      continue;  // "tell me", "for me"
    else if (k->type == ChunkType::Prep && k->word == "for" && i + 1 < c.size() && c[i + 1]->type == ChunkType::NP) {
      if (c[i + 1]->np.kind != NounPhrase::Kind::Pron) sought = &c[i + 1]->np;
      ++i;
    } else if (k->type == ChunkType::LocPP)
      r.loc_pps.push_back(k);
    else if (k->type == ChunkType::Particle || k->type == ChunkType::Adverb || k->type == ChunkType::Being)
      continue;
    else if (k->type == ChunkType::Prep && (k->word == "at" || k->word == "to"))
      continue;
    else if (k->type == ChunkType::State && object)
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

std::optional<Relation> match_clause(const std::vector<const Chunk*>& c, std::size_t b, bool anywhere) {
  const std::size_t e = trim_end(c, b);
  if (b >= e) return std::nullopt;
  auto type = [&](std::size_t i) { return i < e ? c[i]->type : ChunkType::Other; };
  // Locative PPs from i to the end (optionally after participles "sitting", "working").
  // A modifier "for me", "from Mike", "by anyone" between the phrases.
  auto modifier = [&](std::size_t i) {
    return type(i) == ChunkType::Prep && (c[i]->word == "for" || c[i]->word == "from" || c[i]->word == "by") &&
           type(i + 1) == ChunkType::NP;
  };
  auto pps_to_end = [&](std::size_t i, Relation& r) {
    while (i < e &&
           (type(i) == ChunkType::Verb || type(i) == ChunkType::Being || type(i) == ChunkType::Particle || modifier(i)))
      i += modifier(i) ? 2 : 1;
    if (i >= e || type(i) != ChunkType::LocPP) return false;
    for (; i < e; ++i) {
      if (type(i) == ChunkType::LocPP)
        r.loc_pps.push_back(c[i]);
      else if (modifier(i))
        ++i;
      else if (type(i) != ChunkType::Particle && type(i) != ChunkType::Adverb)
        return false;
    }
    return true;
  };
  auto rest_is_particles = [&](std::size_t i) {
    for (; i < e; ++i) {
      if (modifier(i))
        ++i;
      else if (type(i) != ChunkType::Particle && type(i) != ChunkType::Adverb && type(i) != ChunkType::Being)
        return false;
    }
    return true;
  };
  Relation r;
  r.clause_begin = b;
  const ChunkType t0 = type(b);
  // A fronted PP: "in the kitchen, is there food?" — move it to the end.
  if (t0 == ChunkType::LocPP && e - b > 2 && type(b + 1) != ChunkType::LocPP) {  // (rotates once: no recursion loop)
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
  if (t0 == ChunkType::Be || t0 == ChunkType::Have || t0 == ChunkType::Do) {
    r.past = c[b]->past;
    std::size_t i = b + 1;
    if (t0 == ChunkType::Have && type(i) == ChunkType::NP && type(i + 1) == ChunkType::Being) {  // has anyone been in L
      r.past = true;
      r.name = "presence";
      r.target = &c[i]->np;
      if (pps_to_end(i + 2, r)) return r;
      return std::nullopt;
    }
    if (t0 == ChunkType::Have && type(i) == ChunkType::There && type(i + 1) == ChunkType::Being &&
        type(i + 2) == ChunkType::NP) {
      r.past = true;
      r.name = "existential";
      r.target = &c[i + 2]->np;
      if (pps_to_end(i + 3, r)) return r;
      return std::nullopt;
    }
    if (t0 == ChunkType::Do && type(i) == ChunkType::NP && type(i + 1) == ChunkType::Have &&
        type(i + 2) == ChunkType::NP) {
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
    if (t0 == ChunkType::Do && type(i) == ChunkType::NP && c[i]->np.kind == NounPhrase::Kind::Pron &&
        (type(i + 1) == ChunkType::FrameVerb) && type(i + 2) == ChunkType::NP) {
      // "do you see anyone in the lab"
      r.name = "presence";
      r.target = &c[i + 2]->np;
      if (pps_to_end(i + 3, r)) return r;
      return std::nullopt;
    }
    // A participle that is also a state name ("used") acts as the verb after has / did + subject.
    const bool verb_next =
        type(i + 1) == ChunkType::Verb ||
        (type(i + 1) == ChunkType::State && c[i + 1]->state.size() == 1 && c[i + 1]->state[0].ends_with("ed"));
    if ((t0 == ChunkType::Do || t0 == ChunkType::Have) && type(i) == ChunkType::NP && verb_next) {
      // "did someone leave medication in the drug room", "has anyone dropped off a parcel at L"
      std::size_t j = i + 2;
      if (type(j) == ChunkType::Particle) ++j;
      if (type(j) == ChunkType::NP && c[j]->np.kind != NounPhrase::Kind::Pron) {
        r.name = "object-placed";
        r.target = &c[j]->np;
        if (pps_to_end(j + 1, r)) return r;
        r.loc_pps.clear();
        if (rest_is_particles(j + 1) && c[j]->np.kind == NounPhrase::Kind::Content) {
          r.name = "presence";                       // "has anyone used the phone booth", "did someone enter the lab"
          if (t0 == ChunkType::Have) r.past = true;  // an activity before now: retrospective
          r.target = &c[i]->np;
          r.location_np = &c[j]->np;
          return r;
        }
      }
    }
    if (t0 == ChunkType::Do && type(i) == ChunkType::NP &&
        (type(i + 1) == ChunkType::Verb || type(i + 1) == ChunkType::FrameVerb)) {
      // "did anyone come into the lab", "does anyone sit in room 101"
      r.name = "presence";
      r.target = &c[i]->np;
      if (pps_to_end(i + 2, r)) return r;
      return std::nullopt;
    }
    if (t0 == ChunkType::Have && type(i) == ChunkType::NP &&
        type(i + 1) == ChunkType::Verb) {  // "has the mail arrived in L"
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
    if (t0 != ChunkType::Be) return std::nullopt;
    if (type(i) == ChunkType::Neg) ++i;
    if (type(i) == ChunkType::There) {  // is there X in L
      r.name = "existential";
      if (type(i + 1) != ChunkType::NP) return std::nullopt;
      r.target = &c[i + 1]->np;
      if (pps_to_end(i + 2, r)) return r;
      if (rest_is_particles(i + 2)) {
        r.whole_building = anywhere;
        return r;  // no location: reported by the grounding
      }
      return std::nullopt;
    }
    if (type(i) == ChunkType::State && type(i + 1) == ChunkType::LocPP) {  // are the lights on in the lab
      r.name = "state";
      r.state = c[i];
      if (pps_to_end(i + 1, r)) return r;
      return std::nullopt;
    }
    if (type(i) != ChunkType::NP) return std::nullopt;
    const Chunk* subject = c[i];
    // "is Kwame or Ben in room 202": a coordinated subject; the first names the target kind.
    while (type(i + 1) == ChunkType::Conj && type(i + 2) == ChunkType::NP) i += 2;
    if (subject->np.kind == NounPhrase::Kind::Pron && subject->np.pron != "he" && subject->np.pron != "she" &&
        subject->np.pron != "they")
      return std::nullopt;  // "is it raining", "are you ok"
    std::size_t j = i + 1;
    if (type(j) == ChunkType::Being) ++j;
    if (only_parts(subject->np) && type(j) == ChunkType::LocPP && type(j + 1) == ChunkType::State) {
      // "are the blinds in the conference room closed": the state of a part of L
      r.name = "state";
      r.state = c[j + 1];
      r.part = subject->np.head;
      r.loc_pps.push_back(c[j]);
      if (rest_is_particles(j + 2)) return r;
      return std::nullopt;
    }
    if (type(j) == ChunkType::State) {  // is L occupied
      r.name = "state";
      r.state = c[j];
      r.location_np = &subject->np;
      std::size_t k = j + 1;
      while (type(k) == ChunkType::LocPP && c[k]->word == "by") ++k;  // "occupied by anyone": the agent
      if (rest_is_particles(k)) return r;
      if (pps_to_end(j + 1, r)) {  // "is anyone busy in the lab" → the PP is the location
        r.location_np = nullptr;
        if (only_parts(subject->np)) {  // "is the door open in the lab": the state of a part of L
          r.part = subject->np.head;
          return r;
        }
        r.target = &subject->np;
        r.state = nullptr;
        r.name = "presence";
        return r;
      }
      return std::nullopt;
    }
    r.target = &subject->np;
    if (type(j) == ChunkType::Verb && c[j]->word.ends_with("ing") && type(j + 1) == ChunkType::NP &&
        rest_is_particles(j + 2) && c[j + 1]->np.kind == NounPhrase::Kind::Content) {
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
  if (t0 == ChunkType::There && type(b + 1) == ChunkType::Be) {  // (whether) there is X in L
    r.past = c[b + 1]->past;
    std::size_t i = b + 2;
    if (type(i) == ChunkType::Neg) ++i;
    if (type(i) == ChunkType::Being) {
      r.past = true;
      ++i;
    }
    if (type(i) != ChunkType::NP) return std::nullopt;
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
  if (t0 == ChunkType::State && type(b + 1) == ChunkType::Be) {  // (whether) the lights are on in L
    r.past = c[b + 1]->past;
    r.name = "state";
    r.clause_label = "S";
    r.state = c[b];
    if (pps_to_end(b + 2, r)) return r;
    return std::nullopt;
  }
  if (t0 == ChunkType::Wh) {
    const std::string& w = c[b]->word;
    r.clause_label = "SBARQ";
    if (w == "where") {
      r.name = "where";
      r.whole_building = true;
      for (std::size_t i = b + 1; i < e; ++i)
        if (type(i) == ChunkType::NP && c[i]->np.kind != NounPhrase::Kind::Pron) {
          r.target = &c[i]->np;
          return r;
        }
      return std::nullopt;
    }
    if ((w == "who" || w == "what") && (type(b + 1) == ChunkType::Be || type(b + 1) == ChunkType::Have)) {
      r.past = c[b + 1]->past;
      std::size_t i = b + 2;
      if (type(i) == ChunkType::Being) {
        r.past = true;
        ++i;
      }
      if (pps_to_end(i, r)) {
        r.name = w == "who" ? "who" : "what";
        return r;
      }
      return std::nullopt;
    }
    if (w == "how" && type(b + 1) == ChunkType::NP) {  // how many people are (there) in L
      std::size_t i = b + 2;
      if (type(i) != ChunkType::Be) return std::nullopt;
      r.past = c[i]->past;
      ++i;
      if (type(i) == ChunkType::There) ++i;
      r.target = &c[b + 1]->np;
      r.name = "count";
      if (pps_to_end(i, r)) return r;
    }
    return std::nullopt;
  }
  if (t0 == ChunkType::NP) {  // declarative (embedded) or fragment
    const Chunk* subject = c[b];
    if (subject->np.kind == NounPhrase::Kind::Pron && subject->np.pron != "he" && subject->np.pron != "she" &&
        subject->np.pron != "they")
      return std::nullopt;
    std::size_t j = b + 1;
    r.clause_label = "S";
    if (type(j) == ChunkType::Be) {
      r.past = c[j]->past;
      ++j;
      if (type(j) == ChunkType::Neg) ++j;
    } else if (type(j) == ChunkType::Have && type(j + 1) == ChunkType::Being) {
      r.past = true;
      j += 2;
    } else {
      r.clause_label = "FRAG";
    }
    if (type(j) == ChunkType::Being) ++j;
    if (type(j) == ChunkType::State) {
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
  if (t0 == ChunkType::Particle && c[b]->word == "out") return match_clause(c, b + 1, anywhere);
  return std::nullopt;
}

}  // namespace

std::optional<Relation> match_relation(const std::vector<const Chunk*>& c, bool anywhere) {
  if (c.empty()) return std::nullopt;
  // Frame: everything before "if/whether/that" is a polite or imperative frame made of modals,
  // pronouns and verbs of checking ("could you please check whether …", "I wonder if …").
  auto frame_like = [](const Chunk* k) {
    return k->type == ChunkType::Modal || (k->type == ChunkType::NP && k->np.kind == NounPhrase::Kind::Pron) ||
           k->type == ChunkType::FrameVerb || k->type == ChunkType::Do || k->type == ChunkType::Be ||
           k->type == ChunkType::Have || k->type == ChunkType::Particle || k->type == ChunkType::Conj ||
           k->type == ChunkType::Prep || k->type == ChunkType::Verb || k->type == ChunkType::Being;
  };
  for (std::size_t k = 0; k < c.size() && k < 12; ++k) {
    if (c[k]->type == ChunkType::Comp || (c[k]->type == ChunkType::Wh && k > 0)) {
      bool frame = true;
      bool verb = k == 0;
      for (std::size_t j = 0; j < k && frame; ++j) {
        frame = frame_like(c[j]);
        verb = verb || c[j]->type == ChunkType::FrameVerb;
      }
      if (frame && verb) {
        const std::size_t start = c[k]->type == ChunkType::Comp ? k + 1 : k;
        auto m = match_clause(c, start, anywhere);
        if (!m && c[k]->type == ChunkType::Comp) return std::nullopt;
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
  if (c[i]->type == ChunkType::Modal && i + 1 < c.size() && c[i + 1]->type == ChunkType::NP &&
      c[i + 1]->np.kind == NounPhrase::Kind::Pron && (c[i + 1]->np.pron == "you" || c[i + 1]->np.pron == "u")) {
    i += 2;
    modal = true;
  }
  // "have a look", "take a look": the determiner was dropped, "look" is the verb.
  if (i + 1 < c.size() && (c[i]->type == ChunkType::Have || (c[i]->type == ChunkType::Verb && c[i]->word == "take")) &&
      c[i + 1]->type == ChunkType::FrameVerb)
    ++i;
  std::string verb;
  std::size_t v = i;
  while (v < c.size() && (c[v]->type == ChunkType::FrameVerb || c[v]->type == ChunkType::Conj ||
                          (c[v]->type == ChunkType::Prep && c[v]->word == "to") ||
                          (c[v]->type == ChunkType::NP && c[v]->np.kind == NounPhrase::Kind::Pron && !verb.empty()) ||
                          (c[v]->type == ChunkType::Particle && !verb.empty()))) {
    if (c[v]->type == ChunkType::FrameVerb) verb = c[v]->word;
    ++v;
  }
  if (!verb.empty() && verb != "go" && verb != "tell" && verb != "know" && verb != "let" && verb != "want" &&
      verb != "need" && verb != "ask" && verb != "say" && verb != "make" && verb != "try" && verb != "wonder" &&
      verb != "mind") {
    // Back up to the last verb so particles and prepositions after it stay with the object.
    std::size_t b = i;
    for (std::size_t k = i; k < v; ++k)
      if (c[k]->type == ChunkType::FrameVerb) b = k + 1;
    if (auto m = match_imperative(c, b, verb)) return m;
  }
  if (modal || !verb.empty()) {
    // "can you tell me is there …" / "tell me who is in the lab"
    if (auto m = match_clause(c, v, anywhere)) return m;
    return std::nullopt;
  }
  return match_clause(c, 0, anywhere);
}

std::string not_a_check(const std::vector<const Chunk*>& c, const std::vector<Token>& tokens) {
  if (c.empty()) return {};
  std::vector<std::string> words;  // the keys of the sentence's tokens, in order
  for (const Chunk* k : c)
    for (std::size_t t = k->begin; t < k->end; ++t)
      if (tokens[t].kind == TokenKind::Word) words.push_back(tokens[t].key);
  const auto has = [&](std::string_view w) { return std::find(words.begin(), words.end(), w) != words.end(); };
  const auto pronoun = [&](std::size_t i, std::initializer_list<std::string_view> which) {
    return i < c.size() && c[i]->type == ChunkType::NP && c[i]->np.kind == NounPhrase::Kind::Pron &&
           std::find(which.begin(), which.end(), c[i]->np.pron) != which.end();
  };
  const std::string why = "not an information-checking question: ";
  // Hypotheticals: "what if …", "suppose …", "if …, would …", "would … if …".
  if (in_table(kHypotheticalStarts, c[0]->word) ||
      (c[0]->type == ChunkType::Wh && c[0]->word == "what" && c.size() > 1 && c[1]->word == "if"))
    return why + "a hypothetical is not something a camera can check";
  bool modal = false, conditional = false;
  for (std::size_t i = 0; i < c.size(); ++i) {
    if (c[i]->type == ChunkType::Modal && c[i]->word != "can" && c[i]->word != "can't") modal = true;
    if (c[i]->type != ChunkType::Comp || c[i]->word != "if") continue;
    std::size_t before = i;  // the chunk before "if", over "me" / "us" ("tell me if …")
    while (before > 0 && pronoun(before - 1, {"me", "us"})) --before;
    if (before == 0 || c[before - 1]->type != ChunkType::FrameVerb) conditional = true;
  }
  if (conditional && modal) return why + "a hypothetical ('if …, would …') is not something a camera can check";
  // Advice: "should I …", "shall we …", "what do you recommend", "is it a good idea to …".
  for (std::size_t i = 0; i + 1 < c.size(); ++i)
    if (c[i]->type == ChunkType::Modal && (c[i]->word == "should" || c[i]->word == "shall") &&
        pronoun(i + 1, {"i", "we"}))
      return why + "it asks for advice, not for something a camera can check";
  for (std::size_t i = 0; i < words.size(); ++i)
    if (in_table(kAdviceWords, words[i]) ||
        (words[i] == "idea" && i > 0 &&
         (words[i - 1] == "good" || words[i - 1] == "better" || words[i - 1] == "best" || words[i - 1] == "bad")))
      return why + "it asks for advice, not for something a camera can check";
  // Opinions: "do you think …", "what do you think of …", "do you like …", "in your opinion".
  for (std::size_t i = 0; i + 2 < c.size(); ++i)
    if (c[i]->type == ChunkType::Do && pronoun(i + 1, {"you", "u"}) &&
        (c[i + 2]->word == "think" || c[i + 2]->word == "like" || c[i + 2]->word == "feel" ||
         c[i + 2]->word == "believe" || c[i + 2]->word == "reckon"))
      return why + "it asks for an opinion, not for something a camera can check";
  if (has("opinion") || has("opinions")) return why + "it asks for an opinion, not for something a camera can check";
  return {};
}

}  // namespace qaview::language::detail
