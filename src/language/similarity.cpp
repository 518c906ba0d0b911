#include "qaview/language/similarity.hpp"

#include <algorithm>

#include "language/detail/name_similarity.hpp"

namespace qaview::language {

std::size_t edit_distance(std::string_view a, std::string_view b) {
  return detail::osa_distance(detail::decode_utf8(a), detail::decode_utf8(b));
}

double string_similarity(std::string_view a, std::string_view b) {
  const std::u32string x = detail::decode_utf8(a);
  const std::u32string y = detail::decode_utf8(b);
  const std::size_t longest = std::max(x.size(), y.size());
  if (longest == 0) return 1.0;
  return 1.0 - static_cast<double>(detail::osa_distance(x, y)) / static_cast<double>(longest);
}

}  // namespace qaview::language
