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
  NoKnowledge,        ///< the knowledge base has no locations
  Ambiguous,          ///< a qualifier D cannot resolve picks none of several locations: descriptors = the candidates
  UnknownAsker        ///< "my …" but the asker given is not (exactly one) person of D
};

/// How a phrase of the question was matched to a symbol of D.
enum class MatchedVia {
  Name,       ///< exactly the entity's name (a person's full name, a location's or target's symbol or first name)
  Alias,      ///< exactly another of its names (an alias, a first name, "<person> office", a state synonym)
  Fuzzy,      ///< similar enough but not equal (a typo, a partial name)
  WordNet,    ///< a synonym or a kind of one of its names in WordNet ("doughnut" → food)
  Reference,  ///< through a person: "his office", "Mike's office", the asker's office, a person's default office
  Implied     ///< by the question's form, no name: "anyone" → person, "anything" or nothing named → any
};

/// A word of the location phrase that the names of D do not contain ("second-floor" in "the
/// second-floor kitchen", "big" in "the big conference room").
struct Qualifier {
  std::string text;
  /// true when a name of the chosen location contains it (it chose among several candidates);
  /// false: D cannot tell, the location was grounded without it.
  bool verified = false;
};

/// One descriptor z = (l, t) with its probability P(z | q).
struct ScoredDescriptor {
  std::string location;                        ///< location symbol l of D
  std::string target;                          ///< target symbol t of D, `person` for people, `any` when none is named
  double score = 0.0;                          ///< P(z | q), the descriptors of one result sum to 1
  double similarity = 0.0;                     ///< the unnormalised template score d(L, A(l)) + d(G, B(t)), in [0, 2]
  MatchedVia location_via = MatchedVia::Name;  ///< how the location phrase matched l
  MatchedVia target_via = MatchedVia::Name;    ///< how the target phrase matched t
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
  /// Words of the target phrase kept aside because D does not model them ("fresh" in "fresh
  /// coffee", "pizza" in "a pizza box"): the head noun was grounded without them.
  std::vector<std::string> modifiers;
  std::vector<Qualifier> qualifiers;  ///< words of the location phrase D's names do not contain
  std::string part;                   ///< the part or feature of the location asked about ("door", "window", "lights")
  std::string asker;                  ///< the person of D who asks (full name); "" when none was given or found
  std::string asker_error;            ///< why the asker given is not used (not a person of D, or several); "" if fine
  /// Past-tense questions are answered from recorded data.
  bool retrospective() const noexcept { return tense == Tense::Past; }
};

/// Options of the parser (defaults chosen on the development corpus; the stages that use them:
/// docs/design/parser.md).
struct ParserOptions {
  double min_location_similarity = 0.72;  ///< d(L, A_j(l)) needed to ground a location, in (0, 1]
  double min_target_similarity = 0.72;    ///< d(G, B_k(t)) needed to ground a target or person, in (0, 1]
  std::size_t max_input_bytes = 2000;     ///< longer questions are refused (Verdict::TooLong), bytes
  std::size_t max_descriptors = 8;        ///< at most this many descriptors in a result
  /// Relate nouns D does not list to its targets through WordNet 3.0 (synonyms and hypernyms),
  /// after the names of D failed. Off, or the data missing: the step is skipped (see
  /// QuestionParser::wordnet_status). The data is read on the first question that needs it.
  bool use_wordnet = true;
  /// Folder of the WordNet 3.0 database (index.noun, data.noun, noun.exc, index.adj): Debian's
  /// wordnet-base installs it here.
  std::string wordnet_dir = "/usr/share/wordnet";
  /// Most hypernym steps from the question's noun up to a sense of a name of a target.
  int wordnet_max_depth = 6;
  /// d(G, B(t)) of a WordNet synonym of a name of t, in (0, 1); each hypernym step lowers it by
  /// 0.02. Below the 1 of a listed name, so a listed reading always ranks first.
  double wordnet_similarity = 0.8;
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

  /// Parses `text` (any bytes; invalid UTF-8 is replaced). Never throws. "my …" stays
  /// unresolved (Verdict::UnresolvedPronoun): the asker is unknown.
  ParseResult parse(std::string_view text) const noexcept;
  /// Parses `text` asked by `asker`, a person of D given by a name that picks one person (the
  /// full name, or an alias only they have): "my office", "my mailbox" are that person's. An
  /// asker D does not know is reported in ParseResult::asker_error, and a question that needs
  /// it ("my …") gets Verdict::UnknownAsker. An empty `asker` is no asker.
  ParseResult parse(std::string_view text, std::string_view asker) const noexcept;

  const ParserOptions& options() const noexcept;

  /// Whether the WordNet step is on. Reads the WordNet data if that has not happened yet (the
  /// first question needing it would otherwise), once, thread-safe.
  bool wordnet_available() const noexcept;
  /// "" when the WordNet step is on, else why it is off (switched off, or the file that is
  /// missing). Reads the data like wordnet_available().
  std::string wordnet_status() const;

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// `present` / `past`.
std::string_view to_string(Tense tense) noexcept;
/// `valid`, `empty`, `too-long`, `not-information`, `unknown-location`, `unknown-target`,
/// `unresolved-pronoun`, `no-office`, `whole-building`, `several-locations`, `no-knowledge`,
/// `ambiguous`, `unknown-asker`.
std::string_view to_string(Verdict verdict) noexcept;
/// `name`, `alias`, `fuzzy`, `wordnet`, `reference`, `implied`.
std::string_view to_string(MatchedVia via) noexcept;

/// The result as JSON: {"valid", "verdict", "reason", "tense", "retrospective", "relation",
/// "descriptors": [{"location", "target", "score", "matched_via": {"location", "target"}}],
/// "modifiers": [...], "qualifiers": [{"text", "verified"}], "part", "asker", "asker_error",
/// "tokens": [{"text", "tag"}], "tree"} (docs/formats/parse-json.md).
std::string to_json(const ParseResult& result);

/// The ParseResult that to_json() wrote (ScoredDescriptor::similarity, which to_json() leaves
/// out, is 0): for a parse kept with a question (the server's stored queue). Throws FormatError
/// (file `parse`, the key at fault) for text that is not such JSON.
ParseResult parse_result_from_json(std::string_view text);

}  // namespace qaview::language
