#pragma once
/// @file
/// Small text helpers shared by the library and its tools.

#include <ios>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

namespace qaview {

/// `x` with `digits` digits after the point: fixed_digits(0.0912, 3) == "0.091".
inline std::string fixed_digits(double x, int digits) {
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(digits);
  s << x;
  return s.str();
}

/// `x` to `digits` significant digits: significant(0.2512, 3) == "0.251", significant(12.0, 3) == "12".
inline std::string significant(double x, int digits) {
  std::ostringstream s;
  s.precision(digits);
  s << x;
  return s.str();
}

/// The items joined by `separator`: join({"a", "b"}, ", ") == "a, b".
inline std::string join(const std::vector<std::string>& items, std::string_view separator = " ") {
  std::string out;
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (i > 0) out += separator;
    out += items[i];
  }
  return out;
}

/// `text` in single quotes, as messages show a value: in_quotes("a b") == "'a b'". Control bytes
/// (C0 codes and DEL) are shown as `\xNN`, so that a value with a NUL or a newline in it neither
/// cuts a message short (what() is a C string) nor breaks its line.
inline std::string in_quotes(std::string_view text) {
  constexpr char kHex[] = "0123456789abcdef";
  std::string out;
  out.reserve(text.size() + 2);
  out += '\'';
  for (const char c : text) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u == 0x7f)
      out.append("\\x").append(1, kHex[u >> 4]).append(1, kHex[u & 0xf]);
    else
      out += c;
  }
  out += '\'';
  return out;
}

/// `text` with the ASCII letters A-Z in lower case (other bytes unchanged, whatever the locale's
/// rules for them): for case-insensitive names and file extensions.
inline std::string ascii_lower(std::string_view text) {
  std::string out(text);
  for (char& c : out)
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  return out;
}

/// True when `text` is well-formed UTF-8 (no overlong forms, surrogates or code points above
/// U+10FFFF): names that end up in JSON or YAML output are checked with it before the work.
inline bool is_utf8(std::string_view text) {
  std::size_t i = 0;
  const std::size_t n = text.size();
  while (i < n) {
    const auto c = static_cast<unsigned char>(text[i]);
    std::size_t len = 0;
    unsigned min = 0, cp = 0;
    if (c < 0x80) {
      ++i;
      continue;
    } else if ((c & 0xE0) == 0xC0) {
      len = 2, min = 0x80, cp = c & 0x1Fu;
    } else if ((c & 0xF0) == 0xE0) {
      len = 3, min = 0x800, cp = c & 0x0Fu;
    } else if ((c & 0xF8) == 0xF0) {
      len = 4, min = 0x10000, cp = c & 0x07u;
    } else {
      return false;
    }
    if (i + len > n) return false;
    for (std::size_t k = 1; k < len; ++k) {
      const auto d = static_cast<unsigned char>(text[i + k]);
      if ((d & 0xC0) != 0x80) return false;
      cp = (cp << 6) | (d & 0x3Fu);
    }
    if (cp < min || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) return false;
    i += len;
  }
  return true;
}

}  // namespace qaview
