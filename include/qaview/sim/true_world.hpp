#pragma once
/// @file
/// The true world a simulated robot lives in: a true OctoMap (`truth.bt`), optionally with the
/// labels that say what each voxel is (`truth.labels`), and a ray caster over it.
///
/// Any world with a true `.bt` works: without labels every occupied voxel is `unlabelled`
/// (instance 0), the cameras then colour it by height.
///
/// Unknown space is empty (as the scorer's `ignore_unknown`): only occupied voxels stop rays and
/// robots. The truth never changes during a simulation.

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <span>

#include <Eigen/Core>

#include "qaview/sim/obstacle_columns.hpp"
#include "qaview/sim/truth_labels.hpp"
#include "qaview/visibility/ray_caster.hpp"
#include "qaview/world/voxel_map.hpp"

namespace qaview::sim {

/// Where a ray first meets the true world.
struct SurfaceHit {
  bool hit = false;                 ///< false: nothing within range
  octomap::OcTreeKey key{0, 0, 0};  ///< the first occupied voxel (when hit)
  float distance_m = 0;             ///< along the ray from its origin to where it enters that voxel's box
  float exit_m = 0;                 ///< along the ray to where it leaves that voxel's box (>= distance_m)
  std::int8_t normal_axis = 2;      ///< axis of the face it enters: 0 x, 1 y, 2 z
  std::int8_t normal_sign = 1;      ///< that face's outward normal along the axis: +1 or -1
};

/// The exact entry of a ray into the box of voxel `key` (of an octree of resolution `resolution`):
/// distance along `direction` (unit) from `origin` (0 when the origin lies inside the box), the
/// distance where it leaves the box, and the entered face. Pure geometry; `hit` is true.
SurfaceHit enter_voxel(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, const octomap::OcTreeKey& key,
                       double resolution);

/// A true octree with optional labels and a ray caster over it. Move-only.
class TrueWorld {
public:
  /// Takes the truth and its labels (which must have the octree's resolution: InvalidArgument
  /// otherwise) and builds the caster (`Embree`, or `Octomap` = castRay, the reference).
  explicit TrueWorld(world::VoxelMap voxels, std::optional<TruthLabels> labels = std::nullopt,
                     visibility::RayCasterBackend backend = visibility::RayCasterBackend::Embree);
  /// Loads `truth` (.bt or .ot) and labels: `labels` when given, else the sidecar
  /// (sidecar_labels_path()) when that file exists, else none. Throws IoError / FormatError of
  /// the file at fault; labels of another resolution are a FormatError on `resolution`.
  static TrueWorld load(const std::filesystem::path& truth, const std::filesystem::path& labels = {},
                        visibility::RayCasterBackend backend = visibility::RayCasterBackend::Embree);
  /// The sidecar labels of a truth file: the same path with the extension `.labels`.
  static std::filesystem::path sidecar_labels_path(const std::filesystem::path& truth);

  TrueWorld(TrueWorld&&) noexcept;
  TrueWorld& operator=(TrueWorld&&) noexcept;
  ~TrueWorld();

  const world::VoxelMap& voxels() const noexcept { return voxels_; }
  double resolution() const noexcept { return voxels_.resolution(); }
  /// True when labels were given.
  bool has_labels() const noexcept { return has_labels_; }
  /// The labels (with no voxel labelled when none were given).
  const TruthLabels& labels() const noexcept { return labels_; }
  /// The instance of an occupied voxel (0 when unlabelled).
  InstanceId instance_at(const octomap::OcTreeKey& key) const noexcept { return labels_.instance_at(key); }
  /// The ray caster over the truth.
  const visibility::RayCaster& caster() const noexcept { return *caster_; }
  /// The box of every voxel of the truth (computed once: the truth never changes).
  const world::Box3& bounds() const noexcept { return bounds_; }
  /// What a robot whose body spans the height band (z_lo, z_hi) collides with. Made on the first
  /// call for a band and kept, so that the simulations of one truth (a scenario's methods, the
  /// starts tried) share it; safe to call from several threads.
  std::shared_ptr<const ObstacleColumns> obstacle_columns(double z_lo, double z_hi) const;

  /// Casts rays from `origin` (map frame) along unit `directions` up to `max_range_m` (ray
  /// length, metres) and writes the first surface of each into `hits` (same size): a hit farther
  /// than the range is no hit. With `parallel`, blocks of rays are cast on several threads; the
  /// result does not depend on it. Order directions in coherent groups of 16 for speed.
  /// Throws InvalidArgument on a size mismatch or a range <= 0.
  void cast(const Eigen::Vector3d& origin, std::span<const Eigen::Vector3f> directions, double max_range_m,
            std::span<SurfaceHit> hits, bool parallel = true) const;

private:
  world::VoxelMap voxels_;
  TruthLabels labels_;
  bool has_labels_ = false;
  std::unique_ptr<visibility::RayCaster> caster_;
  world::Box3 bounds_;
  struct ColumnCache;
  std::unique_ptr<ColumnCache> columns_;  // the bands asked for so far
};

}  // namespace qaview::sim
