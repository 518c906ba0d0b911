#pragma once
/// @file
/// P(I | x, z) of a scene: the information field of one descriptor z = (l, t) over the scene's
/// location (a world's, or the region given) and target prior, on any M3D of it (the prior, the
/// robot's updated map, the truth).

#include "qaview/base/scene.hpp"
#include "qaview/world/information_field.hpp"

namespace qaview::base {

/// P(I | x, z) on `voxels` for one descriptor of the scene: over the world's location and target
/// priors, or over the scene's region (`any` = uniform; other targets need the world's priors).
/// A state of a place (a target of kind `state`: "Was the breakout area occupied?") without a
/// prior of its own shows in whoever is there: it is weighed by the `person` prior.
/// Throws InvalidArgument for an unknown location or a target without a prior.
world::InformationField scene_field(const Scene& scene, const world::VoxelMap& voxels, const world::Descriptor& z);
/// What scene_field() computes once per descriptor (the location's cells, the target's prior):
/// world::compute_information_field(voxels, scene.map.geometry(), scene_field_inputs(scene, z))
/// equals scene_field(scene, voxels, z). Throws as scene_field().
world::FieldInputs scene_field_inputs(const Scene& scene, const world::Descriptor& z);
/// The descriptor whose prior scene_field() weighs `z` with (z itself, or the `person` prior's for
/// a state target): descriptors with the same one have the same field.
world::Descriptor field_descriptor(const Scene& scene, const world::Descriptor& z);

}  // namespace qaview::base
