#include "language/detail/grounding.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <set>

#include "language/detail/lexicon.hpp"
#include "qaview/language/similarity.hpp"
#include "qaview/language/text.hpp"

namespace qaview::language::detail {
namespace {

std::size_t length_cp(const std::string& s) {
  std::size_t n = 0;
  for (unsigned char c : s) n += (c & 0xC0) != 0x80;
  return n;
}

bool has_digit(const std::string& s) {
  return std::any_of(s.begin(), s.end(), [](unsigned char c) { return std::isdigit(c) != 0; });
}

std::string singular(const std::string& s) {
  if (s.size() > 4 && s.ends_with("ies")) return s.substr(0, s.size() - 3) + "y";
  if (s.size() > 4 && (s.ends_with("ses") || s.ends_with("xes") || s.ends_with("ches") || s.ends_with("shes")))
    return s.substr(0, s.size() - 2);
  if (s.size() > 3 && s.back() == 's' && !s.ends_with("ss")) return s.substr(0, s.size() - 1);
  return s;
}

}  // namespace

std::string join(const std::vector<std::string>& tokens) {
  std::string out;
  for (const auto& t : tokens) {
    if (!out.empty()) out += ' ';
    out += t;
  }
  return out;
}

Name make_name(const std::string& text) {
  Name name;
  const NormalizedText norm = normalize_text(text);
  for (const Token& t : tokenize(norm.text)) {
    if (t.kind != TokenKind::Word) continue;
    if (t.key == "'s") continue;
    if (t.key == "the" || t.key == "a" || t.key == "an") continue;
    if (std::find(std::begin(kTitles), std::end(kTitles), t.key) != std::end(kTitles)) continue;
    name.tokens.push_back(t.key);
  }
  name.joined = join(name.tokens);
  return name;
}

void TokenWeights::build(const std::vector<std::vector<Name>>& entity_names) {
  std::unordered_map<std::string, double> df;
  for (const auto& names : entity_names) {
    std::set<std::string> seen;
    for (const Name& n : names)
      for (const auto& t : n.tokens) seen.insert(t);
    for (const auto& t : seen) df[t] += 1.0;
  }
  const double n = static_cast<double>(std::max<std::size_t>(entity_names.size(), 1));
  idf_.clear();
  max_idf_ = std::log(1.0 + n);
  for (const auto& [t, d] : df) idf_[t] = std::log(1.0 + n / d);
}

double TokenWeights::weight(const std::string& token) const {
  const auto it = idf_.find(token);
  const double idf = it == idf_.end() ? max_idf_ : it->second;
  return static_cast<double>(std::max<std::size_t>(length_cp(token), 1)) * idf;
}

double token_similarity(const std::string& a, const std::string& b) {
  if (a == b) return 1.0;
  if (has_digit(a) || has_digit(b)) return 0.0;  // room numbers must match exactly
  double s = string_similarity(a, b);
  const std::string sa = singular(a);
  const std::string sb = singular(b);
  if (sa == sb) return 1.0;
  s = std::max(s, string_similarity(sa, sb));
  return s < 0.5 ? 0.0 : s;
}

double phrase_similarity(const std::vector<std::string>& phrase, const std::string& phrase_joined, const Name& name,
                         const TokenWeights& weights, double beta) {
  if (phrase.empty() || name.tokens.empty()) return 0.0;
  double whole = 0.0;
  if (!has_digit(phrase_joined) && !has_digit(name.joined)) whole = string_similarity(phrase_joined, name.joined);
  else if (phrase_joined == name.joined) whole = 1.0;
  // Soft precision over phrase tokens, soft recall over name tokens, IDF-weighted.
  double p_num = 0.0, p_den = 0.0, r_num = 0.0, r_den = 0.0;
  std::vector<double> best_for_name(name.tokens.size(), 0.0);
  for (const auto& p : phrase) {
    double best = 0.0;
    for (std::size_t k = 0; k < name.tokens.size(); ++k) {
      const double s = token_similarity(p, name.tokens[k]);
      best = std::max(best, s);
      best_for_name[k] = std::max(best_for_name[k], s);
    }
    const double w = weights.weight(p);
    p_num += w * best;
    p_den += w;
  }
  for (std::size_t k = 0; k < name.tokens.size(); ++k) {
    const double w = weights.weight(name.tokens[k]);
    r_num += w * best_for_name[k];
    r_den += w;
  }
  const double precision = p_den > 0 ? p_num / p_den : 0.0;
  const double recall = r_den > 0 ? r_num / r_den : 0.0;
  double f = 0.0;
  if (precision > 0 && recall > 0) f = (1 + beta * beta) * precision * recall / (beta * beta * precision + recall);
  return std::max(whole, f);
}

}  // namespace qaview::language::detail
