#pragma once
/// @file
/// Optional progress reporting and cancellation for long computations.
/// The library never prints: a caller that wants a progress bar passes a
/// callback; a caller that wants to stop early sets the cancel flag.

#include <atomic>
#include <functional>
#include <string_view>

namespace qaview {

/// Progress hooks passed to long-running functions. Both members are optional;
/// a default-constructed Progress does nothing.
struct Progress {
  /// Called with the stage name and the fraction done in [0, 1].
  /// Called from the thread that runs the computation, at most a few hundred times.
  std::function<void(std::string_view stage, double fraction)> report;
  /// When set and true, the computation stops and throws qaview::Cancelled.
  const std::atomic<bool>* cancel = nullptr;

  /// Forwards to `report` when set.
  void operator()(std::string_view stage, double fraction) const {
    if (report) report(stage, fraction);
  }
  /// True when cancellation was requested.
  bool cancelled() const noexcept { return cancel != nullptr && cancel->load(std::memory_order_relaxed); }
  /// Throws qaview::Cancelled when cancellation was requested.
  void throw_if_cancelled() const;
};

}  // namespace qaview
