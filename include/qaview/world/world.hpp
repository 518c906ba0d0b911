#pragma once
/// @file
/// The world manifest `world.yaml` and the loaded world W (+ M3D).
///
/// The manifest names the files of M2D, MS and D (required), of M3D and the topological map
/// (optional), and the camera and robot parameters (each optional, defaulting to the paper's
/// values); relative paths are relative to the manifest's folder. Format:
/// docs/formats/world-manifest.md.

#include <filesystem>
#include <optional>
#include <vector>

#include "qaview/world/camera.hpp"
#include "qaview/world/knowledge_base.hpp"
#include "qaview/world/occupancy_map.hpp"
#include "qaview/world/semantic_map.hpp"
#include "qaview/world/voxel_map.hpp"

namespace qaview::world {

/// The parsed manifest: absolute paths and parameters.
struct WorldManifest {
  std::filesystem::path map;
  std::filesystem::path semantics;
  std::filesystem::path knowledge;
  std::optional<std::filesystem::path> octomap;
  std::optional<std::filesystem::path> topomap;
  CameraParameters camera;
  RobotParameters robot;
};

/// Reads a manifest and resolves its paths (to absolute, lexically normal paths; the files are
/// not opened). Throws IoError when the manifest cannot be read, and FormatError naming the
/// manifest and the key at fault, e.g. `key 'camera.hfov_deg'`: invalid YAML (at `line L,
/// column C`), a missing required key, an unknown or repeated key, a value of the wrong type,
/// camera or robot values that CameraParameters / RobotParameters::validate() refuse.
WorldManifest load_world_manifest(const std::filesystem::path& path);

/// The loaded static world W = (M2D, MS, D) with its parameters.
struct World {
  WorldManifest manifest;
  OccupancyMap map;
  SemanticMap semantics;
  KnowledgeBase knowledge;
};

/// Loads the manifest and everything it names except the octomap and topomap:
/// load_occupancy_map(), load_semantic_map() followed by check_inside() against the map, and
/// KnowledgeBase::open(). Each part's errors name its own file; nothing is half-loaded.
World load_world(const std::filesystem::path& manifest_path);

/// Every file a world reads: the manifest, the map YAML and its image, the semantic map, the
/// knowledge base, and the octomap and topomap when set. Reads the manifest and the map YAML
/// (with their errors), nothing else. For a tool's output policy (qaview::OutputSet::add_inputs).
std::vector<std::filesystem::path> world_files(const std::filesystem::path& manifest_path);

}  // namespace qaview::world
