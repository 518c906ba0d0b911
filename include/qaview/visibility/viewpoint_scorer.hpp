#pragma once
/// @file
/// Viewpoint scoring: P(I=1 | v, z) = Σ_x P(I=1 | x, z) · P(x | v), where P(x | v) = 1 when
/// voxel x is the first occupied voxel hit by at least one ray of viewpoint v (each voxel counts
/// once per viewpoint), and v* = argmax over the candidate viewpoints. How the scores are summed,
/// indexed and updated: docs/design/visibility.md.

#include <cstddef>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <octomap/OcTree.h>

#include "qaview/core/progress.hpp"
#include "qaview/core/validation.hpp"
#include "qaview/topology/topological_map.hpp"
#include "qaview/visibility/ray_caster.hpp"
#include "qaview/world/camera.hpp"
#include "qaview/world/information_field.hpp"
#include "qaview/world/voxel_map.hpp"

namespace qaview::visibility {

/// Options of ViewpointScorer (defaults: the paper's model, the fast path).
struct ScorerOptions {
  RayCasterBackend backend = RayCasterBackend::Embree;  ///< Embree (fast) or OctoMap castRay (reference)
  bool ignore_unknown = true;  ///< unknown space transparent (Embree needs true; false uses OctoMap)
  bool panoramic = false;      ///< one panoramic ray set per place (≈ 3.2× fewer rays; slightly different rays)
  bool prune = true;           ///< skip viewpoints farther than the range from every voxel with P > 0
  int threads = 0;             ///< worker threads, 0 = all hardware threads
  EmbreeOptions embree;        ///< mesh and BVH options of the Embree caster
  /// Where the fields to be scored can carry weight: boxes in the map frame, metres (empty, the
  /// default: anywhere). With boxes, only the rays that can pass through one within the range are
  /// cast, only the hits whose voxel centre lies in one are indexed (visible_voxels() returns
  /// those), and an update skips the changes a ray meets only after leaving the last box: for a
  /// question about one location the index and its updates shrink to the rays towards it
  /// (execution::LiveScorer). score() refuses a field with a weighted voxel outside every box.
  std::vector<world::Box3> interest;
  /// std::nullopt when valid, else the field at fault and why (`embree.chunk_voxels` for the
  /// Embree options).
  Validation validate() const;
};

/// Overall outcome of a scoring call. Only misuse throws; these are answers.
enum class ScoreStatus {
  Ok,                    ///< at least one viewpoint has a positive score
  EmptyField,            ///< no occupied voxel with P > 0 (e.g. none in the region): all scores are 0
  NothingVisible,        ///< voxels with P > 0 exist but no reachable viewpoint sees any: all scores 0
  NoViewpoints,          ///< the candidate set is empty
  NoViewpointInsideMap,  ///< every viewpoint lies outside the map's known bounds
};

/// Short name of a status, e.g. "empty_field".
std::string to_string(ScoreStatus status);

/// The score of one viewpoint.
struct ViewpointScore {
  int viewpoint_id = 0;
  int place_id = 0;
  double x = 0, y = 0, theta = 0;  ///< map frame, metres / radians
  double score = 0;                ///< P(I=1 | v, z) = Σ of P(I|x,z) over the distinct visible voxels
  std::size_t visible = 0;         ///< distinct visible voxels with P > 0
  bool reachable = true;           ///< false: marked unreachable, score forced to 0
  bool inside_map = true;          ///< false: outside the map's known bounds, not cast, score 0
  bool pruned = false;             ///< skipped: farther than the range from every voxel with P > 0
};

/// Per-place breakdown: the best viewpoint of each place.
struct PlaceScore {
  int place_id = 0;
  int best_viewpoint_id = 0;
  double best_score = 0;
  double total_score = 0;  ///< sum over the place's viewpoints
  int viewpoints = 0;
};

/// Work done by a scoring call.
struct ScoreStats {
  std::size_t viewpoints = 0;       ///< candidates
  std::size_t viewpoints_cast = 0;  ///< viewpoints whose rays were cast in this call
  std::size_t viewpoints_pruned = 0;
  std::size_t rays_cast = 0;
  bool used_index = false;  ///< answered from the visibility index by sparse sums
  double seconds = 0;       ///< wall time of the call
  double cast_seconds = 0;  ///< of which ray casting (wall time of the parallel part)
};

/// The answer for one descriptor.
struct ScoreResult {
  ScoreStatus status = ScoreStatus::Ok;
  std::string message;                 ///< human-readable explanation of the status
  std::vector<ViewpointScore> ranked;  ///< every viewpoint, best first (ties: lower id first)
  std::vector<PlaceScore> places;      ///< best place first
  std::optional<ViewpointScore> best;  ///< v*, absent when every score is 0
  ScoreStats stats;
};

/// Size and cost of the visibility index.
struct VisibilityIndexStats {
  std::size_t viewpoints = 0;
  std::size_t entries = 0;       ///< Σ over viewpoints of the distinct visible voxels
  std::size_t voxels = 0;        ///< voxels with an id: visible from some viewpoint at build time or since
  std::size_t memory_bytes = 0;  ///< lists, ray counts and key table
  /// The per-ray first-hit records that let an update skip the rays blocked before a change and
  /// cast the others only after it (4 bytes per ray of every viewpoint cast), bytes by capacity.
  std::size_t reach_bytes = 0;
  std::size_t rays_cast = 0;
  double build_seconds = 0;
};

/// What an incremental update did.
struct IndexUpdateStats {
  std::size_t viewpoints_recast = 0;  ///< viewpoints whose view can reach the changed box
  /// Rays cast: each selected ray once, after the change (its hit before it is recorded; twice
  /// when the camera's range is too long for a record, or with the OctoMap caster whole views).
  std::size_t rays_cast = 0;
  double caster_seconds = 0;  ///< re-meshing + BVH rebuild
  double cast_seconds = 0;    ///< re-casting the affected viewpoints
  double seconds = 0;         ///< total
};

/// Scores candidate viewpoints against information fields on one voxel map.
///
/// Holds a reference to `tree` (which must outlive it) and a ray caster built on it. Without an
/// index every score() call casts the rays of the viewpoints that can matter; after
/// build_index() (P(x | v) does not depend on the question) score() is a sparse sum per
/// viewpoint. After the map changed, update() re-casts only the viewpoints whose rays can pass
/// through the changed box; the result equals a full rebuild. score() is const and may run
/// concurrently with other score() calls; build_index(), update() and set_reachable() may not.
class ViewpointScorer {
public:
  /// Throws InvalidArgument naming the field for invalid camera parameters or options.
  ViewpointScorer(const octomap::OcTree& tree, std::vector<topology::Viewpoint> viewpoints,
                  const world::CameraParameters& camera, ScorerOptions options = {});
  /// Same over a VoxelMap's octree.
  ViewpointScorer(const world::VoxelMap& map, std::vector<topology::Viewpoint> viewpoints,
                  const world::CameraParameters& camera, ScorerOptions options = {})
      : ViewpointScorer(map.octree(), std::move(viewpoints), camera, std::move(options)) {}
  ~ViewpointScorer();
  ViewpointScorer(ViewpointScorer&&) noexcept;
  ViewpointScorer& operator=(ViewpointScorer&&) noexcept;

