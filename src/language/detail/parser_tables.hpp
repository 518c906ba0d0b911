#pragma once
// The tables the question parser builds once from the knowledge base D (and the closed-class
// lexicon), shared read-only by every stage: the entities of D with their names prepared for
// the similarity d, the token weights, the vocabularies the tagger consults, and grounding of a
// phrase in those names.

#include <optional>
#include <set>
#include <string>
#include <unordered_map>
#include <unordered_set>
#include <utility>
#include <vector>

#include "language/detail/lexicon.hpp"
#include "language/detail/name_similarity.hpp"
#include "qaview/language/question_parser.hpp"
#include "qaview/world/knowledge_base.hpp"

namespace qaview::language::detail {

/// A location of D with its names (the symbol and "<person> office" for each occupant included).
/// `primary[i]`: names[i] is the symbol or the first listed name (else an alias).
struct LocationEntry {
  std::string symbol;
  std::vector<Name> names;
  std::vector<bool> primary;
};

/// A target symbol of D with its names (state names extended with English synonyms).
struct TargetEntry {
  std::string symbol;
  world::TargetKind kind = world::TargetKind::Object;
  std::vector<Name> names;
  std::vector<bool> primary;  // the symbol or the first listed name
};

/// A person of D: the full name, every name they may be called by, their office.
struct PersonEntry {
  std::string name;
  Name full;
  std::vector<Name> names;
  std::vector<bool> primary;  // the full name
  std::optional<std::string> office;
};

/// An entry whose best name matches a phrase: index into the entry list, similarity d in [0, 1],
/// and whether the best name matched exactly (Name, Alias) or not (Fuzzy).
struct Candidate {
  std::size_t index = 0;
  double similarity = 0.0;
  MatchedVia via = MatchedVia::Fuzzy;
};

/// Everything the stages read. Built once; never modified afterwards (safe to share across threads).
struct ParserTables {
  /// Recall weight β of the soft F-measure for locations (people and targets use 1).
  static constexpr double kLocationBeta = 1.5;

  std::vector<LocationEntry> locations;
  std::vector<TargetEntry> targets;
  std::vector<PersonEntry> people;
  std::vector<std::vector<std::string>> state_phrases;  // token sequences of the state names
  std::set<std::string> state_words;                    // tokens of the state names
  TokenWeights location_weights, target_weights, person_weights;
  Vocabulary vocabulary;                                                // distinct tokens of every name above
  std::unordered_map<std::string, std::pair<WordClass, bool>> lexicon;  // word → (class, past form)
  std::unordered_set<std::string> kb_vocabulary;                        // tokens of all names in D
  std::unordered_set<std::string> person_tokens;                        // tokens of people's names
  std::unordered_set<std::string> location_vocabulary;                  // tokens of location names
  double min_location_similarity = 0.72;                                // ParserOptions::min_location_similarity
  double min_target_similarity = 0.72;                                  // ParserOptions::min_target_similarity

  ParserTables(const world::KnowledgeBase& knowledge, const ParserOptions& options);

  /// Locations whose best name matches `tokens` at least min_location_similarity, best first
  /// (ties by symbol).
  std::vector<Candidate> ground_locations(const std::vector<std::string>& tokens) const;
  /// The same with another threshold (0: every location with a similarity above 0).
  std::vector<Candidate> ground_locations(const std::vector<std::string>& tokens, double min_similarity) const;
  /// People whose best name matches at least min_target_similarity, best first (ties by name).
  std::vector<Candidate> ground_people(const std::vector<std::string>& tokens) const;
  /// Targets (only states when `states_only`) matching at least min_target_similarity, best
  /// first (ties by symbol).
  std::vector<Candidate> ground_targets(const std::vector<std::string>& tokens, bool states_only) const;
};

}  // namespace qaview::language::detail
