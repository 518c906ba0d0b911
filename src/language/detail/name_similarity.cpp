#include "language/detail/name_similarity.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <set>

#include "language/detail/lexicon.hpp"
#include "qaview/language/text.hpp"

namespace qaview::language::detail {

std::u32string decode_utf8(std::string_view s) {
  std::u32string out;
  out.reserve(s.size());
  for (std::size_t i = 0; i < s.size();) {
    const auto b = static_cast<unsigned char>(s[i]);
    std::size_t len = b < 0x80 ? 1 : (b >> 5) == 0x6 ? 2 : (b >> 4) == 0xE ? 3 : (b >> 3) == 0x1E ? 4 : 1;
    if (i + len > s.size()) len = 1;
    char32_t c = len == 1 ? b : (b & (0xFF >> (len + 1)));
    for (std::size_t k = 1; k < len; ++k) c = (c << 6) | (static_cast<unsigned char>(s[i + k]) & 0x3F);
    out.push_back(c);
    i += len;
  }
  return out;
}

namespace {

std::u32string decode(const std::string& s) {
  return decode_utf8(s);
}

bool has_digit(const std::string& s) {
  return std::any_of(s.begin(), s.end(), [](unsigned char c) { return c >= '0' && c <= '9'; });
}

std::string singular(const std::string& s) {
  if (s.size() > 4 && s.ends_with("ies")) return s.substr(0, s.size() - 3) + "y";
  if (s.size() > 4 && (s.ends_with("ses") || s.ends_with("xes") || s.ends_with("ches") || s.ends_with("shes")))
    return s.substr(0, s.size() - 2);
  if (s.size() > 3 && s.back() == 's' && !s.ends_with("ss")) return s.substr(0, s.size() - 1);
  return s;
}

}  // namespace

std::size_t osa_distance(const std::u32string& a, const std::u32string& b, std::size_t max_distance) {
  const std::size_t n = a.size(), m = b.size();
  if (n == 0) return m;
  if (m == 0) return n;
  constexpr std::size_t kMax = 48;
  std::array<std::size_t, kMax + 1> s0{}, s1{}, s2{};
  std::vector<std::size_t> h0, h1, h2;
  std::size_t *prev2 = s0.data(), *prev = s1.data(), *cur = s2.data();
  if (m > kMax) {
    h0.resize(m + 1);
    h1.resize(m + 1);
    h2.resize(m + 1);
    prev2 = h0.data();
    prev = h1.data();
    cur = h2.data();
  }
  for (std::size_t j = 0; j <= m; ++j) prev[j] = j;
  for (std::size_t i = 1; i <= n; ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= m; ++j) {
      const std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
      std::size_t v = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) v = std::min(v, prev2[j - 2] + 1);
      cur[j] = v;
    }
    std::size_t row_min = cur[0];
    for (std::size_t j = 1; j <= m; ++j) row_min = std::min(row_min, cur[j]);
    if (row_min > max_distance) return max_distance + 1;
    std::swap(prev2, prev);
    std::swap(prev, cur);
  }
  return prev[m];
}

