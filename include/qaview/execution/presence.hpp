#pragma once
/// @file
/// The presence posterior of look-until-sure: is the target in the location, given the images
/// taken so far and what the detector found in them? The model and its equations:
/// docs/design/verdict.md.
///
/// The location's information field says where the target would be: cell c of M2D carries the
/// mass m_c (the field's voxel weights of its column, normalised to sum to 1 over the field).
/// Before any look the target is present with probability π (PresenceOptions::prior). A look
/// from a viewpoint that sees cell c (a field voxel of its column within the detection range)
/// without a detection multiplies the cell's residual f_c (1 at the start) by (1 − recall); so
/// with M = Σ_c m_c f_c,
///
///     P(present | no detection so far) = π M / (π M + 1 − π).
///
/// A detection of the target in the location makes it 1. Each viewpoint counts once: a second
/// image from the same viewpoint would repeat the first one's misses (a real detector's errors
/// are correlated for the same view), so it brings no information.

#include <map>
#include <optional>
#include <span>
#include <string>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include <octomap/OcTreeKey.h>
#include <Eigen/Core>

#include "qaview/core/validation.hpp"
#include "qaview/visibility/camera_rays.hpp"
#include "qaview/visibility/ray_caster.hpp"
#include "qaview/world/information_field.hpp"
#include "qaview/world/occupancy_map.hpp"
#include "qaview/world/voxel_map.hpp"

namespace qaview::execution {

/// Options of look-until-sure (execution::Executor with a detector). Defaults: docs/design/verdict.md
/// says why.
struct PresenceOptions {
  /// P(present) before any look, in [0, 1], for targets and locations without their own.
  double prior = 0.5;
  /// P(present) per target symbol (`food`: 0.5), in [0, 1]; overrides `prior`.
  std::map<std::string, double> prior_by_target;
  /// P(present) per location symbol, in [0, 1]; overrides `prior` and `prior_by_target`.
  std::map<std::string, double> prior_by_location;
  /// The detector's recall: the probability that a target in view (within the detection range)
  /// is detected, in (0, 1]. The simulated detector's default.
  double recall = 0.9;
  /// Stop with "no" once P(present | observations) <= this, in (0, 1). With recall 0.9 and
  /// prior 0.5, one look that sees the whole field leaves 0.5·0.1 / (0.5·0.1 + 0.5) = 0.091 >
  /// 0.05: "no" needs the field seen twice (or the remaining mass seen again), and a present
  /// target is then missed with probability 0.1² = 0.01.
  double no_threshold = 0.05;
  /// Detections below this confidence are ignored, in [0, 1].
  double min_confidence = 0.5;
  /// A field voxel farther from the camera than this counts as not seen (a small object there
  /// covers fewer pixels than the detector needs), metres, > 0. Default: a 0.15 m object covers
  /// the simulated detector's 40 pixels of a 640-pixel-wide 97° image up to ~6.7 m.
  double detection_range_m = 6.0;
  /// The same per target symbol (`person`: 15 m, the camera's range), metres, > 0.
  std::map<std::string, double> detection_range_by_target{{"person", 15.0}};
  /// A viewpoint "adds mass" when a look from it would remove at least this fraction of the
  /// field's mass (recall × the residual mass it sees), in (0, 1).
  double min_gain = 0.01;
  /// The speed and turn rate the next look's travel time is estimated with (the simulated robot's),
  /// m/s and rad/s, > 0; and the time a look costs besides travel (settling, the capture), s, >= 0.
  double travel_speed_mps = 0.5;
  double turn_rate_rps = 1.0;
  double look_overhead_s = 2.0;
  /// What a look sees is cast on M3D with a grid of this many rays across the camera's field
  /// of view (a quarter of a 640 × 480 image's pixels, in [1, 4096] each): the scorer's 100 × 100
  /// rays pass between many of the columns an image shows.
  int look_rays_h = 320;
  int look_rays_v = 240;
  /// Candidate viewpoints whose gain is computed from the visibility index, best residual score
  /// first, >= 1; of those, the `dense_candidates` (>= 1) best by mass per second are cast
  /// densely as a look would be, and the best of these is the next look.
  int shortlist = 60;
  int dense_candidates = 8;
  /// The field's observable cells are those the `observable_views` (>= 1) best permitted
  /// viewpoints on the starting M3D show, counted as a look counts them.
  int observable_views = 40;
  /// While driving to a look, the next look is chosen again on new occupancy at most this often
  /// (robot clock seconds), >= 0; a failed goal re-plans at once.
  double replan_period_s = 3.0;
  /// Images taken again where the robot stands after a detection, >= 0: to re-frame one cut by
  /// the image border or off the middle half (turned toward it), to confirm it, or because the
  /// detector missed it in the image before.
  int max_reframes = 2;
  /// Images after the first that must detect the target there too before it is "yes", in
  /// [0, max_reframes]. With the simulated detector's 2 % false positives per image and recall
  /// 0.9, one confirmation makes a false "yes" need two false detections in the location in a
  /// row (0.04 %), and a present target fails it only if both further images miss it (1 %; the
  /// search then goes on elsewhere). A detection that is not confirmed rules nothing out.
  int confirmations = 1;
  /// Looks (images) at most per question, >= 1 (then "cannot tell": the budget ran out). A room
  /// seen only through its door needs each cell seen twice from a few places: up to ~16 images.
  int max_looks = 20;

