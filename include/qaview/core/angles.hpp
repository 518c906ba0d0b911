#pragma once
/// @file
/// Angle units and wrapping (radians are the library's unit; degrees appear only in options).

#include <cmath>
#include <numbers>

namespace qaview {

/// Radians per degree.
inline constexpr double kRadiansPerDegree = std::numbers::pi / 180.0;

/// `degrees` in radians.
constexpr double radians(double degrees) noexcept {
  return degrees * kRadiansPerDegree;
}

/// `a` (radians) wrapped into [-π, π).
inline double wrap_pi(double a) noexcept {
  a = std::fmod(a + std::numbers::pi, 2 * std::numbers::pi);
  if (a < 0) a += 2 * std::numbers::pi;
  return a - std::numbers::pi;
}

}  // namespace qaview
