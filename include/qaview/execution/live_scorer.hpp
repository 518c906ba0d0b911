#pragma once
/// @file
/// The question's viewpoint scores on an M3D that the robot keeps updating: every depth frame is
/// inserted into M3D, the information fields of the descriptors whose location changed are
/// recomputed, the visibility index is updated incrementally, and scores() is, after every frame,
/// exactly what a from-scratch score of the current M3D gives (with the same reachability).

#include <cstddef>
#include <span>
#include <vector>

#include "qaview/base/combination.hpp"
#include "qaview/base/scene.hpp"
#include "qaview/core/progress.hpp"
#include "qaview/core/validation.hpp"
#include "qaview/execution/robot.hpp"
#include "qaview/language/question_parser.hpp"
#include "qaview/visibility/viewpoint_scorer.hpp"
#include "qaview/world/voxel_map.hpp"

namespace qaview::execution {

/// Options of LiveScorer.
struct LiveScorerOptions {
  base::Combination combination = base::Combination::Max;  ///< Eq. 3 (the paper)
  visibility::ScorerOptions scorer;                        ///< ray casting (Embree by default)
  /// Returns less than this above the floor (metres) are the floor, which M3D does not hold: they
  /// clear the space up to them and mark nothing occupied (octomap_server's ground points).
  double ground_clearance_m = 0.05;
  double floor_z_m = 0.0;  ///< z of the floor, metres (the prior's PriorOptions::floor_z_m)
  /// How a frame's rays are traced into M3D (world::RayTracing): one ray per end voxel by
  /// default, several times faster on a dense frame, with the same occupied voxels and a little
  /// less free space than OctoMap's insertPointCloud (measured: docs/design/m3d-updates.md);
  /// RayTracing::Exact for exactly OctoMap's result.
  world::RayTracing ray_tracing = world::RayTracing::PerEndVoxel;
  /// Viewpoints inside `accessible: false` locations may be goals (default: they score 0 — the
  /// robot looks into such rooms from outside, as the paper's robot kept to public space).
  bool allow_inaccessible = false;
  /// The voxels whose occupancy a frame flipped are grouped into cubes of this many voxels a
  /// side, and only the rays through the groups' boxes are re-cast (flips are scattered over a
  /// frame's view; rays through their hull would be ~30x more). A power of two in [1, 1024].
  int flip_group_voxels = 8;
  /// Index only the rays that can reach a descriptor's location, and only their hits there
  /// (ScorerOptions::interest = the locations' columns): the scores are the same, the index and
  /// its updates far smaller. False indexes every ray of the candidates (for comparison).
  bool index_locations_only = true;
  /// std::nullopt when valid, else the field at fault and why.
  Validation validate() const;
};

/// What integrating one depth frame did.
struct FrameIntegration {
  double stamp = 0;                ///< the frame's time stamp
  std::size_t points = 0;          ///< obstacle returns inserted
  std::size_t ground_points = 0;   ///< floor returns inserted as free space
  std::size_t dropped_points = 0;  ///< non-finite points and points outside the octree, skipped
  bool skipped = false;            ///< the whole frame was skipped (its origin is not finite or outside the octree)
  std::size_t voxels_changed = 0;  ///< voxels whose classified state changed
  std::size_t voxels_flipped = 0;  ///< of which their occupancy flipped
  world::Box3 flipped;             ///< box of the flipped voxels
  std::size_t flip_groups = 0;     ///< boxes of flipped voxels the index update re-cast through
  std::vector<octomap::OcTreeKey> flipped_keys;  ///< the flipped voxels
  std::size_t fields_recomputed = 0;             ///< descriptors whose field changed
  visibility::IndexUpdateStats index;            ///< the incremental index update
  double insert_s = 0;                           ///< M3D insert
  double field_s = 0;                            ///< field recomputation
  double update_s = 0;                           ///< index update
  double total_s = 0;
};

/// M3D, the fields of a question's descriptors, and the visibility index over the viewpoints that
/// can see their locations. Not thread-safe; holds a reference to the M3D it updates.
class LiveScorer {
public:
  /// Scores `scene.topomap`'s viewpoints for `descriptors` (P(z | q) in `score`) on `m3d` (the
  /// robot's current M3D, updated in place; it must outlive this object). Only the viewpoints
  /// whose camera is within the camera's range of a descriptor's location (its box, from the
  /// floor to the top of M3D) are cast; the others cannot see it and score 0. Builds the index
  /// (progress stage "index"). Throws InvalidArgument for invalid options, no descriptors, or a
  /// descriptor the scene has no location or target prior for; Cancelled.
  LiveScorer(const base::Scene& scene, world::VoxelMap& m3d, std::vector<language::ScoredDescriptor> descriptors,
             const LiveScorerOptions& options = {}, const Progress& progress = {});
  ~LiveScorer();
  LiveScorer(LiveScorer&&) noexcept;
  LiveScorer& operator=(LiveScorer&&) noexcept;

