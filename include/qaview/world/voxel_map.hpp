#pragma once
/// @file
/// M3D: the dynamic 3D map, a thin wrapper over octomap::OcTree (0.05 m by default).

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <octomap/OcTree.h>
#include <Eigen/Core>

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

/// An inclusive range of finest-resolution octree keys on each axis.
struct KeyRange {
  octomap::OcTreeKey lo, hi;
};

/// The keys (at `resolution`, the octree's 16 levels) of the voxels whose centres lie in `box`
/// (closed); std::nullopt when no centre does, or the box is empty or not finite.
std::optional<KeyRange> keys_with_centres_in(const Box3& box, double resolution) noexcept;

/// Strict weak ordering of octree keys: by x, then y, then z. Voxels of one vertical column are
/// therefore adjacent and ordered bottom to top. Used to sort sparse voxel sets (InformationField).
inline bool key_less(const octomap::OcTreeKey& a, const octomap::OcTreeKey& b) noexcept {
  if (a[0] != b[0]) return a[0] < b[0];
  if (a[1] != b[1]) return a[1] < b[1];
  return a[2] < b[2];
}

/// What an update changed.
struct VoxelUpdate {
  /// Bounding box (map frame, voxel bounds) of every voxel whose classified state
  /// (free / occupied / unknown) changed. Empty when nothing changed.
  Box3 changed;
  std::size_t voxels_changed = 0;  ///< number of voxels whose state changed
  /// Bounding box of the voxels whose occupancy flipped (occupied ↔ free or unknown): the only
  /// changes that move a ray's first hit (unknown becoming free does not). Within `changed`.
  Box3 occupancy_changed;
  std::vector<octomap::OcTreeKey> flipped;  ///< the voxels whose occupancy flipped (finest keys)
};

/// How insert_point_cloud() traces a frame's rays.
enum class RayTracing {
  /// Every ray: exactly octomap's insertPointCloud (discretize off).
  Exact,
  /// One ray per end voxel, the frame's first ray ending there: the same occupied voxels (every
  /// end point is marked), the free space of fewer rays. A dense frame has many rays per end
  /// voxel (about 10 at 640 × 480 and 3 m), so it traces several times fewer; a free voxel
  /// only the other rays of its bundle passed stays as it was. The difference, measured in
  /// voxels and in v*: docs/design/m3d-updates.md.
  PerEndVoxel,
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

  /// Loads a `.bt` (binary) or `.ot` (full) OctoMap file, chosen by the file's first line (not its
  /// name). The header and the whole node stream are validated before octomap reads them, so a
  /// bad file never reaches octomap. Throws IoError for a missing or unreadable file and
  /// FormatError naming the file for a file that is not an OcTree (`not an OcTree: ColorOcTree`),
  /// empty, garbage or truncated, with a `res` outside [0.001, 10] m, or whose occupied leaves cover more than
  /// `max_occupied_voxels` finest voxels (refused before anything is allocated). The checks: docs/formats/octomap.md.
  static VoxelMap load(const std::filesystem::path& path, std::uint64_t max_occupied_voxels = kMaxOccupiedVoxels);
  /// The same for the bytes of a `.bt` / `.ot` file held in memory; `source` names it in errors.
  static VoxelMap parse(std::string_view bytes, const std::string& source = "<bytes>",
                        std::uint64_t max_occupied_voxels = kMaxOccupiedVoxels);
  /// Default limit of load(): 10^8 voxels (12 500 m³ at 0.05 m; about a GB and tens of seconds to
  /// score on a 2-core machine). Callers with more memory pass their own.
  static constexpr std::uint64_t kMaxOccupiedVoxels = 100'000'000;
  /// Saves as `.bt` (maximum-likelihood binary) or `.ot` (full log-odds) depending on the
  /// extension (case-insensitive), atomically. Throws InvalidArgument for another extension and
  /// IoError when writing fails.
  void save(const std::filesystem::path& path) const;

  double resolution() const noexcept;
  /// Map-frame metres of the centre of the finest-resolution voxel with key `key`.
  Eigen::Vector3d center(const octomap::OcTreeKey& key) const noexcept;
  /// Key of the finest voxel containing `p`, or nullopt when `p` is outside the octree's range
  /// (±resolution·2^15 around the origin) or not finite.
  std::optional<octomap::OcTreeKey> key(const Eigen::Vector3d& p) const noexcept;
  /// State of the finest voxel with key `key` (named apart from state() so that `state({x, y, z})` stays unambiguous).
  VoxelState key_state(const octomap::OcTreeKey& key) const;
  /// State of the voxel that contains `p` (map frame, metres).
  VoxelState state(const Eigen::Vector3d& p) const;
  /// Marks the voxel containing `p` occupied (or free) with a maximal-confidence update
  /// (log-odds set to the clamping threshold). Throws InvalidArgument when `p` is outside the
  /// octree's range.
  void set_occupied(const Eigen::Vector3d& p, bool occupied = true);
  /// Inserts a depth point cloud (map-frame points) seen from `sensor_origin`: free space along
  /// each ray, occupied at the end point; points farther than `max_range` (metres, < 0 = no limit)
  /// only clear space up to the range. The result is exactly octomap's insertPointCloud update
  /// (discretize off: the same ray keys, occupied end points win over free cells of other rays,
  /// each voxel updated once with the tree's hit / miss log-odds and clamping), done as one
  /// batched depth-first pass over the tree (docs/design/m3d-updates.md). Returns the voxels whose
  /// classified state changed (a voxel inside a pruned node counts on its own) and those whose
  /// occupancy flipped. Rays to the `ground` points (returns from the floor, which the prior does
  /// not hold) clear space up to and including the point, as octomap_server inserts its ground
  /// points. Throws InvalidArgument for non-finite points, an origin outside the octree or a NaN
  /// max_range. `tracing` RayTracing::PerEndVoxel trades the exact free space for speed (above).
  VoxelUpdate insert_point_cloud(std::span<const Eigen::Vector3f> points, const Eigen::Vector3d& sensor_origin,
                                 double max_range = -1.0, std::span<const Eigen::Vector3f> ground = {},
                                 RayTracing tracing = RayTracing::Exact);
  /// The same for double-precision points (rounded to float, as octomap's point clouds are).
  VoxelUpdate insert_point_cloud(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& sensor_origin,
                                 double max_range = -1.0);
  /// Calls `f(key, centre)` for every occupied leaf voxel, at the finest resolution
  /// (coarser pruned leaves are expanded into their voxels), in octree order.
  void for_each_occupied(const std::function<void(const octomap::OcTreeKey&, const Eigen::Vector3d&)>& f) const;
  /// As for_each_occupied(), restricted to the voxels whose centres lie in `box` (map frame,
  /// closed). Only the octree nodes overlapping the box are visited.
  void for_each_occupied_in(const Box3& box,
                            const std::function<void(const octomap::OcTreeKey&, const Eigen::Vector3d&)>& f) const;
  /// Number of occupied voxels at the finest resolution.
  std::size_t occupied_count() const;
  /// Bounding box (voxel bounds, map-frame metres) of the known (stored, free or occupied) voxels;
  /// empty for an empty map.
  Box3 bounds() const;

  /// The octree, for algorithms that need it directly (ray casting).
  const octomap::OcTree& octree() const noexcept { return *tree_; }
  octomap::OcTree& octree() noexcept { return *tree_; }

private:
  std::unique_ptr<octomap::OcTree> tree_;
};

}  // namespace qaview::world
