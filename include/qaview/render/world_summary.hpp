#pragma once
/// @file
/// A world for people: a text summary (what the map, the annotations, the knowledge base and the
/// prior hold, with the picture's colours) and the annotated map picture.

#include <string>

#include "qaview/render/image.hpp"
#include "qaview/world/voxel_map.hpp"
#include "qaview/world/world.hpp"

namespace qaview::render {

/// Lines describing `world` and its 3D prior `prior`: the map's size, resolution and cell counts;
/// the locations by category (with the picture's tint colour) and each location's names; the
/// target symbols with their number of priors (with the picture's dot colour); the structures;
/// the knowledge base's locations, targets and people; the prior's occupied voxels and bounds.
std::string world_summary(const world::World& world, const world::VoxelMap& prior);

/// M2D in map_server greys, `scale` pixels per cell, with the semantic map drawn on it
/// (draw_semantics). Throws InvalidArgument for scale < 1.
Image world_figure(const world::World& world, int scale = 1);

}  // namespace qaview::render
