#pragma once
// Turning an options struct's validate() reason ("Struct::field: what") into InvalidArgument.

#include <string>

#include "qaview/core/error.hpp"

namespace qaview::topology::detail {

/// Throws InvalidArgument(parameter, what) for a non-empty reason of the form "parameter: what".
inline void throw_if_invalid(const std::string& why) {
  if (why.empty()) return;
  const auto sep = why.find(": ");
  if (sep == std::string::npos) throw InvalidArgument("options", why);
  throw InvalidArgument(why.substr(0, sep), why.substr(sep + 2));
}

}  // namespace qaview::topology::detail
