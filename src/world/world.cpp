#include "qaview/world/world.hpp"

#include <yaml-cpp/yaml.h>

#include <fstream>
#include <limits>
#include <set>
#include <sstream>
#include <string>
#include <system_error>
#include <utility>
#include <variant>
#include <vector>

#include "core/detail/text_input.hpp"
#include "core/detail/yaml_fields.hpp"
#include "qaview/core/error.hpp"

namespace qaview::world {
namespace {

namespace fs = std::filesystem;
using detail::key_where;

constexpr const char* kTopKeys = "map, semantics, knowledge, octomap, topomap, camera, robot";

/// One numeric field of a parameter struct, by name.
template <class Params>
struct ParamField {
  const char* name;
  std::variant<double Params::*, int Params::*> member;
};

const std::vector<ParamField<CameraParameters>>& camera_fields() {
  static const std::vector<ParamField<CameraParameters>> fields = {
      {"height_m", &CameraParameters::height_m},   {"hfov_deg", &CameraParameters::hfov_deg},
      {"vfov_deg", &CameraParameters::vfov_deg},   {"rays_h", &CameraParameters::rays_h},
      {"rays_v", &CameraParameters::rays_v},       {"max_range_m", &CameraParameters::max_range_m},
      {"pitch_deg", &CameraParameters::pitch_deg}, {"yaws", &CameraParameters::yaws},
  };
  return fields;
}

const std::vector<ParamField<RobotParameters>>& robot_fields() {
  static const std::vector<ParamField<RobotParameters>> fields = {{"radius_m", &RobotParameters::radius_m}};
  return fields;
}

/// Reads `section: {field: number, ...}` into `params` and validates it.
template <class Params>
void read_parameters(const YAML::Node& node, const std::string& section, const std::vector<ParamField<Params>>& fields,
                     Params& params, const detail::YamlFields& r) {
  if (node.IsNull()) return;  // `camera:` alone keeps the defaults
  if (!node.IsMap())
    r.fail(key_where(section), "must be a mapping of parameters, e.g. {" + std::string(fields.front().name) + ": ...}");
  for (const auto& [key, value] : r.entries(node, key_where(section), section + ".")) {
    const std::string where = key_where(section + "." + key);
    const ParamField<Params>* field = nullptr;
    std::string expected;
    for (const auto& f : fields) {
      if (key == f.name) field = &f;
      expected += (expected.empty() ? "" : ", ") + std::string(f.name);
    }
    if (!field) r.fail(where, "unknown key (expected one of " + expected + ")");
    if (std::holds_alternative<int Params::*>(field->member))
      params.*std::get<int Params::*>(field->member) =
          static_cast<int>(r.integer(value, where, std::numeric_limits<int>::min(), std::numeric_limits<int>::max()));
    else
      params.*std::get<double Params::*>(field->member) = r.number(value, where);
  }
  if (const Validation why = params.validate()) r.fail(key_where(section + "." + why->field), why->reason);
}

/// A path value, resolved against the manifest's folder.
fs::path read_path(const YAML::Node& value, const std::string& key, const fs::path& base, const std::string& file) {
  if (!value.IsScalar() || value.Scalar().empty())
    throw FormatError(file, key_where(key), "must be a path (relative to the manifest's folder)");
  const fs::path p(value.Scalar());
  return (p.is_absolute() ? p : base / p).lexically_normal();
}

}  // namespace

WorldManifest load_world_manifest(const std::filesystem::path& path) {
  const std::string file = path.string();
  const detail::YamlFields r(file);
  const YAML::Node root = qaview::detail::load_yaml_file(path);
  if (!root.IsMap()) throw FormatError(file, "document", std::string("must be a mapping with the keys ") + kTopKeys);
  const fs::path base = fs::absolute(path).parent_path();

  WorldManifest manifest;
  bool has_map = false, has_semantics = false, has_knowledge = false;
  for (const auto& [key, value] : r.entries(root, "document")) {
    if (key == "map") {
      manifest.map = read_path(value, key, base, file);
      has_map = true;
    } else if (key == "semantics") {
      manifest.semantics = read_path(value, key, base, file);
      has_semantics = true;
    } else if (key == "knowledge") {
      manifest.knowledge = read_path(value, key, base, file);
      has_knowledge = true;
    } else if (key == "octomap") {
      if (!value.IsNull()) manifest.octomap = read_path(value, key, base, file);
    } else if (key == "topomap") {
      if (!value.IsNull()) manifest.topomap = read_path(value, key, base, file);
    } else if (key == "camera") {
      read_parameters(value, key, camera_fields(), manifest.camera, r);
    } else if (key == "robot") {
      read_parameters(value, key, robot_fields(), manifest.robot, r);
    } else {
      throw FormatError(file, key_where(key), std::string("unknown key (expected one of ") + kTopKeys + ")");
    }
  }
  if (!has_map) throw FormatError(file, key_where("map"), "missing (required: the map_server YAML of M2D)");
  if (!has_semantics) throw FormatError(file, key_where("semantics"), "missing (required: the GeoJSON of MS)");
  if (!has_knowledge) throw FormatError(file, key_where("knowledge"), "missing (required: the knowledge base D)");
  return manifest;
}

std::vector<std::filesystem::path> world_files(const std::filesystem::path& manifest_path) {
  const WorldManifest m = load_world_manifest(manifest_path);
  std::vector<std::filesystem::path> files{manifest_path};
  for (auto& f : occupancy_map_files(m.map)) files.push_back(std::move(f));
  files.push_back(m.semantics);
  files.push_back(m.knowledge);
  if (m.octomap) files.push_back(*m.octomap);
  if (m.topomap) files.push_back(*m.topomap);
  return files;
}

World load_world(const std::filesystem::path& manifest_path) {
  WorldManifest manifest = load_world_manifest(manifest_path);
  OccupancyMap map = load_occupancy_map(manifest.map);
  SemanticMap semantics = load_semantic_map(manifest.semantics);
  check_inside(semantics, map.geometry(), manifest.semantics.string());
  KnowledgeBase knowledge = KnowledgeBase::open(manifest.knowledge);
  return World{std::move(manifest), std::move(map), std::move(semantics), std::move(knowledge)};
}

}  // namespace qaview::world