  /// The candidates, in the order given.
  const std::vector<topology::Viewpoint>& viewpoints() const noexcept;

  /// Marks a viewpoint (by id) reachable or not; an unreachable viewpoint scores 0.
  /// Throws InvalidArgument for an unknown id.
  void set_reachable(int viewpoint_id, bool reachable);
  /// True unless marked unreachable. Throws InvalidArgument for an unknown id.
  bool reachable(int viewpoint_id) const;

  /// Scores every candidate for the field P(I=1 | x, z) (from the same map), ranked.
  ScoreResult score(const world::InformationField& field, const Progress& progress = {}) const;

  /// The distinct voxels visible from one viewpoint (by index in viewpoints()), sorted by key.
  std::vector<octomap::OcTreeKey> visible_voxels(std::size_t viewpoint_index) const;

  /// Builds the visibility index (per viewpoint, its sorted visible-voxel ids and how many rays
  /// hit each) by casting every viewpoint once; later score() calls use it.
  const VisibilityIndexStats& build_index(const Progress& progress = {});
  /// True after build_index().
  bool has_index() const noexcept;
  /// Statistics of the index (zero before build_index()).
  const VisibilityIndexStats& index_stats() const noexcept;

  /// The octree changed inside `changed` (map frame, voxel bounds, e.g. VoxelUpdate::changed):
  /// updates the caster and the index. With Embree only the rays that can pass through the box
  /// (before their recorded first hit) are cast, after the caster update, and the net change
  /// against their recorded hits merged; with the OctoMap
  /// caster (which reads the live tree) the viewpoints that can see the box are re-cast whole.
  /// The result equals a full rebuild. Without an index only the caster is updated. An empty box
  /// does nothing.
  IndexUpdateStats update(const world::Box3& changed) { return update(std::span<const world::Box3>(&changed, 1)); }
  /// The same for a change inside several boxes (e.g. one per cluster of the voxels whose
  /// occupancy flipped): only the rays that can pass through one of them are re-cast, far fewer
  /// than through their hull when the changes are scattered over a depth frame.
  IndexUpdateStats update(std::span<const world::Box3> changed);

  /// The caster in use. With interest boxes, update() keeps it up to date only where the rays
  /// towards them go (before they leave the last box).
  const RayCaster& caster() const noexcept;

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace qaview::visibility
