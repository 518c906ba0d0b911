#include "qaview/core/validation.hpp"

#include "qaview/core/error.hpp"

namespace qaview {

void throw_if_invalid(const Validation& v, std::string_view owner) {
  if (!v) return;
  throw InvalidArgument(owner.empty() ? v->field : std::string(owner) + "::" + v->field, v->reason);
}

}  // namespace qaview
