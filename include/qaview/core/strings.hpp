#pragma once
/// @file
/// Small text helpers shared by the library and its tools.

#include <string>
#include <string_view>
#include <vector>

namespace qaview {

/// The items joined by `separator`: join({"a", "b"}, ", ") == "a, b".
inline std::string join(const std::vector<std::string>& items, std::string_view separator = " ") {
  std::string out;
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (i > 0) out += separator;
    out += items[i];
  }
  return out;
}

/// `text` in single quotes, as messages show a value: in_quotes("a b") == "'a b'".
inline std::string in_quotes(std::string_view text) {
  std::string out;
  out.reserve(text.size() + 2);
  out.append(1, '\'').append(text).append(1, '\'');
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

}  // namespace qaview
