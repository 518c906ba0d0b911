#pragma once
/// @file
/// What each voxel of a true world IS: a class (wall, floor, door, desk, person, stapler ...) and
/// an instance (`door_cse101`, `Michael Chung`, `stapler_printer_room`) per occupied voxel, kept
/// as runs along z columns, and the sidecar file (`truth.labels`) that stores them beside a
/// true `.bt`. Format: docs/formats/truth-labels.md.
///
/// Voxels are named by their finest-resolution OctoMap keys (depth 16): key k on an axis covers
/// [(k − 32768)·res, (k − 32768 + 1)·res) metres, so the labels line up with the octree they
/// describe without any floating-point conversion.

#include <array>
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include <octomap/OcTreeKey.h>

namespace qaview::sim {

/// Index into TruthLabels::classes(); 0 is `unlabelled`.
using ClassId = std::uint16_t;
/// Index into TruthLabels::instances(); 0 is the unlabelled non-instance.
using InstanceId = std::uint32_t;

/// One labelled thing: a name unique among the instances, and its class.
struct LabelInstance {
  std::string name;      ///< e.g. `door_cse101`, `Michael Chung`; empty only for instance 0
  ClassId class_id = 0;  ///< its class
  friend bool operator==(const LabelInstance&, const LabelInstance&) = default;
};

/// Voxels z0 .. z1 − 1 of one column belong to `instance`.
struct LabelRun {
  std::uint32_t z0 = 0;  ///< first z key
  std::uint32_t z1 = 0;  ///< one past the last z key (z0 < z1 <= 65536)
  InstanceId instance = 0;
  friend bool operator==(const LabelRun&, const LabelRun&) = default;
};

/// The labels of a true world: immutable once built (TruthLabelsBuilder), loaded or parsed.
/// Lookups are O(runs in the column) and thread-safe.
class TruthLabels {
public:
  /// Labels with no voxel, only the `unlabelled` class and instance.
  explicit TruthLabels(double resolution = 0.05);

  /// Voxel side, metres (that of the octree the labels describe).
  double resolution() const noexcept { return resolution_; }
  /// Class names; classes()[0] == "unlabelled".
  const std::vector<std::string>& classes() const noexcept { return classes_; }
  /// Instances; instances()[0] is the unlabelled one (empty name, class 0).
  const std::vector<LabelInstance>& instances() const noexcept { return instances_; }
  /// The class with this name, if any.
  std::optional<ClassId> find_class(std::string_view name) const;
  /// The instance with this name, if any.
  std::optional<InstanceId> find_instance(std::string_view name) const;
  /// Class name of an instance ("unlabelled" for 0 or an id out of range).
  const std::string& class_name_of(InstanceId id) const noexcept;

  /// The instance of the voxel with this key (0 when unlabelled).
  InstanceId instance_at(const octomap::OcTreeKey& key) const noexcept;
  /// The class of the voxel with this key (0 when unlabelled).
  ClassId class_at(const octomap::OcTreeKey& key) const noexcept { return instances_[instance_at(key)].class_id; }
  /// The labelled runs of column (kx, ky), bottom first (empty when none).
  std::span<const LabelRun> column(std::uint16_t kx, std::uint16_t ky) const noexcept;
  /// Number of labelled voxels.
  std::size_t labelled_voxels() const noexcept;
  /// Labelled voxels per instance (index = InstanceId; entry 0 is 0).
  std::vector<std::size_t> voxels_per_instance() const;

  /// The labels as the text of a `.labels` file (docs/formats/truth-labels.md).
  std::string format() const;
  /// Writes format() to `path` atomically. Throws IoError.
  void save(const std::filesystem::path& path) const;
  /// Parses the text of a `.labels` file; `source` names it in errors. Throws FormatError
  /// (source, `line N: field`, what) for anything malformed: another header or version, a bad
  /// number, an id out of order or range, a duplicate name, runs that overlap or leave the key
  /// range, a row whose repeats do not add up to the grid's width, a missing `end`.
  static TruthLabels parse(std::string_view text, const std::string& source = "<labels>");
  /// Loads a `.labels` file. Throws IoError when it cannot be read, FormatError as parse().
  static TruthLabels load(const std::filesystem::path& path);

  friend bool operator==(const TruthLabels&, const TruthLabels&) = default;

private:
  friend class TruthLabelsBuilder;

  double resolution_;
  std::vector<std::string> classes_;
  std::vector<LabelInstance> instances_;
  // Columns kx0 .. kx0 + nx − 1 by ky0 .. ky0 + ny − 1; each names a profile (its runs).
  std::uint32_t kx0_ = 0, ky0_ = 0, nx_ = 0, ny_ = 0;
  std::vector<std::uint32_t> column_profile_;  // row-major, ky0 first; 0 = no runs
  std::vector<std::uint32_t> profile_start_;   // runs of profile p: [start[p], start[p + 1])
  std::vector<LabelRun> runs_;
};

/// The per-pixel labels of an image (a colour camera's, or a depth camera's): what the pixel's
/// ray hit (0 = nothing or unlabelled).
struct LabelImage {
  int width = 0;
  int height = 0;
  std::vector<InstanceId> instance;  ///< row-major, top row first
  std::vector<ClassId> class_id;     ///< row-major, top row first

  /// Pixels showing `id`.
  std::size_t count(InstanceId id) const;
  /// Pixels per instance shown (instance 0 = no surface or unlabelled), sorted by id.
  std::map<InstanceId, std::size_t> counts() const;
};

/// How a painted box treats voxels that already have a label.
enum class Paint {
  Over,   ///< replaces their labels (a later, more specific annotation)
  Under,  ///< labels only voxels that have none yet
};

/// Builds TruthLabels from boxes painted in order (later boxes win, unless painted Under) and
/// single voxels erased (space the true world frees).
class TruthLabelsBuilder {
public:
  explicit TruthLabelsBuilder(double resolution = 0.05);
  /// The id of class `name`, added when new. Names are non-empty and hold no white space or
  /// control characters (InvalidArgument).
  ClassId add_class(std::string_view name);
  /// Adds an instance of class `class_name` (added when new). Throws InvalidArgument for an empty
  /// or duplicate name, one with control characters or surrounding white space.
  InstanceId add_instance(std::string name, std::string_view class_name);
  /// The instance with this name, if added.
  std::optional<InstanceId> find_instance(std::string_view name) const;
  /// Labels the voxels with keys min .. max − 1 (per axis; max <= 65536) as `instance`. An empty
  /// box does nothing. Throws InvalidArgument for an unknown instance or 0.
  void paint(const std::array<std::uint32_t, 3>& min, const std::array<std::uint32_t, 3>& max, InstanceId instance,
             Paint mode = Paint::Over);
  /// Removes the label of one voxel (applied in order with the paints).
  void erase(const octomap::OcTreeKey& key);
  /// The labels. The builder can be used again afterwards.
  TruthLabels build() const;

private:
  struct Op {
    std::array<std::uint32_t, 3> min, max;
    InstanceId instance;  // 0 = erase
    Paint mode;
  };
  TruthLabels base_;  // resolution, classes, instances
  std::unordered_map<std::string, InstanceId> instance_ids_;
  std::vector<Op> ops_;
};

}  // namespace qaview::sim
