// Resolution of a matched relation in D (see resolver.hpp).
#include "language/detail/resolver.hpp"

#include <algorithm>
#include <set>
#include <vector>

#include "language/detail/location_grounding.hpp"
#include "language/detail/target_grounding.hpp"

namespace qaview::language::detail {

namespace {

/// A location that L may mean: index into ParserTables::locations, with d(L, A(l)) and how it
/// matched.
struct LocationCandidate {
  std::size_t index = 0;
  double similarity = 0.0;
  MatchedVia via = MatchedVia::Name;
};

using LocationGroup = std::vector<LocationCandidate>;  // the readings of one location phrase, best first

std::vector<std::string> np_tokens(const NounPhrase& np) {
  std::vector<std::string> out = np.possessor;
  out.insert(out.end(), np.head.begin(), np.head.end());
  out.insert(out.end(), np.part.begin(), np.part.end());  // as a target a part is the object itself
  return out;
}

std::string np_text(const NounPhrase& np) {
  std::string s = np.poss_pronoun.empty() ? "" : np.poss_pronoun + " ";
  if (np.kind == NounPhrase::Kind::Pron) return np.pron;
  s += join(np_tokens(np));
  return s;
}

/// The candidates within 0.05 of the best (several people one name may mean).
std::vector<Candidate> near_best(const std::vector<Candidate>& candidates) {
  std::vector<Candidate> top;
  for (const auto& c : candidates)
    if (c.similarity >= candidates.front().similarity - 0.05) top.push_back(c);
  return top;
}

/// The state of one resolution: the target readings, the people mentioned (antecedents of
/// his / her / their) and why a location phrase grounded to nothing.
class Resolution {
public:
  Resolution(const Relation& relation, const ResolveContext& context, ParseResult& out)
      : rel_(relation), context_(context), tables_(context.tables), out_(out) {}

  void run() {
    if (!resolve_target()) return;
    if (rel_.whole_building) {
      if (rel_.target && targets_.empty()) return;
      reject(out_, Verdict::WholeBuilding,
             "searching the whole building" + (rel_.target ? " for '" + np_text(*rel_.target) + "'" : std::string()) +
                 " is out of scope for a single viewpoint; name a location");
      return;
    }
    out_.part = join(part());
    std::vector<LocationGroup> groups;
    if (!location_groups(groups)) return;
    if (rel_.default_office && groups.empty() && !default_office(groups)) return;
    if (person_place_ && targets_.size() == 1 && targets_.front().symbol == "any") targets_.front().symbol = "person";
    // Drop empty groups (alternatives that ground to nothing).
    std::vector<LocationGroup> grounded;
    for (auto& g : groups)
      if (!g.empty()) grounded.push_back(std::move(g));
    if (grounded.empty()) {
      reject_no_location(groups.empty());
      return;
    }
    decide(grounded);
  }

private:
  /// G: the target phrase, the state, or the default (`person` for "who", else `any`). False
  /// when the question is rejected.
  bool resolve_target() {
    if (rel_.target && !ground_target(*rel_.target)) {
      // "Is the kitchen big?": a described thing, not a person whose office we could look into.
      if (rel_.default_office && rel_.target->determiner && out_.verdict == Verdict::UnknownTarget)
        reject(out_, Verdict::NotInformation,
               "not an information-checking question: '" + np_text(*rel_.target) +
                   "' is not a person, and no state of D is asked");
      return false;
    }
    if (rel_.state) {
      auto states = tables_.ground_targets(rel_.state->state, true);
      const std::vector<std::string> part = this->part();
      if (states.empty() && !part.empty()) {  // "are the lights in the lab on" → "lights on"
        std::vector<std::string> words = part;
        words.insert(words.end(), rel_.state->state.begin(), rel_.state->state.end());
        states = tables_.ground_targets(words, true);
      }
      if (states.empty()) {
        reject(out_, Verdict::UnknownTarget,
               "no state in the knowledge base matches '" + join(rel_.state->state) + "'");
        return false;
      }
      for (const auto& s : states) targets_.push_back({tables_.targets[s.index].symbol, s.similarity, s.via});
    }
    if (!rel_.target && !rel_.state)
      targets_.push_back({rel_.name == "who" ? "person" : "any", 1.0, MatchedVia::Implied});
    std::stable_sort(targets_.begin(), targets_.end(),
                     [](const TargetReading& a, const TargetReading& b) { return a.similarity > b.similarity; });
    // Persons mentioned elsewhere (possessors) also serve as antecedents.
    if (persons_.empty() && rel_.target && !rel_.target->possessor.empty())
      persons_ = tables_.ground_people(rel_.target->possessor);
    person_target_ = !persons_.empty() && !targets_.empty() && targets_.front().symbol == "person";
    return true;
  }

