#pragma once
// Private: the naming rules of label classes and instances, shared by the builder and the
// `.labels` parser so that whatever one accepts the other does too.

#include <string>
#include <string_view>

namespace qaview::sim::detail {

/// Empty when `name` may name a class (non-empty; letters, digits, `_`, `-`, `.` only), else why.
inline std::string class_name_problem(std::string_view name) {
  if (name.empty()) return "a class name must not be empty";
  for (const char c : name) {
    const bool ok =
        (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-' || c == '.';
    if (!ok) return "a class name may hold only letters, digits, '_', '-' and '.'";
  }
  return {};
}

/// Empty when `name` may name an instance (non-empty, no control characters, no white space at
/// either end), else why.
inline std::string instance_name_problem(std::string_view name) {
  if (name.empty()) return "an instance name must not be empty";
  for (const char c : name)
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) return "an instance name must not hold control characters";
  if (name.front() == ' ' || name.back() == ' ') return "an instance name must not start or end with a space";
  return {};
}

}  // namespace qaview::sim::detail
