#include "qaview/core/progress.hpp"

#include "qaview/core/error.hpp"

namespace qaview {

void Progress::throw_if_cancelled() const {
  if (cancelled()) throw Cancelled();
}

}  // namespace qaview