  /// The WordNet step, loaded on first use; nullptr when off.
  const WordNetTargets* wordnet() const { return context_.wordnet ? context_.wordnet->get() : nullptr; }

  /// Grounds a target noun phrase in the people and targets of D.
  bool ground_target(const NounPhrase& np) {
    if (np.kind == NounPhrase::Kind::PersonPron) {
      targets_.push_back({"person", 1.0, MatchedVia::Implied});
      return true;
    }
    if (np.kind == NounPhrase::Kind::ThingPron) {
      targets_.push_back({"any", 1.0, MatchedVia::Implied});
      return true;
    }
    if (np.kind == NounPhrase::Kind::Pron) {
      reject(out_, Verdict::UnresolvedPronoun, "'" + np.pron + "' refers to nobody named in the question");
      return false;
    }
    auto tokens = np_tokens(np);
    // "a free chair": the attributive state word does not name the object.
    std::vector<std::string> content;
    for (const auto& w : tokens)
      if (!tables_.state_words.contains(w)) content.push_back(w);
    if (!content.empty() && content.size() < tokens.size()) tokens = content;
    // "Is Mike nice?": a quality of the person (or thing) named, not a place to look at.
    if (rel_.default_office && tokens.size() > 1 && !tables_.person_tokens.contains(tokens.back()) &&
        is_quality_word(tokens.back(), tables_, wordnet())) {
      reject(out_, Verdict::NotInformation,
             "not an information-checking question: '" + tokens.back() + "' is a quality of '" +
                 join(std::vector<std::string>(tokens.begin(), tokens.end() - 1)) +
                 "', not something a camera can check");
      return false;
    }
    TargetGrounding g = ground_target_words(tokens, tables_, nullptr, context_.wordnet_similarity);
    if (g.targets.empty()) g = ground_target_words(tokens, tables_, wordnet(), context_.wordnet_similarity);
    persons_ = std::move(g.persons);
    targets_ = std::move(g.targets);
    out_.modifiers = std::move(g.modifiers);
    if (targets_.empty()) {
      std::string reason = "no person or target in the knowledge base matches '" + np_text(np) + "'";
      if (context_.wordnet && !wordnet()) reason += " (the WordNet step is " + context_.wordnet->status() + ")";
      reject(out_, Verdict::UnknownTarget, reason);
      return false;
    }
    return true;
  }

  std::vector<Candidate> top_persons() const { return near_best(persons_); }

  /// Appends the offices D assigns to `people`; false when none has one.
  bool offices_of(const std::vector<Candidate>& people, LocationGroup& locations) const {
    for (const auto& p : people) {
      if (!tables_.people[p.index].office) continue;
      const auto& symbol = *tables_.people[p.index].office;
      for (std::size_t l = 0; l < tables_.locations.size(); ++l)
        if (tables_.locations[l].symbol == symbol) locations.push_back({l, 1.0, MatchedVia::Reference});
    }
    return !locations.empty();
  }

  void note_no_office(std::size_t person) {
    no_office_ = true;
    no_office_person_ = tables_.people[person].name;
  }

  void note_unresolved(const std::string& word) {
    unresolved_ = true;
    unresolved_word_ = word;
  }

  /// "in the building", "on this floor": the whole building unless a location matched well.
  void note_building_words(const std::vector<std::string>& phrase, const LocationGroup& locations) {
    const bool has_building_word =
        std::any_of(phrase.begin(), phrase.end(), [](const std::string& w) { return in_table(kBuildingWords, w); });
    if (has_building_word && (locations.empty() || locations.front().similarity < 0.9)) building_ = true;
  }

