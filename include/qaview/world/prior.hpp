#pragma once
/// @file
/// The 3D prior: W → M3D by extrusion, as in the paper.

#include <cstdint>
#include <map>
#include <string>

#include "qaview/world/occupancy_map.hpp"
#include "qaview/world/semantic_map.hpp"
#include "qaview/world/voxel_map.hpp"

namespace qaview::world {

/// Gaussian size and height of one semantic class of object (metres).
struct ObjectClassPrior {
  double height_mean_m = 0.75;   ///< top of the object above the floor
  double height_sigma_m = 0.05;
  double size_mean_m = 0.5;      ///< side of the object's square footprint (Point targets)
  double size_sigma_m = 0.1;
  double elevation_mean_m = 0.0; ///< bottom of the object above the floor
  double elevation_sigma_m = 0.0;
};

/// Options of build_prior(). Defaults are the paper's.
struct PriorOptions {
  double wall_height_m = 2.0;         ///< occupied M2D cells and `wall` structures, metres
  double window_height_m = 0.85;      ///< `window` structures: occupied up to this height
  double closed_door_height_m = 2.0;  ///< `door` structures with state closed
  double open_door_height_m = 0.0;    ///< `door` structures with state open (0 = nothing)
  double floor_z_m = 0.0;             ///< z of the floor
  /// Per-class Gaussians for furniture and object targets; `default` is used for unknown classes.
  /// The defaults are documented in prior.cpp (desk, table, chair, shelf, whiteboard, sofa,
  /// counter, printer, fridge, stapler, food, mail, package, default).
  std::map<std::string, ObjectClassPrior> classes = default_object_classes();
  std::uint64_t seed = 0;             ///< seed of the size/height samples (deterministic)

  /// The documented default class table.
  static std::map<std::string, ObjectClassPrior> default_object_classes();
  /// Empty when valid, else the reason naming the field.
  std::string validate() const;
};

/// Builds M3D from W: walls from occupied M2D cells, then windows, doors and objects from the
/// semantic map. Deterministic for a given options.seed. Throws InvalidArgument on invalid options.
VoxelMap build_prior(const OccupancyMap& map, const SemanticMap& semantics, const PriorOptions& options = {});

}  // namespace qaview::world
