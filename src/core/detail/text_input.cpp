#include "core/detail/text_input.hpp"

#include <fstream>
#include <sstream>
#include <system_error>

#include "qaview/core/error.hpp"

namespace qaview::detail {

void require_regular_file(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw IoError(path.string(), "file not found");
  if (!std::filesystem::is_regular_file(path, ec)) throw IoError(path.string(), "not a regular file");
}

std::string read_text_file(const std::filesystem::path& path) {
  const std::string file = path.string();
  require_regular_file(path);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(file, "cannot open for reading");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw IoError(file, "read failed");
  return std::move(text).str();
}

YAML::Node parse_yaml(const std::string& text, const std::string& file) {
  const auto where = [](const YAML::Exception& e) {
    return "line " + std::to_string(e.mark.line + 1) + ", column " + std::to_string(e.mark.column + 1);
  };
  try {
    return YAML::Load(text);
  } catch (const YAML::DeepRecursion& e) {  // yaml-cpp 0.7 words it "bad file"
    throw FormatError(file, where(e), "invalid YAML: nested too deeply");
  } catch (const YAML::Exception& e) {
    throw FormatError(file, where(e), "invalid YAML: " + e.msg);
  }
}

YAML::Node load_yaml_file(const std::filesystem::path& path) {
  return parse_yaml(read_text_file(path), path.string());
}

}  // namespace qaview::detail