  /// The readings of one location noun phrase, with co-reference (his office, Mike's office, the
  /// office of Mike, a person where a place was expected).
  LocationGroup ground_location(const NounPhrase& np) {
    LocationGroup locations;
    std::vector<std::string> head = np.head;
    if (np.possessive_only || (head.empty() && (!np.possessor.empty() || !np.part.empty()))) head = {"office"};
    const bool generic_head = !head.empty() && std::all_of(head.begin(), head.end(), [](const std::string& w) {
      return in_table(kOfficeHeads, w);
    });
    std::vector<std::vector<std::string>> phrases;
    bool through_person = false;  // the phrases name the place after a person ("Mike Chung mailbox")
    const bool third_person = np.poss_pronoun == "his" || np.poss_pronoun == "her" || np.poss_pronoun == "their";
    auto owner_phrase = [&](const std::vector<std::string>& owner) {
      std::vector<std::string> p = owner;
      if (generic_head)
        p.push_back("office");
      else
        p.insert(p.end(), head.begin(), head.end());
      return p;
    };
    // The people a possessive pronoun points at: the person named (his / her / their), the asker (my).
    std::vector<Candidate> owners;
    if (third_person) {
      if (persons_.empty()) {
        note_unresolved(np.poss_pronoun);
        return locations;
      }
      owners = top_persons();
    } else if (np.poss_pronoun == "my" && context_.asker && context_.asker->person) {
      owners = {{*context_.asker->person, 1.0, MatchedVia::Reference}};
    } else if (np.poss_pronoun == "my" && context_.asker && !context_.asker->problem.empty()) {
      unknown_asker_ = true;  // an asker was given, but D does not know them
      return locations;
    }
    if (!owners.empty()) {
      const auto& top = owners;
      if (generic_head && std::none_of(top.begin(), top.end(), [&](const Candidate& p) {
            return tables_.people[p.index].office.has_value();
          })) {
        note_no_office(top.front().index);  // "Is Anna in her office?" and D knows no office of hers
        return locations;
      }
      if (generic_head) {  // "his office": the office of the person meant, as D assigns it
        offices_of(top, locations);
        return locations;
      }
      for (const auto& p : top) phrases.push_back(owner_phrase(tables_.people[p.index].full.tokens));
      through_person = true;
      owner_ = tables_.people[top.front().index].name;
    } else if (!np.poss_pronoun.empty() && np.poss_pronoun != "its") {
      note_unresolved(np.poss_pronoun);  // my without an asker, your, our: nobody D knows
      return locations;
    } else if (!np.possessor.empty()) {
      const auto owners_named = tables_.ground_people(np.possessor);
      if (!owners_named.empty() && generic_head) {
        const std::vector<Candidate> top = near_best(owners_named);
        if (persons_.empty()) persons_ = top;  // antecedent for later pronouns and messages
        if (!offices_of(top, locations)) note_no_office(top.front().index);
        return locations;
      }
      phrases.push_back(owner_phrase(np.possessor));
      through_person = true;
      owner_ = owners_named.empty() ? join(np.possessor) : tables_.people[owners_named.front().index].name;
    } else if (generic_head && person_target_ && head.size() == 1 && head[0] != "room") {
      // "is Mike in the office?" → his office
      for (const auto& p : top_persons()) phrases.push_back(owner_phrase(tables_.people[p.index].full.tokens));
      phrases.push_back(head);
      through_person = true;
    } else {
      // A person where a place was expected ("check on Aisha") means their office.
      const auto as_person = tables_.ground_people(head);
      if (!as_person.empty()) {
        const auto direct = tables_.ground_locations(head);
        if (direct.empty() || direct.front().similarity < as_person.front().similarity) {
          persons_ = as_person;
          person_place_ = true;
          if (offices_of(top_persons(), locations)) return locations;
          note_no_office(as_person.front().index);
          return locations;
        }
      }
      // "Is the coffee in the kitchen good?": a quality of the place, said after it.
      if (head.size() > 1 && in_table(kQualityWords, head.back()) && !tables_.kb_vocabulary.contains(head.back())) {
        quality_word_ = head.back();
        return locations;
      }
      LocationGrounding g = ground_location_words(head, tables_);
      for (const auto& c : g.candidates) locations.push_back({c.index, c.similarity, c.via});
      note_building_words(head, locations);
      for (const auto& c : g.ambiguous) ambiguous_.push_back({c.index, c.similarity, c.via});
      out_.qualifiers.insert(out_.qualifiers.end(), g.qualifiers.begin(), g.qualifiers.end());
      return locations;
    }
    for (const auto& phrase : phrases) {
      for (const auto& candidate : tables_.ground_locations(phrase)) {
        // "my mailbox", "Mike's lab": a place named after its owner must be one that is a
        // mailbox or a lab, not the owner's office.
        if (through_person && !generic_head && !std::all_of(head.begin(), head.end(), [&](const std::string& w) {
              return names_contain(tables_.locations[candidate.index], w, tables_.min_location_similarity);
            }))
          continue;
        auto it = std::find_if(locations.begin(), locations.end(),
                               [&](const LocationCandidate& x) { return x.index == candidate.index; });
        const MatchedVia via = through_person ? MatchedVia::Reference : candidate.via;
        if (it == locations.end()) {
          locations.push_back({candidate.index, candidate.similarity, via});
        } else if (candidate.similarity > it->similarity) {
          it->similarity = candidate.similarity;
          it->via = via;
        }
      }
      note_building_words(phrase, locations);
    }
    std::stable_sort(locations.begin(), locations.end(), [](const LocationCandidate& a, const LocationCandidate& b) {
      return a.similarity > b.similarity;
    });
    if (through_person && !generic_head && locations.empty()) owned_place_ = join(head) + " of " + owner_;
    return locations;
  }

