#pragma once
/// @file
/// The judge of Experiment I: does a returned image answer its question? Computed from the
/// ground truth instead of a user study (docs: benchmarks/answering/README.md).
///
/// - True answer "yes": the image is decisive when the true target instances (the person at
///   their desk, anyone in the room, the stapler) cover at least `min_target_pixels` pixels of
///   its label image.
/// - True answer "no": decisive when the image shows, unoccluded, at least
///   `min_prior_mass_fraction` of the target-prior mass of the location: the prior's information
///   field summed per cell (the map columns where the target would be), a cell shown when any of
///   its field voxels is (a target standing or lying there would be in the image). A field voxel
///   counts as shown when its centre projects into the image within `max_distance_m` and the
///   pixel's true depth does not end in front of it: within `depth_tolerance_m`, plus the half
///   voxel a ray crosses before the centre of a floor or table-top voxel (resolution / 2 /
///   sin(elevation), the elevation taken as at least 5.7 degrees).
///
/// Beside the verdict, the fraction of the TRUE information mass the image shows: the weights,
/// in the field computed on the true world, of the voxels the image's pixels show.

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "qaview/core/validation.hpp"
#include "qaview/sim/rgb_camera.hpp"
#include "qaview/world/information_field.hpp"

namespace qaview::experiment {

/// Options of the judge. Defaults: the values benchmarks/answering/README.md reports with.
struct JudgeOptions {
  std::size_t min_target_pixels = 40;    ///< pixels of a true target for a decisive "yes", >= 1
  double min_prior_mass_fraction = 0.5;  ///< of the prior field's mass shown for a decisive "no", in (0, 1]
  double max_distance_m = 15.0;          ///< field voxels farther from the camera do not count as shown, metres, > 0
  double depth_tolerance_m = 0.075;  ///< a pixel's depth this close in front of a voxel still shows it, metres, >= 0
  /// std::nullopt when valid, else the field at fault and why.
  Validation validate() const;
};

/// What the judge saw in one image.
struct Verdict {
  bool truth_yes = false;         ///< the true answer judged against
  bool decisive = false;          ///< the image answers the question (see the file comment)
  std::size_t target_pixels = 0;  ///< pixels showing a true target instance
  double prior_mass_shown = 0;    ///< fraction of the prior field's mass on cells shown unoccluded, [0, 1]
  double true_mass_shown = 0;     ///< fraction of the true field's mass on voxels the pixels show, [0, 1]
};

/// The fraction of `field`'s mass (keys of an octree of resolution `resolution`, metres) on the
/// cells `frame` shows unoccluded (its pose, intrinsics and per-pixel depth; see the file
/// comment); 0 for an empty field.
double shown_mass_fraction(const sim::RgbFrame& frame, const world::InformationField& field, double resolution,
                           const JudgeOptions& options = {});

/// The columns (x and y key of a voxel, `(x << 16) | y`) of `field` that `frame` shows
/// unoccluded (as shown_mass_fraction() counts them), sorted: the cells several images show
/// together are the union of their columns.
std::vector<std::uint32_t> shown_columns(const sim::RgbFrame& frame, const world::InformationField& field,
                                         double resolution, const JudgeOptions& options = {});

/// The column of a voxel key, as shown_columns() names it.
inline std::uint32_t column_of(const octomap::OcTreeKey& key) noexcept {
  return (static_cast<std::uint32_t>(key[0]) << 16) | key[1];
}

/// The fraction of `field`'s mass on `columns` (sorted, as shown_columns() returns them); 0 for
/// an empty field.
double column_mass_fraction(const world::InformationField& field, std::span<const std::uint32_t> columns);

/// How a true target appears in a frame: the pixels of the instance of `targets` that covers the
/// most, and whether that instance's pixels stay off the frame's border (its box inside the frame).
struct TargetInView {
  std::size_t pixels = 0;
  bool inside = false;
};
TargetInView target_in_view(const sim::RgbFrame& frame, std::span<const sim::InstanceId> targets);

/// The fraction of `field`'s mass on the voxels `frame`'s pixels show (per-pixel voxel keys
/// where the depth is > 0, each voxel once); 0 for an empty field.
double pixel_mass_fraction(const sim::RgbFrame& frame, const world::InformationField& field);

/// Judges `frame` for a question whose true answer is `truth_yes`: `targets` are the label
/// instances of the true targets (empty for a "no"), `prior_field` the location's target field
/// on the prior M3D, `true_field` the same descriptor's field on the true world (both with keys
/// of resolution `resolution`). Throws InvalidArgument for invalid options or a frame whose
/// label, depth and voxel images do not have width · height pixels.
Verdict judge(const sim::RgbFrame& frame, bool truth_yes, std::span<const sim::InstanceId> targets,
              const world::InformationField& prior_field, const world::InformationField& true_field, double resolution,
              const JudgeOptions& options = {});

}  // namespace qaview::experiment
