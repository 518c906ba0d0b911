#pragma once
/// @file
/// The outcome of an options struct's validate(): empty when valid, else the field at fault and
/// why, so that callers can name the field in their own terms (an option `--burn-in`, a YAML key
/// `burn_in`, a parameter `GibbsOptions::burn_in`) without re-splitting a message.

#include <optional>
#include <string>
#include <string_view>

namespace qaview {

/// Why a value is invalid: the field at fault and the reason.
struct Invalid {
  std::string field;   ///< e.g. `sweeps`, or `gibbs.burn_in` for a nested struct's field
  std::string reason;  ///< e.g. `must be > 0 (got -1)`
  /// `field: reason`.
  std::string message() const { return field + ": " + reason; }
  friend bool operator==(const Invalid&, const Invalid&) = default;
};

/// What validate() returns: std::nullopt when valid.
using Validation = std::optional<Invalid>;

/// A Validation saying that `field` is invalid because of `reason`.
inline Validation invalid(std::string field, std::string reason) {
  return Invalid{std::move(field), std::move(reason)};
}

/// A nested struct's validation with its field prefixed: nested("gibbs", v) names `gibbs.sweeps`.
inline Validation nested(std::string_view prefix, Validation v) {
  if (v) v->field = std::string(prefix) + "." + v->field;
  return v;
}

/// Throws InvalidArgument(`owner::field`, reason) when `v` holds a reason, e.g.
/// `GibbsOptions::sweeps: must be > 0 (got 0)`. An empty owner names the field alone.
void throw_if_invalid(const Validation& v, std::string_view owner);

}  // namespace qaview