  /// Candidate location groups, one per coordinated alternative. False when rejected.
  bool location_groups(std::vector<LocationGroup>& groups) {
    if (rel_.location_np) {
      const NounPhrase& lnp = *rel_.location_np;
      // "is Mike busy?", "check on Mike": a person where a place was expected → their office.
      const auto as_person = lnp.kind == NounPhrase::Kind::Content && lnp.possessor.empty() && lnp.poss_pronoun.empty()
                                 ? tables_.ground_people(lnp.head)
                                 : std::vector<Candidate>{};
      if (lnp.kind == NounPhrase::Kind::Pron) {
        reject(out_, Verdict::UnresolvedPronoun, "'" + lnp.pron + "' refers to nobody named in the question");
        return false;
      }
      if (!as_person.empty()) {
        const auto direct = tables_.ground_locations(lnp.head);
        if (direct.empty() || direct.front().similarity < as_person.front().similarity) {
          persons_ = as_person;
          LocationGroup offices;
          if (!offices_of(top_persons(), offices)) {
            reject(out_, Verdict::NoOffice,
                   "the knowledge base has no office for " + tables_.people[persons_.front().index].name);
            return false;
          }
          if ((!rel_.state || rel_.name == "state") && lnp.part.empty()) {  // "Is Mike busy?" (not "Mike's door")
            targets_.clear();
            targets_.push_back({"person", as_person.front().similarity, as_person.front().via});
          }
          groups.push_back(offices);
        }
      }
      if (groups.empty()) {
        NounPhrase trimmed = lnp;
        if (rel_.state) {  // "is the lab door open" → location "lab"
          std::vector<std::string> head;
          for (const auto& w : trimmed.head)
            if (!tables_.state_words.contains(w) || tables_.location_vocabulary.contains(w)) head.push_back(w);
          if (!head.empty()) trimmed.head = head;
        }
        groups.push_back(ground_location(trimmed));
      }
      for (const NounPhrase* alt : rel_.location_alternatives) groups.push_back(ground_location(*alt));
    }
    // Several PPs: alternatives of a coordinated PP are separate locations; otherwise the
    // best-grounded PP wins (the others are modifiers such as "on the second floor").
    std::vector<LocationGroup> best_pp;
    std::vector<Qualifier> best_pp_qualifiers;  // only the chosen phrase's qualifiers are reported
    double best_pp_similarity = -1.0;
    for (const Chunk* pp : rel_.loc_pps) {
      const std::size_t mark = out_.qualifiers.size();
      std::vector<LocationGroup> readings;
      readings.push_back(ground_location(pp->np));
      for (const auto& alt : pp->alternatives) readings.push_back(ground_location(alt));
      std::vector<Qualifier> qualifiers(out_.qualifiers.begin() + static_cast<std::ptrdiff_t>(mark),
                                        out_.qualifiers.end());
      out_.qualifiers.resize(mark);
      // A coordinated phrase may itself be one name ("copy and print room"): prefer it when better.
      double similarity = 0.0;
      for (const auto& x : readings)
        if (!x.empty()) similarity = std::max(similarity, x.front().similarity);
      if (similarity > best_pp_similarity) {
        best_pp_similarity = similarity;
        best_pp = std::move(readings);
        best_pp_qualifiers = std::move(qualifiers);
      }
    }
    for (auto& g : best_pp) groups.push_back(std::move(g));
    out_.qualifiers.insert(out_.qualifiers.end(), best_pp_qualifiers.begin(), best_pp_qualifiers.end());
    return true;
  }

