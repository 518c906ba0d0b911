#pragma once
// The argument checks every ray caster's cast() and cast_from() make (private).

#include <cstddef>

namespace qaview::visibility::detail {

/// Throws InvalidArgument unless there is one hit per ray (`hits` == `rays`) and the range is
/// > 0 metres.
void check_cast_arguments(std::size_t rays, std::size_t hits, double max_range_m);

}  // namespace qaview::visibility::detail