namespace {

std::size_t osa(const std::u32string& a, const std::u32string& b,
                std::size_t max_distance = static_cast<std::size_t>(-1) / 2) {
  return osa_distance(a, b, max_distance);
}

double sim32(const std::u32string& a, const std::u32string& b) {
  const std::size_t longest = std::max(a.size(), b.size());
  if (longest == 0) return 1.0;
  // Lengths alone bound the distance from below: skip hopeless pairs.
  const std::size_t diff = a.size() > b.size() ? a.size() - b.size() : b.size() - a.size();
  if (2 * diff > longest) return 1.0 - static_cast<double>(diff) / static_cast<double>(longest);
  return 1.0 - static_cast<double>(osa(a, b)) / static_cast<double>(longest);
}

/// Whole-string similarity, 0 when below 0.65 (computed with an early-stopping distance).
double whole_sim(const std::u32string& a, const std::u32string& b) {
  const std::size_t longest = std::max(a.size(), b.size());
  if (longest == 0) return 1.0;
  const auto max_d = static_cast<std::size_t>(0.35 * static_cast<double>(longest));
  const std::size_t diff = a.size() > b.size() ? a.size() - b.size() : b.size() - a.size();
  if (diff > max_d) return 0.0;
  const std::size_t d = osa(a, b, max_d);
  return d > max_d ? 0.0 : 1.0 - static_cast<double>(d) / static_cast<double>(longest);
}

double token_sim(const Name& x, std::size_t i, const Name& y, std::size_t k) {
  if (x.tok32[i] == y.tok32[k]) return 1.0;
  if (x.digits[i] || y.digits[k]) return 0.0;  // room numbers must match exactly
  if (x.sing32[i] == y.sing32[k]) return 1.0;
  const std::u32string& a = x.tok32[i];
  const std::u32string& b = y.tok32[k];
  double s = std::max(sim32(a, b), sim32(x.sing32[i], y.sing32[k]));
  // In short words one substituted letter makes another word ("cake" / "cafe", "tom" / "tim"):
  // only an adjacent swap counts as a typo there.
  if (std::max(a.size(), b.size()) <= 4 && a.size() == b.size()) {
    std::u32string sa = a, sb = b;
    std::sort(sa.begin(), sa.end());
    std::sort(sb.begin(), sb.end());
    if (sa != sb) s = std::min(s, 0.6);
  }
  return s < 0.5 ? 0.0 : s;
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

void prepare(Name& name) {
  name.joined = join(name.tokens);
  name.joined32 = decode(name.joined);
  name.tok32.clear();
  name.sing32.clear();
  name.digits.clear();
  name.any_digit = false;
  for (const auto& t : name.tokens) {
    name.tok32.push_back(decode(t));
    name.sing32.push_back(decode(singular(t)));
    name.digits.push_back(has_digit(t));
    name.any_digit = name.any_digit || name.digits.back();
  }
  name.weights.assign(name.tokens.size(), 1.0);
}

Name make_phrase(const std::vector<std::string>& tokens) {
  Name n;
  n.tokens = tokens;
  prepare(n);
  return n;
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
  prepare(name);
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
  std::size_t len = 0;
  for (unsigned char c : token) len += (c & 0xC0) != 0x80;
  return static_cast<double>(std::max<std::size_t>(len, 1)) * idf;
}

void TokenWeights::apply(Name& name) const {
  name.weights.resize(name.tokens.size());
  for (std::size_t i = 0; i < name.tokens.size(); ++i) name.weights[i] = weight(name.tokens[i]);
}

double token_similarity(const std::string& a, const std::string& b) {
  const Name x = make_phrase({a});
  const Name y = make_phrase({b});
  return token_sim(x, 0, y, 0);
}

void Vocabulary::add(Name& name) {
  name.ids.resize(name.tokens.size());
  for (std::size_t i = 0; i < name.tokens.size(); ++i) {
    auto [it, fresh] = index_.try_emplace(name.tokens[i], static_cast<int>(tokens_.tokens.size()));
    if (fresh) {
      tokens_.tokens.push_back(name.tokens[i]);
      tokens_.tok32.push_back(name.tok32[i]);
      tokens_.sing32.push_back(name.sing32[i]);
      tokens_.digits.push_back(name.digits[i]);
    }
    name.ids[i] = it->second;
  }
}

SimilarityCache::SimilarityCache(const Name& phrase, const Vocabulary& vocabulary)
    : phrase_(phrase), vocabulary_(vocabulary), values_(phrase.tokens.size() * vocabulary.size(), -1.0F) {}

double SimilarityCache::get(std::size_t i, const Name& name, std::size_t k) {
  const int id = k < name.ids.size() ? name.ids[k] : -1;
  if (id < 0) return token_sim(phrase_, i, name, k);
  float& v = values_[i * vocabulary_.size() + static_cast<std::size_t>(id)];
  if (v < 0.0F) v = static_cast<float>(token_sim(phrase_, i, vocabulary_.tokens(), static_cast<std::size_t>(id)));
  return v;
}

double phrase_similarity(const Name& phrase, const Name& name, double beta, SimilarityCache& cache) {
  if (phrase.tokens.empty() || name.tokens.empty()) return 0.0;
  double whole = 0.0;
  // One word against one word: the token similarity says it all (and knows about short words).
  if (!phrase.any_digit && !name.any_digit && (phrase.tokens.size() > 1 || name.tokens.size() > 1))
    whole = whole_sim(phrase.joined32, name.joined32);
  else if (phrase.joined32 == name.joined32)
    whole = 1.0;
  if (whole >= 1.0) return 1.0;
  // Soft precision over phrase tokens, soft recall over name tokens, IDF-weighted.
  double p_num = 0.0, p_den = 0.0, r_num = 0.0, r_den = 0.0;
  std::array<double, 16> best_small{};
  std::vector<double> best_big;
  double* best_for_name = best_small.data();
  if (name.tokens.size() > best_small.size()) {
    best_big.assign(name.tokens.size(), 0.0);
    best_for_name = best_big.data();
  }
  for (std::size_t i = 0; i < phrase.tokens.size(); ++i) {
    double best = 0.0;
    for (std::size_t k = 0; k < name.tokens.size(); ++k) {
      const double s = cache.get(i, name, k);
      best = std::max(best, s);
      best_for_name[k] = std::max(best_for_name[k], s);
    }
    p_num += phrase.weights[i] * best;
    p_den += phrase.weights[i];
  }
  for (std::size_t k = 0; k < name.tokens.size(); ++k) {
    r_num += name.weights[k] * best_for_name[k];
    r_den += name.weights[k];
  }
  const double precision = p_den > 0 ? p_num / p_den : 0.0;
  const double recall = r_den > 0 ? r_num / r_den : 0.0;
  double f = 0.0;
  if (precision > 0 && recall > 0) f = (1 + beta * beta) * precision * recall / (beta * beta * precision + recall);
  return std::max(whole, f);
}

}  // namespace qaview::language::detail
