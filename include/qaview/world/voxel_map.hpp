#pragma once
/// @file
/// M3D: the dynamic 3D map, a thin wrapper over octomap::OcTree (0.05 m by default).

#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include <Eigen/Core>
#include <octomap/OcTree.h>

namespace qaview::world {

/// What is known about a point of space.
enum class VoxelState { Free, Occupied, Unknown };

/// An axis-aligned box in map-frame metres; empty when min > max on any axis.
struct Box3 {
  Eigen::Vector3d min{1, 1, 1};
  Eigen::Vector3d max{0, 0, 0};
  bool empty() const noexcept { return (min.array() > max.array()).any(); }
  /// Grows the box to contain `p`.
  void extend(const Eigen::Vector3d& p) noexcept;
  /// Grows the box to contain `other`.
  void extend(const Box3& other) noexcept;
  /// True when the boxes overlap (closed intervals).
  bool intersects(const Box3& other) const noexcept;
};

/// What an update changed.
struct VoxelUpdate {
  /// Bounding box (map frame, voxel bounds) of every voxel whose classified state
  /// (free / occupied / unknown) changed. Empty when nothing changed.
  Box3 changed;
  std::size_t voxels_changed = 0;  ///< number of voxels whose state changed
};

/// The 3D occupancy map. Move-only; owns its octree.
class VoxelMap {
public:
  /// An empty map (everything unknown) with the given resolution in metres.
  explicit VoxelMap(double resolution = 0.05);
  /// Takes ownership of an existing octree.
  explicit VoxelMap(std::unique_ptr<octomap::OcTree> tree);
  VoxelMap(VoxelMap&&) noexcept;
  VoxelMap& operator=(VoxelMap&&) noexcept;
  ~VoxelMap();

  /// Loads a `.bt` (binary) or `.ot` (full) OctoMap file. Throws IoError for an unreadable
  /// file and FormatError for a file that is not an OcTree (e.g. a ColorOcTree or garbage).
  static VoxelMap load(const std::filesystem::path& path);
  /// Saves as `.bt` or `.ot` depending on the extension, atomically.
  void save(const std::filesystem::path& path) const;

  double resolution() const noexcept;
  /// State of the voxel that contains `p` (map frame, metres).
  VoxelState state(const Eigen::Vector3d& p) const;
  /// Marks the voxel containing `p` occupied (or free) with a maximal-confidence update.
  void set_occupied(const Eigen::Vector3d& p, bool occupied = true);
  /// Inserts a depth point cloud (map-frame points) seen from `sensor_origin`: free space along
  /// each ray, occupied at the end point; points farther than `max_range` (metres, < 0 = no limit)
  /// only clear space up to the range. Returns what changed.
  VoxelUpdate insert_point_cloud(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& sensor_origin,
                                 double max_range = -1.0);
  /// Calls `f(key, centre)` for every occupied leaf voxel, at the finest resolution
  /// (coarser pruned leaves are expanded into their voxels).
  void for_each_occupied(const std::function<void(const octomap::OcTreeKey&, const Eigen::Vector3d&)>& f) const;
  /// Number of occupied voxels at the finest resolution.
  std::size_t occupied_count() const;
  /// Bounding box of the known (stored) voxels; empty for an empty map.
  Box3 bounds() const;

  /// The octree, for algorithms that need it directly (ray casting).
  const octomap::OcTree& octree() const noexcept { return *tree_; }
  octomap::OcTree& octree() noexcept { return *tree_; }

private:
  std::unique_ptr<octomap::OcTree> tree_;
};

}  // namespace qaview::world
