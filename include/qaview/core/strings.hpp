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

}  // namespace qaview
