#pragma once
/// @file
/// Wall-clock timing of a stage, for the timings results report (steady clock, seconds).

#include <chrono>

namespace qaview {

/// Measures wall-clock seconds since it was started (or restarted).
class Stopwatch {
public:
  Stopwatch() noexcept : start_(std::chrono::steady_clock::now()) {}
  /// Seconds since construction or the last restart().
  double seconds() const noexcept {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }
  /// Starts again from now; returns the seconds of the lap that ended.
  double restart() noexcept {
    const auto now = std::chrono::steady_clock::now();
    const double s = std::chrono::duration<double>(now - start_).count();
    start_ = now;
    return s;
  }

private:
  std::chrono::steady_clock::time_point start_;
};

}  // namespace qaview
