#pragma once
/// @file
/// Ray casting against M3D: the RayCaster interface and its two implementations,
/// OctomapRayCaster (octomap::OcTree::castRay, the reference) and EmbreeRayCaster (fast path).

#include <cstddef>
#include <memory>
#include <span>
#include <string>
#include <string_view>

#include <octomap/OcTree.h>
#include <Eigen/Core>

#include "qaview/core/validation.hpp"

namespace qaview::visibility {

/// One ray: origin and unit direction, map frame, metres.
struct Ray {
  Eigen::Vector3d origin{0, 0, 0};     ///< map frame, metres
  Eigen::Vector3d direction{1, 0, 0};  ///< map frame, unit length
};

/// The outcome of one ray: the key of the first occupied voxel it meets, if any.
struct RayHit {
  octomap::OcTreeKey key{0, 0, 0};  ///< finest-resolution voxel key; meaningful only when `hit`
  bool hit = false;                 ///< false: no occupied voxel within range (or stopped by unknown space)
};

/// Options shared by every ray caster.
struct RayCastOptions {
  /// Unknown space is transparent (true, as the original system's castRay(ignoreUnknown=true)),
  /// or stops the ray without a hit (false; OctomapRayCaster only).
  bool ignore_unknown = true;
  /// std::nullopt when valid, else the field at fault and why (every value is valid today).
  Validation validate() const { return std::nullopt; }
};

/// Casts batches of rays against a snapshot of an octree's occupied voxels.
///
/// Semantics are those of octomap::OcTree::castRay: a ray hits the first occupied voxel it
/// enters; a voxel whose centre lies farther than `max_range_m` from the origin is out of range
/// (no hit); a ray starting in an occupied voxel hits that voxel. Implementations are
/// thread-safe for concurrent cast() calls.
class RayCaster {
public:
  virtual ~RayCaster() = default;
  /// A short name for reports, e.g. "embree" or "octomap".
  virtual std::string_view name() const noexcept = 0;
  /// Casts `rays` (unit directions) up to `max_range_m` metres (> 0) and writes one result
  /// per ray into `hits` (same size). For speed, order rays so that each consecutive group of
  /// 16 is coherent (e.g. a 4 × 4 tile of a camera grid). Throws InvalidArgument on a size
  /// mismatch or a range <= 0.
  virtual void cast(std::span<const Ray> rays, double max_range_m, std::span<RayHit> hits) const = 0;
  /// Casts rays that share one origin (a camera's): the same results as cast() on the rays
  /// (origin, directions[i]), which are unit vectors. The default calls cast(); the Embree caster
  /// overrides it with a faster path (one origin test, float rays as Embree takes them).
  virtual void cast_from(const Eigen::Vector3f& origin, std::span<const Eigen::Vector3f> directions, double max_range_m,
                         std::span<RayHit> hits) const;
};

/// The reference caster: octomap::OcTree::castRay per ray. Keeps a reference to `tree`,
/// which must outlive it and must not change while it is used.
class OctomapRayCaster final : public RayCaster {
public:
  explicit OctomapRayCaster(const octomap::OcTree& tree, RayCastOptions options = {});
  std::string_view name() const noexcept override { return "octomap"; }
  void cast(std::span<const Ray> rays, double max_range_m, std::span<RayHit> hits) const override;

private:
  const octomap::OcTree* tree_;
  RayCastOptions options_;
};

/// Embree 3 build quality of the BVH.
enum class EmbreeBuildQuality { Low, Medium, High };

/// Options of EmbreeRayCaster.
struct EmbreeOptions {
  EmbreeBuildQuality quality = EmbreeBuildQuality::High;  ///< the chunks' BVH quality (High: slower build, faster rays)
  /// RTC_SCENE_FLAG_ROBUST: watertight traversal, so no ray slips through the shared edge of two
  /// rectangles (measured ~2 % slower on the corridor model).
  bool robust = true;
  /// Rectangles never cross chunk borders of this many voxels in x and y (1..64). Each chunk is
  /// one Embree geometry of a two-level (dynamic) scene, so an update re-meshes and rebuilds only
  /// the chunks it touches, plus the top level.
  int chunk_voxels = 64;
  /// std::nullopt when valid, else the field at fault and why.
  Validation validate() const;
};

/// Statistics of the Embree mesh.
struct EmbreeMeshStats {
  std::size_t occupied_voxels = 0;  ///< finest-resolution occupied voxels meshed
  std::size_t exposed_faces = 0;    ///< voxel faces whose neighbour is not occupied
  std::size_t rectangles = 0;       ///< maximal coplanar rectangles after merging
  std::size_t triangles = 0;        ///< 2 per rectangle
  std::size_t chunks = 0;           ///< non-empty chunks = Embree geometries
  double mesh_seconds = 0;          ///< time to read the voxels, extract and merge the faces (last build or update)
  double build_seconds = 0;         ///< time of the BVH build (rtcCommitScene; last build or update)
  std::size_t memory_bytes = 0;     ///< geometry buffers and voxel tables (not the BVH)
};

/// The fast caster: an Embree scene of the occupied voxels' exposed faces, merged into maximal
/// rectangles; a hit maps back to exactly one voxel, independent of how the faces were merged.
/// Rays are traced in packets of 16 (rtcIntersect16). Only `ignore_unknown = true` is supported
/// (InvalidArgument otherwise). The caster takes a snapshot of the occupied voxels: call update()
/// after the octree changed. How the mesh and the hit mapping work: docs/design/visibility.md.
class EmbreeRayCaster final : public RayCaster {
public:
  explicit EmbreeRayCaster(const octomap::OcTree& tree, RayCastOptions options = {}, EmbreeOptions embree = {});
  ~EmbreeRayCaster() override;
  EmbreeRayCaster(EmbreeRayCaster&&) noexcept;
  EmbreeRayCaster& operator=(EmbreeRayCaster&&) noexcept;

  std::string_view name() const noexcept override { return "embree"; }
  void cast(std::span<const Ray> rays, double max_range_m, std::span<RayHit> hits) const override;
  void cast_from(const Eigen::Vector3f& origin, std::span<const Eigen::Vector3f> directions, double max_range_m,
                 std::span<RayHit> hits) const override;

  /// Re-reads the occupied voxels of `tree` inside `changed_min`..`changed_max` (map frame,
  /// metres; the chunks overlapping that box grown by one voxel are re-meshed and their BVHs
  /// rebuilt, then the top level). The mesh is identical to constructing a new caster from
  /// `tree`. Not thread-safe with cast().
  void update(const octomap::OcTree& tree, const Eigen::Vector3d& changed_min, const Eigen::Vector3d& changed_max);

  /// Statistics of the current mesh.
  const EmbreeMeshStats& stats() const noexcept;

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Which caster to use.
enum class RayCasterBackend { Embree, Octomap };

/// Makes a caster of the given backend over `tree` (which must outlive it). Embree with
/// `ignore_unknown = false` is not supported: the OctoMap caster is returned instead.
std::unique_ptr<RayCaster> make_ray_caster(const octomap::OcTree& tree, RayCasterBackend backend,
                                           RayCastOptions options = {});

}  // namespace qaview::visibility
