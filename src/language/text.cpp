// Normalisation and tokenisation with ICU (C API): u_strFromUTF8WithSub for validation,
// unorm2 NFC / NFD, u_strFoldCase for full case folding, character properties for tokens.
#include "qaview/language/text.hpp"

#include <unicode/uchar.h>
#include <unicode/unorm2.h>
#include <unicode/ustring.h>
#include <unicode/utf16.h>

#include <vector>

namespace qaview::language {
namespace {

using U16 = std::u16string;

/// UTF-8 → UTF-16 with U+FFFD for invalid sequences.
U16 from_utf8(std::string_view s, std::size_t* replaced) {
  if (s.empty()) return {};
  UErrorCode err = U_ZERO_ERROR;
  int32_t len = 0;
  int32_t subs = 0;
  U16 out(s.size() + 1, u'\0');
  u_strFromUTF8WithSub(reinterpret_cast<UChar*>(out.data()), static_cast<int32_t>(out.size()), &len, s.data(),
                       static_cast<int32_t>(s.size()), 0xFFFD, &subs, &err);
  if (U_FAILURE(err)) return {};
  out.resize(static_cast<std::size_t>(len));
  if (replaced) *replaced = static_cast<std::size_t>(subs);
  return out;
}

std::string to_utf8(const U16& s) {
  if (s.empty()) return {};
  UErrorCode err = U_ZERO_ERROR;
  int32_t len = 0;
  std::string out(s.size() * 3 + 1, '\0');
  u_strToUTF8WithSub(out.data(), static_cast<int32_t>(out.size()), &len, reinterpret_cast<const UChar*>(s.data()),
                     static_cast<int32_t>(s.size()), 0xFFFD, nullptr, &err);
  if (U_FAILURE(err)) return {};
  out.resize(static_cast<std::size_t>(len));
  return out;
}

U16 normalize(const UNormalizer2* n, const U16& s) {
  if (s.empty() || !n) return s;
  UErrorCode err = U_ZERO_ERROR;
  U16 out(s.size() * 3 + 4, u'\0');
  const int32_t len = unorm2_normalize(n, reinterpret_cast<const UChar*>(s.data()), static_cast<int32_t>(s.size()),
                                       reinterpret_cast<UChar*>(out.data()), static_cast<int32_t>(out.size()), &err);
  if (U_FAILURE(err)) return s;
  out.resize(static_cast<std::size_t>(len));
  return out;
}

U16 fold_case(const U16& s) {
  if (s.empty()) return s;
  UErrorCode err = U_ZERO_ERROR;
  U16 out(s.size() * 3 + 4, u'\0');
  const int32_t len = u_strFoldCase(reinterpret_cast<UChar*>(out.data()), static_cast<int32_t>(out.size()),
                                    reinterpret_cast<const UChar*>(s.data()), static_cast<int32_t>(s.size()),
                                    U_FOLD_CASE_DEFAULT, &err);
  if (U_FAILURE(err)) return s;
  out.resize(static_cast<std::size_t>(len));
  return out;
}

std::vector<UChar32> code_points(const U16& s) {
  std::vector<UChar32> cps;
  cps.reserve(s.size());
  for (int32_t i = 0; i < static_cast<int32_t>(s.size());) {
    UChar32 c;
    U16_NEXT(s.data(), i, static_cast<int32_t>(s.size()), c);
    cps.push_back(c);
  }
  return cps;
}

void append(U16& s, UChar32 c) {
  if (c <= 0xFFFF) {
    s.push_back(static_cast<char16_t>(c));
  } else {
    s.push_back(static_cast<char16_t>(U16_LEAD(c)));
    s.push_back(static_cast<char16_t>(U16_TRAIL(c)));
  }
}

bool is_apostrophe(UChar32 c) {
  return c == '\'' || c == 0x2019 || c == 0x2018 || c == 0x02BC || c == 0x0060;
}
bool is_dash(UChar32 c) {
  return c == '-' || c == 0x2010 || c == 0x2011 || c == 0x2012 || c == 0x2013;
}
bool is_word_char(UChar32 c) {
  return u_isalnum(c) || u_charType(c) == U_NON_SPACING_MARK || u_charType(c) == U_COMBINING_SPACING_MARK;
}
bool is_punct(UChar32 c) {
  return c == '.' || c == ',' || c == ';' || c == ':' || c == '!' || c == '?' || c == '"' || c == 0x201C ||
         c == 0x201D || c == '(' || c == ')' || c == 0x2026 || c == 0xBF || c == 0xA1;
}

}  // namespace

NormalizedText normalize_text(std::string_view utf8) noexcept {
  NormalizedText result;
  try {
    U16 raw = from_utf8(utf8, &result.replaced);
    U16 cleaned;
    cleaned.reserve(raw.size());
    for (UChar32 c : code_points(raw)) {
      if (u_charType(c) == U_CONTROL_CHAR || c == 0x2028 || c == 0x2029 || (c >= 0x200B && c <= 0x200D) ||
          c == 0xFEFF) {
        if (c != ' ') ++result.controls;
        cleaned.push_back(u' ');
      } else {
        append(cleaned, c);
      }
    }
    // Tabs and newlines are controls too; don't count plain whitespace controls as anomalies.
    UErrorCode err = U_ZERO_ERROR;
    const UNormalizer2* nfc = unorm2_getNFCInstance(&err);
    U16 folded = fold_case(normalize(U_SUCCESS(err) ? nfc : nullptr, cleaned));
    // Folding can denormalise (rarely); renormalise.
    folded = normalize(U_SUCCESS(err) ? nfc : nullptr, folded);
    result.text = to_utf8(folded);
  } catch (...) {
    result.text.clear();
  }
  return result;
}

std::string matching_key(std::string_view normalized_utf8) {
  U16 s = from_utf8(normalized_utf8, nullptr);
  UErrorCode err = U_ZERO_ERROR;
  const UNormalizer2* nfd = unorm2_getNFDInstance(&err);
  s = normalize(U_SUCCESS(err) ? nfd : nullptr, s);
  U16 out;
  out.reserve(s.size());
  for (UChar32 c : code_points(s)) {
    if (u_charType(c) == U_NON_SPACING_MARK) continue;
    if (is_apostrophe(c)) c = '\'';
    if (is_dash(c)) c = '-';
    append(out, c);
  }
  return to_utf8(out);
}

std::vector<Token> tokenize(std::string_view normalized_utf8) {
  const std::vector<UChar32> cps = code_points(from_utf8(normalized_utf8, nullptr));
  std::vector<Token> tokens;
  auto push = [&](const U16& text, TokenKind kind) {
    Token t;
    t.text = to_utf8(text);
    t.key = kind == TokenKind::Word ? matching_key(t.text) : t.text;
    t.kind = kind;
    tokens.push_back(std::move(t));
  };
  const std::size_t n = cps.size();
  std::size_t i = 0;
  while (i < n) {
    const UChar32 c = cps[i];
    if (u_isUWhiteSpace(c) || c == ' ') {
      ++i;
      continue;
    }
    if (is_word_char(c)) {
      U16 word;
      std::size_t j = i;
      while (j < n) {
        const UChar32 d = cps[j];
        if (is_word_char(d)) {
          append(word, d);
          ++j;
        } else if ((is_apostrophe(d) || is_dash(d) || d == '.') && j + 1 < n && is_word_char(cps[j + 1]) &&
                   !word.empty()) {
          // "'s" possessive / contraction split off; other inner marks kept ("o'neil", "e-mail").
          if (is_apostrophe(d) && (cps[j + 1] == 's' || cps[j + 1] == 'd' || cps[j + 1] == 'm') &&
              (j + 2 >= n || !is_word_char(cps[j + 2])))
            break;
          if (d == '.' && !u_isdigit(cps[j + 1])) break;  // "101.5" stays, "end.next" splits
          append(word, is_apostrophe(d) ? UChar32('\'') : is_dash(d) ? UChar32('-') : d);
          ++j;
        } else {
          break;
        }
      }
      push(word, TokenKind::Word);
      i = j;
      continue;
    }
    if (is_apostrophe(c)) {
      // "'s", "'d", "'m" clitics, or a trailing plural possessive "s'".
      if (i + 1 < n && (cps[i + 1] == 's' || cps[i + 1] == 'd' || cps[i + 1] == 'm') &&
          (i + 2 >= n || !is_word_char(cps[i + 2])) && !tokens.empty() && tokens.back().kind == TokenKind::Word) {
        U16 clitic = u"'";
        append(clitic, cps[i + 1]);
        push(clitic, TokenKind::Word);
        i += 2;
        continue;
      }
      if (!tokens.empty() && tokens.back().kind == TokenKind::Word && !tokens.back().text.empty() &&
          tokens.back().text.back() == 's' && (i + 1 >= n || !is_word_char(cps[i + 1]))) {
        push(u"'s", TokenKind::Word);
        ++i;
        continue;
      }
      ++i;  // stray quote
      continue;
    }
    U16 one;
    append(one, c);
    push(one, is_punct(c) ? TokenKind::Punctuation : TokenKind::Symbol);
    ++i;
  }
  return tokens;
}

}  // namespace qaview::language
