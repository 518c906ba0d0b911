#pragma once
// Private: typed fields out of YAML nodes with one wording for the loaders (map YAML, world
// manifest, Gibbs parameters, topological map; the region YAML still words its own):
// FormatError(file, where, what), where `where` is the caller's name of the place
// (`key 'resolution'`, `places[3].views[0].x`).

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace qaview::detail {

/// `key 'name'`.
std::string key_where(std::string_view key);

/// A node for messages: `'text'` for a scalar, else `a sequence`, `a mapping` or `null`.
std::string describe(const YAML::Node& node);

/// Reads the fields of one file.
class YamlFields {
public:
  explicit YamlFields(std::string file) : file_(std::move(file)) {}
  const std::string& file() const noexcept { return file_; }

  /// Throws FormatError(file, where, what).
  [[noreturn]] void fail(const std::string& where, const std::string& what) const;

  /// The entries of a mapping in document order (yaml-cpp keeps repeated keys; they are an error
  /// here: `<key_prefix>key` given twice). Non-scalar keys are an error at `where`.
  std::vector<std::pair<std::string, YAML::Node>> entries(const YAML::Node& map, const std::string& where,
                                                          const std::string& key_prefix = {}) const;
  /// `parent[key]`, or `missing` at `where`.
  YAML::Node required(const YAML::Node& parent, std::string_view key, const std::string& where) const;

  /// A finite number: `must be a number (got 'x')`, `must be finite (got '.inf')`.
  double number(const YAML::Node& node, const std::string& where) const;
  /// An integer in [lo, hi]: `must be an integer (got '1.5')`, `must be in [lo, hi] (got 'x')`.
  std::int64_t integer(const YAML::Node& node, const std::string& where, std::int64_t lo, std::int64_t hi) const;
  /// A scalar's text: `must be a scalar (got a mapping)`.
  std::string text(const YAML::Node& node, const std::string& where) const;

private:
  std::string file_;
};

}  // namespace qaview::detail