  /// Only a person is named: look in their office. False when rejected.
  bool default_office(std::vector<LocationGroup>& groups) {
    if (persons_.empty() || targets_.empty() || targets_.front().symbol != "person") {
      reject(out_, Verdict::NotInformation, "names no location and no person to look for");
      return false;
    }
    LocationGroup offices;
    if (!offices_of(top_persons(), offices)) {
      reject(out_, Verdict::NoOffice,
             "the knowledge base has no office for " + tables_.people[persons_.front().index].name +
                 "; searching the whole building is out of scope");
      return false;
    }
    groups.push_back(offices);
    targets_ = {{"person", persons_.front().similarity, persons_.front().via}};
    return true;
  }

  /// No location phrase grounded: the most specific reason.
  void reject_no_location(bool no_phrase) {
    if (unknown_asker_) {
      reject(out_, Verdict::UnknownAsker, context_.asker->problem + ", so 'my' cannot be resolved");
    } else if (!quality_word_.empty()) {
      reject(out_, Verdict::NotInformation,
             "not an information-checking question: '" + quality_word_ +
                 "' asks for an opinion of the place, not something a camera can check");
    } else if (!ambiguous_.empty()) {
      std::vector<ScoredDescriptor> all;
      for (const auto& c : ambiguous_) {
        auto ds = descriptors_of({c});
        if (!ds.empty() && std::none_of(all.begin(), all.end(),
                                        [&](const ScoredDescriptor& x) { return x.location == ds.front().location; }))
          all.push_back(ds.front());
      }
      normalise(all);
      out_.descriptors = std::move(all);
      std::string names, words;
      for (const auto& d : out_.descriptors) names += (names.empty() ? "" : ", ") + d.location;
      for (const auto& q : out_.qualifiers) words += (words.empty() ? "'" : ", '") + q.text + "'";
      reject(out_, Verdict::Ambiguous,
             "the question could mean several locations (" + names + "); the knowledge base does not say which is " +
                 words);
    } else if (no_office_) {
      reject(out_, Verdict::NoOffice, "the knowledge base has no office for " + no_office_person_);
    } else if (building_) {
      reject(out_, Verdict::WholeBuilding, "searching the whole building is out of scope for a single viewpoint");
    } else if (unresolved_) {
      reject(out_, Verdict::UnresolvedPronoun, "'" + unresolved_word_ + "' refers to nobody named in the question");
    } else if (!owned_place_.empty()) {
      reject(out_, Verdict::UnknownLocation, "the knowledge base has no " + owned_place_);
    } else if (no_phrase) {
      reject(out_, Verdict::UnknownLocation, "the question names no location");
    } else {
      reject(out_, Verdict::UnknownLocation, "no location in the knowledge base matches the question");
    }
  }

  /// The combined score d(L, A(l)) + d(G, B(t)) over the candidates of one group, best first.
  std::vector<ScoredDescriptor> descriptors_of(const LocationGroup& locations) const {
    std::vector<ScoredDescriptor> ds;
    for (const auto& l : locations)
      for (const auto& t : targets_) {
        ScoredDescriptor d;
        d.location = tables_.locations[l.index].symbol;
        d.target = t.symbol;
        d.similarity = l.similarity + t.similarity;
        d.location_via = l.via;
        d.target_via = t.via;
        ds.push_back(std::move(d));
      }
    std::sort(ds.begin(), ds.end(), [](const ScoredDescriptor& a, const ScoredDescriptor& b) {
      if (a.similarity != b.similarity) return a.similarity > b.similarity;
      if (a.location != b.location) return a.location < b.location;
      return a.target < b.target;
    });
    return ds;
  }

