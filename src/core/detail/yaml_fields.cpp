#include "core/detail/yaml_fields.hpp"

#include <charconv>
#include <cmath>
#include <set>

#include "qaview/core/error.hpp"

namespace qaview::detail {

std::string key_where(std::string_view key) {
  return "key '" + std::string(key) + "'";
}

std::string describe(const YAML::Node& node) {
  if (!node.IsDefined() || node.IsNull()) return "null";
  if (node.IsScalar()) return "'" + node.Scalar() + "'";
  if (node.IsSequence()) return "a sequence";
  return "a mapping";
}

void YamlFields::fail(const std::string& where, const std::string& what) const {
  throw FormatError(file_, where, what);
}

std::vector<std::pair<std::string, YAML::Node>> YamlFields::entries(const YAML::Node& map, const std::string& where,
                                                                    const std::string& key_prefix) const {
  std::vector<std::pair<std::string, YAML::Node>> out;
  std::set<std::string> seen;
  for (const auto& entry : map) {
    if (!entry.first.IsScalar()) fail(where, "keys must be plain names");
    std::string key = entry.first.Scalar();
    if (!seen.insert(key).second) fail(key_where(key_prefix + key), "given twice");
    out.emplace_back(std::move(key), entry.second);
  }
  return out;
}

YAML::Node YamlFields::required(const YAML::Node& parent, std::string_view key, const std::string& where) const {
  YAML::Node node = parent[std::string(key)];
  if (!node.IsDefined()) fail(where, "missing");
  return node;
}

double YamlFields::number(const YAML::Node& node, const std::string& where) const {
  double v = 0;
  bool ok = node.IsScalar();
  if (ok) {
    try {
      v = node.as<double>();
    } catch (const YAML::Exception&) {
      ok = false;
    }
  }
  if (!ok) fail(where, "must be a number (got " + describe(node) + ")");
  if (!std::isfinite(v)) fail(where, "must be finite (got " + describe(node) + ")");
  return v;
}

std::int64_t YamlFields::integer(const YAML::Node& node, const std::string& where, std::int64_t lo,
                                 std::int64_t hi) const {
  const std::string range = "[" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  if (!node.IsScalar()) fail(where, "must be an integer (got " + describe(node) + ")");
  const std::string& s = node.Scalar();
  std::int64_t v = 0;
  const char* first = s.data() + (!s.empty() && s.front() == '+' ? 1 : 0);
  const auto [end, ec] = std::from_chars(first, s.data() + s.size(), v);
  if (ec == std::errc::result_out_of_range) fail(where, "must be in " + range + " (got " + describe(node) + ")");
  if (ec != std::errc() || end != s.data() + s.size()) {
    // Integral floats ("3.0", "1e3") are integers too, as far as a double holds them exactly.
    double d = 0;
    try {
      d = node.as<double>();
    } catch (const YAML::Exception&) {
      fail(where, "must be an integer (got " + describe(node) + ")");
    }
    if (!std::isfinite(d) || d != std::floor(d)) fail(where, "must be an integer (got " + describe(node) + ")");
    if (d < static_cast<double>(lo) || d > static_cast<double>(hi))
      fail(where, "must be in " + range + " (got " + describe(node) + ")");
    v = static_cast<std::int64_t>(d);
  }
  if (v < lo || v > hi) fail(where, "must be in " + range + " (got " + describe(node) + ")");
  return v;
}

std::string YamlFields::text(const YAML::Node& node, const std::string& where) const {
  if (!node.IsScalar()) fail(where, "must be a scalar (got " + describe(node) + ")");
  return node.Scalar();
}

}  // namespace qaview::detail
