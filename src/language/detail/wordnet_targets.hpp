#pragma once
// The parser's WordNet step: the WordNet senses of the targets of D ("anchors"), and which
// target a noun D does not list is a synonym or a kind of (doughnut → friedcake → cake →
// baked goods → food). Loaded once, on first use, and shared read-only.
//
// Sense choice, for precision (WordNet lists rare senses: "dog" is also a sausage and a frump):
// - anchors, the senses of a target's names: of each name its most frequent concrete sense and
//   the senses related to that one (within 4 hypernym steps through a common ancestor: "food"
//   as nutrient and as solid food), and the senses another name of the same target (a
//   different lemma) confirms, sharing them or lying within 3 steps of them. Concrete means
//   Tops, animal, artifact, communication, food, object, plant, possession, substance (for a
//   person target: person and Tops).
// - the question's noun: its most frequent sense when WordNet has frequency counts for it,
//   otherwise (the sense order is then arbitrary) a target needs the votes of at least half of
//   its senses; proper-noun senses ("Franklin") never match and instance hypernyms are not
//   followed; a noun that also names an animal never means a person ("tiger", "kid": WordNet
//   lists "a fierce person" first).

#include <cstddef>
#include <filesystem>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "language/detail/parser_tables.hpp"
#include "language/detail/wordnet.hpp"

namespace qaview::language::detail {

/// A target reached from a noun of the question.
struct WordNetMatch {
  std::size_t target = 0;  // index into ParserTables::targets
  int depth = 0;           // hypernym steps from the noun's sense to an anchor (0: a synonym)
};

/// The anchors of D's targets in one WordNet database, and the matching of nouns against them.
class WordNetTargets {
public:
  WordNetTargets(const WordNetDatabase& database, const ParserTables& tables, int max_depth);

  /// The targets `noun` (lower case, '_' between words) is a synonym or, within max_depth
  /// hypernym steps, a kind of; nearest first (ties in target order). Empty when none.
  std::vector<WordNetMatch> match(std::string_view noun) const;
  /// Whether `word` is mainly an adjective: in the adjective index and not a common noun
  /// used at least as often ("nice", "friendly"; not "paper").
  bool is_adjective(std::string_view word) const;
  /// Number of anchor synsets (for tests and the benchmark).
  std::size_t anchor_count() const noexcept { return anchors_.size(); }

private:
  const WordNetDatabase& database_;
  int max_depth_;
  std::unordered_map<std::uint32_t, std::vector<std::size_t>> anchors_;  // synset → targets
  std::vector<bool> person_target_;                                      // per target of D
};

/// The WordNet step of one parser: reads the database and computes the anchors on the first
/// call of get() (once, thread-safe); afterwards read-only. Missing or malformed files switch
/// the step off, with the reason in status().
class LazyWordNet {
public:
  /// `tables` must outlive this object. `enabled` false: never loads.
  LazyWordNet(const ParserTables& tables, bool enabled, std::filesystem::path dir, int max_depth);

  /// The loaded step, nullptr when off or unavailable.
  const WordNetTargets* get() const noexcept;
  /// "" when get() succeeds, else why the step is off. Loads first.
  std::string status() const;

private:
  void load() const noexcept;

  const ParserTables& tables_;
  bool enabled_;
  std::filesystem::path dir_;
  int max_depth_;
  mutable std::once_flag once_;
  mutable std::unique_ptr<WordNetDatabase> database_;
  mutable std::unique_ptr<WordNetTargets> targets_;
  mutable std::string status_;
};

}  // namespace qaview::language::detail
