// The WordNet step (see wordnet_targets.hpp).
#include "language/detail/wordnet_targets.hpp"

#include <algorithm>
#include <map>
#include <set>

namespace qaview::language::detail {

namespace {

constexpr int kConfirmDistance = 3;  // hypernym steps, both sides together, that confirm a sense
constexpr int kRelatedSense = 4;     // ... that relate another sense of a name to its most frequent one

bool concrete(int lexfile, world::TargetKind kind) {
  if (kind == world::TargetKind::Person) return lexfile == kNounTops || lexfile == kNounPerson;
  switch (lexfile) {
    case kNounTops:
    case kNounAnimal:
    case kNounArtifact:
    case kNounCommunication:
    case kNounFood:
    case kNounObject:
    case kNounPlant:
    case kNounPossession:
    case kNounSubstance:
      return true;
    default:
      return false;
  }
}

/// Synsets within `depth` hypernym steps of `start` (itself at 0), with their distance.
std::map<std::uint32_t, int> ancestors(const WordNetDatabase& db, std::uint32_t start, int depth) {
  std::map<std::uint32_t, int> out{{start, 0}};
  std::vector<std::uint32_t> frontier{start};
  for (int d = 1; d <= depth && !frontier.empty(); ++d) {
    std::vector<std::uint32_t> next;
    for (const auto s : frontier)
      for (const auto h : db.synset(s).hypernyms)
        if (out.emplace(h, d).second) next.push_back(h);
    frontier = std::move(next);
  }
  return out;
}

/// One name of a target: its base lemmas and its concrete senses, in sense order.
struct NameSenses {
  std::set<std::string> lemmas;
  std::vector<std::uint32_t> senses;
};

NameSenses senses_of(const WordNetDatabase& db, const Name& name, world::TargetKind kind) {
  NameSenses out;
  std::string lemma;
  for (const auto& t : name.tokens) lemma += (lemma.empty() ? "" : "_") + t;
  for (const auto& base : db.noun_base_forms(lemma)) {
    out.lemmas.insert(base);
    const auto entry = db.noun(base);
    for (const auto offset : entry->synsets) {
      const Synset s = db.synset(offset);
      if (!concrete(s.lexfile, kind) || WordNetDatabase::proper_for(s, base)) continue;
      if (std::find(out.senses.begin(), out.senses.end(), offset) == out.senses.end()) out.senses.push_back(offset);
    }
  }
  return out;
}

bool shares(const std::set<std::string>& a, const std::set<std::string>& b) {
  return std::any_of(a.begin(), a.end(), [&](const std::string& x) { return b.contains(x); });
}

/// Whether the two senses meet at a common ancestor within `distance` steps in total.
bool close(const std::map<std::uint32_t, int>& a, const std::map<std::uint32_t, int>& b, int distance) {
  for (const auto& [synset, d] : a)
    if (const auto it = b.find(synset); it != b.end() && d + it->second <= distance) return true;
  return false;
}

}  // namespace

WordNetTargets::WordNetTargets(const WordNetDatabase& database, const ParserTables& tables, int max_depth)
    : database_(database), max_depth_(max_depth) {
  for (std::size_t t = 0; t < tables.targets.size(); ++t) {
    const TargetEntry& target = tables.targets[t];
    person_target_.push_back(target.kind == world::TargetKind::Person);
    if (target.kind == world::TargetKind::State) continue;
    std::vector<NameSenses> names;
    for (const Name& n : target.names) names.push_back(senses_of(database_, n, target.kind));
    std::vector<std::vector<std::map<std::uint32_t, int>>> near(names.size());
    for (std::size_t i = 0; i < names.size(); ++i)
      for (const auto s : names[i].senses) near[i].push_back(ancestors(database_, s, kConfirmDistance));
    std::set<std::uint32_t> chosen;
    for (std::size_t i = 0; i < names.size(); ++i) {
      if (names[i].senses.empty()) continue;
      // The most frequent concrete sense, and the senses related to it ("food" as nutrient and
      // as solid food).
      chosen.insert(names[i].senses.front());
      const auto first = ancestors(database_, names[i].senses.front(), kRelatedSense);
      for (std::size_t k = 1; k < names[i].senses.size(); ++k) {
        const auto other = ancestors(database_, names[i].senses[k], kRelatedSense);
        if (close(first, other, kRelatedSense)) chosen.insert(names[i].senses[k]);
      }
      // Senses another name of the target confirms.
      for (std::size_t k = 0; k < names[i].senses.size(); ++k)
        for (std::size_t j = 0; j < names.size(); ++j) {
          if (j == i || shares(names[i].lemmas, names[j].lemmas)) continue;
          for (std::size_t m = 0; m < names[j].senses.size(); ++m)
            if (close(near[i][k], near[j][m], kConfirmDistance)) chosen.insert(names[i].senses[k]);
        }
    }
    for (const auto s : chosen) anchors_[s].push_back(t);
  }
}

std::vector<WordNetMatch> WordNetTargets::match(std::string_view noun) const {
  for (const auto& base : database_.noun_base_forms(noun)) {
    const auto entry = database_.noun(base);
    std::vector<std::uint32_t> senses;
    bool animal = false;  // "tiger": never a person (humans, Homo, are animals too: "man" stays a person)
    for (const auto offset : entry->synsets) {
      const Synset s = database_.synset(offset);
      const bool human = std::any_of(s.words.begin(), s.words.end(), [](const std::string& w) {
        return w.starts_with("human") || w.starts_with("homo");
      });
      animal = animal || (s.lexfile == kNounAnimal && !human);
    }
    for (const auto offset : entry->synsets) {
      if (WordNetDatabase::proper_for(database_.synset(offset), base)) continue;
      senses.push_back(offset);
      if (entry->tagged > 0) break;  // the most frequent sense only
    }
    // target → (senses reaching it, nearest depth)
    std::map<std::size_t, std::pair<std::size_t, int>> reached;
    for (const auto s : senses) {
      std::map<std::size_t, int> best;  // of this sense
      for (const auto& [synset, depth] : ancestors(database_, s, max_depth_))
        if (const auto it = anchors_.find(synset); it != anchors_.end())
          for (const auto t : it->second)
            if (const auto b = best.find(t); b == best.end() || depth < b->second) best[t] = depth;
      for (const auto& [t, depth] : best) {
        auto& r = reached.try_emplace(t, 0, depth).first->second;
        ++r.first;
        r.second = std::min(r.second, depth);
      }
    }
    const std::size_t needed = entry->tagged > 0 ? 1 : (entry->synsets.size() + 1) / 2;
    std::vector<WordNetMatch> out;
    for (const auto& [t, r] : reached)
      if (r.first >= needed && !(animal && person_target_[t])) out.push_back({t, r.second});
    std::stable_sort(out.begin(), out.end(),
                     [](const WordNetMatch& a, const WordNetMatch& b) { return a.depth < b.depth; });
    if (!out.empty()) return out;
  }
  return {};
}

bool WordNetTargets::is_adjective(std::string_view word) const {
  const auto adjective = database_.adjective(word);
  if (!adjective) return false;
  const auto noun = database_.noun(word);
  if (!noun) return true;
  const bool common = std::any_of(noun->synsets.begin(), noun->synsets.end(), [&](std::uint32_t s) {
    return !WordNetDatabase::proper_for(database_.synset(s), word);
  });
  return !common || adjective->tagged > noun->tagged;
}

LazyWordNet::LazyWordNet(const ParserTables& tables, bool enabled, std::filesystem::path dir, int max_depth)
    : tables_(tables), enabled_(enabled), dir_(std::move(dir)), max_depth_(max_depth) {}

void LazyWordNet::load() const noexcept {
  std::call_once(once_, [this] {
    if (!enabled_) {
      status_ = "off (ParserOptions::use_wordnet is false)";
      return;
    }
    try {
      database_ = std::make_unique<WordNetDatabase>(WordNetDatabase::load(dir_));
      targets_ = std::make_unique<WordNetTargets>(*database_, tables_, max_depth_);
    } catch (const std::exception& e) {
      targets_.reset();
      database_.reset();
      status_ = std::string("off: ") + e.what();
    }
  });
}

const WordNetTargets* LazyWordNet::get() const noexcept {
  load();
  return targets_.get();
}

std::string LazyWordNet::status() const {
  load();
  return status_;
}

}  // namespace qaview::language::detail
