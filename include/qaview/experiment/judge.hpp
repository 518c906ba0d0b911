#pragma once
/// @file
/// The judge of Experiment I: does a returned image answer its question? Computed from the
/// ground truth instead of a user study (docs: benchmarks/answering/README.md).
///
/// - True answer "yes": the image is decisive when the true target instances (the person at
///   their desk, anyone in the room, the stapler) cover at least `min_target_pixels` pixels of
///   its label image.
/// - True answer "no": decisive when the image shows, unoccluded, at least
///   `min_prior_mass_fraction` of the target-prior mass of the location (the prior's
///   information field: the cells where the target would be). A field voxel counts as shown
///   when its centre projects into the image within `max_distance_m` and the pixel's true depth
///   does not end in front of it (the label image's depth, within `depth_tolerance_m`).
///
/// Beside the verdict, the fraction of the TRUE information mass the image shows: the weights,
/// in the field computed on the true world, of the voxels the image's pixels show.

#include <cstddef>
#include <span>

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
  double prior_mass_shown = 0;    ///< fraction of the prior field's mass shown unoccluded, [0, 1]
  double true_mass_shown = 0;     ///< fraction of the true field's mass on voxels the pixels show, [0, 1]
};

/// The fraction of `field`'s mass (keys of an octree of resolution `resolution`, metres) shown
/// unoccluded by `frame` (its pose, intrinsics and per-pixel depth); 0 for an empty field.
double shown_mass_fraction(const sim::RgbFrame& frame, const world::InformationField& field, double resolution,
                           const JudgeOptions& options = {});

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
