#pragma once
// Grounding of question phrases in the names of the knowledge base D: weighted token
// similarity (IDF-weighted soft F-measure over tokens) combined with whole-string similarity.

#include <string>
#include <unordered_map>
#include <vector>

namespace qaview::language::detail {

/// A name of D split into matching-key tokens (determiners and titles removed).
struct Name {
  std::vector<std::string> tokens;
  std::string joined;
};

/// Inverse document frequency of name tokens over a set of entities.
class TokenWeights {
public:
  /// `entity_names[e]` = the names of entity e.
  void build(const std::vector<std::vector<Name>>& entity_names);
  /// Weight of a token: its length (code points) times ln(1 + N / df); unknown tokens get the largest idf.
  double weight(const std::string& token) const;

private:
  std::unordered_map<std::string, double> idf_;
  double max_idf_ = 1.0;
};

/// Similarity of two tokens in [0, 1]: numbers must be equal; words use the normalised OSA
/// distance, also after removing a plural "s"/"es"; values below 0.5 count as 0.
double token_similarity(const std::string& a, const std::string& b);

/// d(phrase, name) in [0, 1]: max of the whole-string similarity and a recall-weighted soft
/// F-measure (beta) of IDF-weighted token matches.
double phrase_similarity(const std::vector<std::string>& phrase, const std::string& phrase_joined, const Name& name,
                         const TokenWeights& weights, double beta);

/// Splits a name of D into matching-key tokens without determiners and titles.
Name make_name(const std::string& text);

/// Joins tokens with single spaces.
std::string join(const std::vector<std::string>& tokens);

}  // namespace qaview::language::detail
