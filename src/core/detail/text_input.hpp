#pragma once
// Private input helpers shared by the loaders: reading a whole text file and parsing YAML, with
// the library's typed errors (IoError for the file, FormatError naming the line for the syntax).

#include <yaml-cpp/depthguard.h>
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <string>

namespace qaview::detail {

/// Throws IoError naming the file when `path` is missing or not a regular file.
void require_regular_file(const std::filesystem::path& path);

/// The whole file as bytes. Throws IoError naming the file when it is missing, not a regular
/// file, or unreadable.
std::string read_text_file(const std::filesystem::path& path);

/// Parses YAML text. Syntax errors (and yaml-cpp's depth guard against deep nesting) become
/// FormatError(file, "line L, column C", "invalid YAML: ...").
YAML::Node parse_yaml(const std::string& text, const std::string& file);

/// read_text_file() then parse_yaml().
YAML::Node load_yaml_file(const std::filesystem::path& path);

}  // namespace qaview::detail
