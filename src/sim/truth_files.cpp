#include "qaview/sim/truth_files.hpp"

#include <string>

#include <nlohmann/json.hpp>

#include "core/detail/json_input.hpp"
#include "core/detail/text_input.hpp"
#include "qaview/core/error.hpp"
#include "qaview/sim/true_world.hpp"

namespace qaview::sim {

namespace fs = std::filesystem;
using nlohmann::json;

fs::path labels_named_by(const fs::path& truth_json) {
  const std::string text = qaview::detail::read_text_file(truth_json);
  const json j = qaview::detail::parse_json(text, truth_json.string());
  if (!j.is_object()) throw FormatError(truth_json.string(), "document", "must be a JSON object");
  const auto text_at = [&](const char* key) -> std::string {
    const auto it = j.find(key);
    if (it == j.end()) return {};
    if (!it->is_string()) throw FormatError(truth_json.string(), std::string("key '") + key + "'", "must be a string");
    return it->get<std::string>();
  };
  if (text_at("format") != "qaview-ground-truth")
    throw FormatError(truth_json.string(), "key 'format'", "must be \"qaview-ground-truth\"");
  if (const std::string frame = text_at("frame"); frame != "map")
    throw FormatError(truth_json.string(), "key 'frame'",
                      "must be \"map\" (the world's map frame), not \"" + frame + "\"");
  const std::string labels = text_at("labels");
  return labels.empty() ? fs::path{} : truth_json.parent_path() / labels;
}

TruthFiles resolve_truth(const TruthSources& sources, const fs::path& folder) {
  TruthFiles f;
  f.truth = sources.truth.empty() ? folder / "truth.bt" : sources.truth;
  if (!fs::is_regular_file(f.truth))
    throw IoError(f.truth.string(), sources.truth.empty() ? "no ground truth beside the world (give --truth)"
                                                          : "the ground truth does not exist or is not a regular file");
  f.truth_json = sources.truth_json;
  if (f.truth_json.empty()) {
    const fs::path beside = f.truth.parent_path() / "truth.json";
    if (fs::is_regular_file(beside)) f.truth_json = beside;
  }
  f.labels = sources.labels;
  if (f.labels.empty() && !f.truth_json.empty())
    f.labels = labels_named_by(f.truth_json);
  else if (!f.truth_json.empty())
    (void)labels_named_by(f.truth_json);  // still check its format
  if (f.labels.empty()) {
    const fs::path sidecar = TrueWorld::sidecar_labels_path(f.truth);
    if (fs::is_regular_file(sidecar)) f.labels = sidecar;
  }
  return f;
}

}  // namespace qaview::sim