  /// Valid with the descriptors of the one location, or several locations.
  void decide(const std::vector<LocationGroup>& grounded) {
    std::vector<ScoredDescriptor> all;
    std::set<std::string> distinct;  // distinct best locations of the groups
    for (const auto& g : grounded) distinct.insert(tables_.locations[g.front().index].symbol);
    if (grounded.size() > 1 && distinct.size() > 1) {
      for (const auto& g : grounded) {
        auto ds = descriptors_of(g);
        if (!ds.empty() && std::none_of(all.begin(), all.end(),
                                        [&](const ScoredDescriptor& x) { return x.location == ds.front().location; }))
          all.push_back(ds.front());
      }
      normalise(all);
      out_.descriptors = std::move(all);
      std::string names;
      for (const auto& d : out_.descriptors) names += (names.empty() ? "" : ", ") + d.location;
      reject(out_, Verdict::SeveralLocations,
             "the question names several locations (" + names + "); ask about each separately");
      return;
    }
    all = descriptors_of(grounded.front());
    if (all.size() > context_.max_descriptors) all.resize(context_.max_descriptors);
    normalise(all);
    out_.descriptors = std::move(all);
    out_.valid = true;
    out_.verdict = Verdict::Valid;
    out_.reason.clear();
  }

  /// P(z | q): the similarities normalised to sum to 1.
  static void normalise(std::vector<ScoredDescriptor>& descriptors) {
    double sum = 0.0;
    for (const auto& d : descriptors) sum += d.similarity;
    for (auto& d : descriptors) d.score = sum > 0 ? d.similarity / sum : 0.0;
  }

  /// The part of L the question asks about ("door"), from the relation or the location phrases.
  std::vector<std::string> part() const {
    if (!rel_.part.empty()) return rel_.part;
    if (rel_.location_np && !rel_.location_np->part.empty()) return rel_.location_np->part;
    for (const Chunk* pp : rel_.loc_pps)
      if (!pp->np.part.empty()) return pp->np.part;
    return {};
  }

  const Relation& rel_;
  const ResolveContext& context_;
  const ParserTables& tables_;
  ParseResult& out_;
  std::vector<TargetReading> targets_;  // G's readings, best first
  std::vector<Candidate> persons_;      // people mentioned: antecedents of his / her / their
  bool person_target_ = false;          // G is a person named in the question
  bool person_place_ = false;           // a person was named where a place was expected
  // Why a location phrase grounded to nothing.
  bool unresolved_ = false;
  std::string unresolved_word_;
  bool building_ = false;
  bool no_office_ = false;
  std::string no_office_person_;
  std::string quality_word_;                  // "good" in "is the coffee in the kitchen good"
  bool unknown_asker_ = false;                // "my …" and the asker is not a person of D
  std::string owner_;                         // whose place a possessive names ("Michael Chung")
  std::string owned_place_;                   // "mailbox of Michael Chung": a place D does not have
  std::vector<LocationCandidate> ambiguous_;  // places a qualifier could not choose between
};

}  // namespace

Asker find_asker(std::string_view name, const ParserTables& tables) {
  Asker asker;
  asker.given = std::string(name);
  const Name tokens = make_name(asker.given);
  if (tokens.tokens.empty()) {
    asker.given.clear();  // blank: no asker
    return asker;
  }
  const auto found = tables.ground_people(tokens.tokens);
  if (found.empty()) {
    asker.problem = "the asker '" + asker.given + "' is not a person of the knowledge base";
    return asker;
  }
  const auto top = near_best(found);
  if (top.size() > 1) {
    std::string names;
    for (const auto& c : top) names += (names.empty() ? "" : " or ") + tables.people[c.index].name;
    asker.problem = "the asker '" + asker.given + "' could be " + names;
    return asker;
  }
  asker.person = top.front().index;
  return asker;
}

void reject(ParseResult& out, Verdict verdict, std::string reason) {
  out.valid = false;
  out.verdict = verdict;
  out.reason = std::move(reason);
}

void resolve(const Relation& relation, const ResolveContext& context, ParseResult& out) {
  out.relation = relation.name;
  out.tense = relation.past ? Tense::Past : out.tense;
  Resolution resolution(relation, context, out);
  resolution.run();
}

}  // namespace qaview::language::detail
