#pragma once
/// @file
/// The picture of the paper's Fig. 2: the goodness φG as a colour map over the occupancy map,
/// with the places (and optionally their adjacency and the Voronoi skeleton) on top.

#include "qaview/render/image.hpp"
#include "qaview/topology/distance_fields.hpp"
#include "qaview/topology/potentials.hpp"
#include "qaview/topology/topological_map.hpp"
#include "qaview/world/occupancy_map.hpp"

namespace qaview::topology {

/// What to draw.
struct RenderOptions {
  int scale = 1;               ///< pixels per map cell, >= 1
  bool draw_edges = false;     ///< adjacency as thin lines
  bool draw_skeleton = true;   ///< the Voronoi skeleton (needs `fields`)
  double place_radius_px = 3;  ///< radius of a place's disc, pixels (before scaling)
};

/// Draws the picture. Free cells are white, occupied black, unknown grey; cells with φG > 0 show
/// colormap(φG); the skeleton is light grey, edges orange, places red discs with a dark rim.
/// `fields` may be null (no skeleton). Image top row = the map's maximum y.
render::Image render_topology(const world::OccupancyMap& map, const PotentialMaps& potentials,
                              const TopologicalMap& topomap, const DistanceFields* fields = nullptr,
                              const RenderOptions& options = {});

}  // namespace qaview::topology