  /// Inserts a depth frame into M3D (returns below the ground clearance as free space, invalid
  /// points dropped) and brings the fields and the index up to date. Never throws for bad data in
  /// the frame (it is counted or the frame skipped).
  FrameIntegration integrate(const DepthFrame& frame);

  /// The combined scores of every viewpoint of the scene, ranked (viewpoints not cast score 0
  /// and are marked pruned).
  visibility::ScoreResult scores() const;
  /// The same for other fields over the same locations, one per descriptor in order (the
  /// residual fields of look-until-sure, PresenceBelief::residual_field): the same index,
  /// combination and reachability. Throws InvalidArgument when the count differs from
  /// descriptors() or a field has weight outside the locations' boxes.
  visibility::ScoreResult scores_of(std::span<const world::InformationField> fields) const;
  /// The voxels (within the locations' boxes) that viewpoint `viewpoint_id` sees on the current
  /// M3D, each once; empty for a viewpoint out of range of every location. Throws
  /// InvalidArgument for an unknown id.
  std::vector<octomap::OcTreeKey> visible_voxels(int viewpoint_id) const;

  /// Marks every viewpoint of a place unreachable (navigation could not get there).
  void mark_place_unreachable(int place_id);
  /// Marks one viewpoint reachable or not. Throws InvalidArgument for an unknown id.
  void set_reachable(int viewpoint_id, bool reachable);
  /// True unless marked unreachable (or in an inaccessible location). False for an unknown id.
  bool reachable(int viewpoint_id) const;

  /// The descriptors and their current fields (same order).
  const std::vector<language::ScoredDescriptor>& descriptors() const noexcept;
  const std::vector<world::InformationField>& fields() const noexcept;
  /// The viewpoints that are cast (a subset of the scene's).
  const std::vector<topology::Viewpoint>& candidates() const noexcept;
  /// The viewpoints made unreachable because they lie in an `accessible: false` location.
  std::size_t inaccessible_viewpoints() const noexcept;
  /// The M3D it updates.
  const world::VoxelMap& voxels() const noexcept;
  /// The ray caster over M3D the index uses, kept up to date where rays toward the locations go
  /// (ViewpointScorer::caster): for denser casts toward the locations (look-until-sure).
  const visibility::RayCaster& caster() const;
  /// Statistics of the visibility index (memory, build time).
  const visibility::VisibilityIndexStats& index_stats() const;

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The scores a from-scratch scorer gives on `m3d` for the same descriptors, combination and
/// reachability as `live` (every viewpoint of the scene cast, pruning on): what LiveScorer's
/// scores() must equal after every frame. For tests and benchmarks.
visibility::ScoreResult score_from_scratch(const base::Scene& scene, const world::VoxelMap& m3d, const LiveScorer& live,
                                           const LiveScorerOptions& options = {});

}  // namespace qaview::execution
