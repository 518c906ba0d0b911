#pragma once
// Similarity d of a question phrase and a name of the knowledge base D: IDF-weighted soft
// F-measure over tokens combined with whole-string similarity. Names and phrases are decoded
// to code points once so the inner loop allocates nothing.

#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

namespace qaview::language::detail {

/// A name of D (or a phrase of a question) split into matching-key tokens (determiners and
/// titles removed), pre-decoded for the similarity loop.
struct Name {
  std::vector<std::string> tokens;
  std::string joined;
  std::vector<std::u32string> tok32;   // tokens as code points
  std::vector<std::u32string> sing32;  // singular forms ("packages" → "package")
  std::vector<bool> digits;            // token contains a digit (must match exactly)
  std::vector<double> weights;         // token weights (filled by TokenWeights::apply)
  std::u32string joined32;
  std::vector<int> ids;  // ids in a Vocabulary (names of D), -1 for others
  bool any_digit = false;
};

/// The distinct tokens of all names of D, so that a phrase token is compared with each of
/// them at most once per question (see SimilarityCache).
class Vocabulary {
public:
  /// Assigns ids to the tokens of `name` (adding new tokens).
  void add(Name& name);
  std::size_t size() const noexcept { return tokens_.tokens.size(); }
  const Name& tokens() const noexcept { return tokens_; }

private:
  std::unordered_map<std::string, int> index_;
  Name tokens_;  // one "name" holding every token, for the decoded forms
};

/// Token similarities of one phrase against the vocabulary, computed lazily.
class SimilarityCache {
public:
  SimilarityCache(const Name& phrase, const Vocabulary& vocabulary);
  /// Similarity of phrase token i and name token k of `name`.
  double get(std::size_t i, const Name& name, std::size_t k);

private:
  const Name& phrase_;
  const Vocabulary& vocabulary_;
  std::vector<float> values_;
};

/// Fills the decoded fields of `name` from `name.tokens`.
void prepare(Name& name);
/// A prepared Name from tokens.
Name make_phrase(const std::vector<std::string>& tokens);

/// Inverse document frequency of name tokens over a set of entities.
class TokenWeights {
public:
  /// `entity_names[e]` = the names of entity e.
  void build(const std::vector<std::vector<Name>>& entity_names);
  /// Weight of a token: its length (code points) times ln(1 + N / df); unknown tokens get the largest idf.
  double weight(const std::string& token) const;
  /// Sets `name.weights`.
  void apply(Name& name) const;

private:
  std::unordered_map<std::string, double> idf_;
  double max_idf_ = 1.0;
};

/// Similarity of two tokens in [0, 1]: numbers must be equal; words use the normalised OSA
/// distance, also after removing a plural "s"/"es"; values below 0.5 count as 0.
double token_similarity(const std::string& a, const std::string& b);

/// d(phrase, name) in [0, 1]: max of the whole-string similarity and a recall-weighted soft
/// F-measure (beta) of IDF-weighted token matches. Both must be prepared and weighted with the
/// same TokenWeights.
double phrase_similarity(const Name& phrase, const Name& name, double beta, SimilarityCache& cache);

/// Splits a name of D into matching-key tokens without determiners and titles (prepared, not weighted).
Name make_name(const std::string& text);

/// Decodes UTF-8 leniently (an invalid byte is one code point).
std::u32string decode_utf8(std::string_view s);
/// Optimal-string-alignment distance on code points; returns a value > max_distance as soon as
/// the distance is known to exceed it.
std::size_t osa_distance(const std::u32string& a, const std::u32string& b,
                         std::size_t max_distance = static_cast<std::size_t>(-1) / 2);

/// Joins tokens with single spaces.
std::string join(const std::vector<std::string>& tokens);

}  // namespace qaview::language::detail