  /// P(present) before any look for the target `target` in location `location`.
  double prior_for(const std::string& location, const std::string& target) const;
  /// The detection range for `target`, metres.
  double detection_range_for(const std::string& target) const;
  /// std::nullopt when valid, else the field at fault and why (`prior_by_target.food`).
  Validation validate() const;
};

/// The posterior P(present | looks) of one descriptor's target in its location: the residual
/// mass per cell of the field after the looks without a detection, and found() after one with.
class PresenceBelief {
public:
  /// A belief with prior `prior` and detector recall `recall` (validated by PresenceOptions;
  /// InvalidArgument naming `prior` / `recall` when out of range).
  PresenceBelief(double prior, double recall);

  /// The field's cells and their mass m_c (the field's weights per M2D column of `grid`,
  /// normalised), recomputed from `field` (M3D changed): the residuals of the cells stay. With
  /// `observable`, only those cells count (the cells some permitted viewpoint can see on the
  /// prior map: mass inside walls or furniture that no camera can see is not a place the target
  /// can be looked for), normalised over them; unobservable_mass() is the share left out.
  void set_field(const world::InformationField& field, const world::VoxelMap& voxels, const world::MapGeometry& grid,
                 const std::unordered_set<std::size_t>* observable = nullptr);
  /// The fraction of the field's mass on cells left out by set_field()'s `observable`.
  double unobservable_mass() const noexcept { return unobservable_; }

  /// A look without a detection of the target, seeing `seen` cells (row-major grid indices; those
  /// outside the field are ignored, each cell once): their residuals are multiplied by
  /// (1 − recall). Returns the field mass (fraction, before the look's discount) of the cells seen.
  double observe_absent(std::span<const std::size_t> seen);
  /// A look that detected the target: P(present) becomes 1.
  void observe_found() noexcept { found_ = true; }

  bool found() const noexcept { return found_; }
  double prior() const noexcept { return prior_; }
  /// M = Σ_c m_c f_c: the field mass not yet ruled out (1 before any look, 0 for an empty field).
  double residual_mass() const noexcept;
  /// P(present | looks): 1 when found, the prior when no cell is observable (no look can tell),
  /// else π M / (π M + 1 − π).
  double p_present() const noexcept;
  /// The fraction of the field mass on cells seen by at least one look.
  double mass_seen() const noexcept;
  /// The residual f_c of a cell (1 for a cell not seen, or not in the field).
  double residual(std::size_t cell) const noexcept;
  /// Mass m_c of a cell (0 outside the field).
  double mass(std::size_t cell) const noexcept;
  /// The expected mass a look seeing `cells` would rule out: recall · Σ m_c f_c (each cell once).
  double gain(std::span<const std::size_t> cells) const;
  /// `field` with each voxel's weight multiplied by its column's residual: the field to score
  /// the next look on (LiveScorer::scores_of).
  world::InformationField residual_field(const world::InformationField& field, const world::VoxelMap& voxels,
                                         const world::MapGeometry& grid) const;

private:
  double prior_;
  double recall_;
  bool found_ = false;
  double unobservable_ = 0;
  std::unordered_map<std::size_t, double> mass_;      // m_c, summing to 1
  std::unordered_map<std::size_t, double> residual_;  // f_c of the cells seen (< 1)
};

/// The row-major M2D cell of the column under a voxel key of `voxels` (std::nullopt outside the grid).
std::optional<std::size_t> column_cell(const world::VoxelMap& voxels, const world::MapGeometry& grid,
                                       const octomap::OcTreeKey& key);

/// The cells of `field` an image from (x, y, camera height) at yaw `theta` shows, as Experiment
/// I's judge counts them (what a look rules out, PresenceBelief::observe_absent()): a field voxel
/// is shown when it lies in the field of view within `range_m` (metres; and the camera's range)
/// and the nearest ray of the dense grid `rays` (PresenceOptions::look_rays_h × look_rays_v, cast
/// now on `m3d` through `caster`) does not end in front of it (7.5 cm, plus the half voxel a
/// grazing ray crosses first); its column's row-major M2D cell is then shown. Each cell once,
/// sorted. Rays alone would miss the columns between them.
std::vector<std::size_t> cells_shown(const visibility::RayCaster& caster, const world::VoxelMap& m3d,
                                     const visibility::CameraRayGrid& rays, double x, double y, double theta,
                                     const world::InformationField& field, const world::MapGeometry& grid,
                                     double range_m);

/// The cells S(v) an image sees by the scorer's index (coarse: for ranking candidates), for
/// PresenceBelief::gain(): the row-major
/// M2D cells (each once, sorted) under the voxels `visible` from a camera at `camera` (map frame,
/// metres) whose centres lie within `range_m` of it (the detection range,
/// PresenceOptions::detection_range_for). `visible` is what a scorer reports for the viewpoint
/// (LiveScorer or visibility::ViewpointScorer::visible_voxels); voxels outside the grid are skipped.
std::vector<std::size_t> cells_seen(const world::VoxelMap& voxels, std::span<const octomap::OcTreeKey> visible,
                                    const Eigen::Vector3d& camera, const world::MapGeometry& grid, double range_m);

}  // namespace qaview::execution
