#pragma once
/// @file
/// P(z | q; W): a natural-language question q → a ranked distribution over information
/// descriptors z = (l, t), with valid-question detection, out-of-scope reasons and tense.

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "qaview/language/text.hpp"
#include "qaview/world/information_field.hpp"
#include "qaview/world/knowledge_base.hpp"

namespace qaview::language {

/// Present questions are for acquisition now; past ones are retrospective (answered from
/// recorded images).
enum class Tense { Present, Past };

/// Why a question is or is not a single-viewpoint information-checking question.
enum class Verdict {
  Valid,              ///< one location, one target: run it
  Empty,              ///< no words at all (empty, whitespace, only symbols)
  TooLong,            ///< longer than ParserOptions::max_input_bytes
  NotInformation,     ///< no relation template fits: not an information-checking question
  UnknownLocation,    ///< a template fits but no location of D is similar enough
  UnknownTarget,      ///< a template fits but no target or person of D is similar enough
  UnresolvedPronoun,  ///< "his/her/their …" with no person mentioned
  NoOffice,           ///< only a person is named and D has no office for them
  WholeBuilding,      ///< a search of the whole building ("Where is Tom?"): out of scope
  SeveralLocations,   ///< several locations ("in the lab or in his office?"): descriptors = one per location
  NoKnowledge         ///< the knowledge base has no locations
};

/// One descriptor z = (l, t) with its probability P(z | q).
struct ScoredDescriptor {
  std::string location;     ///< location symbol l of D
  std::string target;       ///< target symbol t of D, `person` for people, `any` when none is named
  double score = 0.0;       ///< P(z | q), the descriptors of one result sum to 1
  double similarity = 0.0;  ///< the unnormalised template score d(L, A(l)) + d(G, B(t)), in [0, 2]
  /// The world-model descriptor consumed by the information field and the scorer.
  world::Descriptor descriptor() const { return world::Descriptor{location, target}; }
};

/// The outcome of QuestionParser::parse.
struct ParseResult {
  bool valid = false;  ///< true iff verdict == Verdict::Valid
  Verdict verdict = Verdict::Empty;
  std::string reason;  ///< human-readable reason (empty when valid)
  Tense tense = Tense::Present;
  std::vector<ScoredDescriptor> descriptors;  ///< best first; for SeveralLocations one per location
  std::vector<Token> tokens;                  ///< tokens with their part-of-speech tags
  std::string tree;                           ///< phrase-structure parse, Penn bracket notation
  std::string relation;                       ///< name of the relation template that fired (e.g. `existential`)
  std::string normalized;                     ///< the normalised text (NFC, case-folded)
  /// Past-tense questions are answered from recorded data.
  bool retrospective() const noexcept { return tense == Tense::Past; }
};

/// Options of the parser (defaults chosen on the development corpus; the stages that use them:
/// docs/design/parser-stages.md).
struct ParserOptions {
  double min_location_similarity = 0.72;  ///< d(L, A_j(l)) needed to ground a location, in (0, 1]
  double min_target_similarity = 0.72;    ///< d(G, B_k(t)) needed to ground a target or person, in (0, 1]
  std::size_t max_input_bytes = 2000;     ///< longer questions are refused (Verdict::TooLong), bytes
  std::size_t max_descriptors = 8;        ///< at most this many descriptors in a result
  /// Empty when valid, else the reason naming the field.
  std::string validate() const;
};

/// Parses questions against one knowledge base D. Construction copies what it needs from D
/// (the KnowledgeBase may be destroyed afterwards). `parse` is const, never throws, and is
/// safe to call from several threads at once.
class QuestionParser {
public:
  /// Throws InvalidArgument on invalid options.
  explicit QuestionParser(const world::KnowledgeBase& knowledge, ParserOptions options = {});
  QuestionParser(QuestionParser&&) noexcept;
  QuestionParser& operator=(QuestionParser&&) noexcept;
  ~QuestionParser();

  /// Parses `text` (any bytes; invalid UTF-8 is replaced). Never throws.
  ParseResult parse(std::string_view text) const noexcept;

  const ParserOptions& options() const noexcept;

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// `present` / `past`.
std::string_view to_string(Tense tense) noexcept;
/// `valid`, `empty`, `too-long`, `not-information`, `unknown-location`, `unknown-target`,
/// `unresolved-pronoun`, `no-office`, `whole-building`, `several-locations`, `no-knowledge`.
std::string_view to_string(Verdict verdict) noexcept;

/// The result as JSON: {"valid", "verdict", "reason", "tense", "retrospective", "relation",
/// "descriptors": [{"location","target","score"}], "tokens": [{"text","tag"}], "tree"}
/// (docs/formats/parse-json.md).
std::string to_json(const ParseResult& result);

}  // namespace qaview::language
