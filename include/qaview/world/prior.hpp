#pragma once
/// @file
/// The 3D prior: W → M3D by extrusion, as in the paper.

#include <array>
#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "qaview/core/progress.hpp"
#include "qaview/core/validation.hpp"

#include "qaview/world/knowledge_base.hpp"
#include "qaview/world/occupancy_map.hpp"
#include "qaview/world/semantic_map.hpp"
#include "qaview/world/voxel_map.hpp"
#include "qaview/world/world.hpp"

namespace qaview::world {

/// Gaussian size and height of one semantic class of object (metres). Samples are drawn
/// independently per object and clamped: heights and elevations to >= 0, sizes to >= one voxel;
/// an object spans [elevation, max(height, elevation + one voxel)] above the floor.
struct ObjectClassPrior {
  double height_mean_m = 0.75;     ///< top of the object above the floor
  double height_sigma_m = 0.05;    ///< its standard deviation
  double size_mean_m = 0.5;        ///< side of the object's square footprint (Point targets)
  double size_sigma_m = 0.1;       ///< its standard deviation
  double elevation_mean_m = 0.0;   ///< bottom of the object above the floor
  double elevation_sigma_m = 0.0;  ///< its standard deviation
};

/// Options of build_prior(). Defaults are the paper's.
///
/// Per M2D cell the column is set by precedence, the more specific annotation winning: occupied
/// cells and `wall` structures (walls only raise a column) < `window` structures < `door`
/// structures (closed: closed_door_height_m; open: open_door_height_m, 0 = the column is
/// cleared). Furniture and Point targets of object classes are then added on top; targets in
/// `non_object_targets` and Polygon targets are not objects. The rules in full:
/// docs/design/prior.md.
struct PriorOptions {
  double wall_height_m = 2.0;         ///< occupied M2D cells and `wall` structures, metres
  double window_height_m = 0.85;      ///< `window` structures: occupied up to this height
  double closed_door_height_m = 2.0;  ///< `door` structures with state closed
  double open_door_height_m = 0.0;    ///< `door` structures with state open (0 = nothing)
  double floor_z_m = 0.0;             ///< z of the floor
  double resolution_m = 0.05;         ///< voxel side of the built M3D, metres, in [0.001, 10]
  /// The tallest column or object above the floor, metres: a height above it (a structure's
  /// `height_m`, an option's) is refused as a unit mistake rather than filled (a 750 m desk costs
  /// minutes). floor_z_m + max_height_m must lie inside the octree's z range (±2^15·resolution_m).
  double max_height_m = 20.0;
  /// Per-class Gaussians for furniture and object targets; `default` (required) is used for
  /// unknown classes. The default table: docs/formats/prior-classes.md.
  std::map<std::string, ObjectClassPrior> classes = default_object_classes();
  /// Point-target symbols that are not objects and stay out of the prior (see
  /// add_non_object_targets() to take them from a knowledge base).
  std::set<std::string> non_object_targets = {"person", "people", "any"};
  std::uint64_t seed = 0;  ///< seed of the size/height samples (std::mt19937_64; deterministic)

  /// The default class table (docs/formats/prior-classes.md).
  static std::map<std::string, ObjectClassPrior> default_object_classes();
  /// std::nullopt when valid, else the field at fault and why.
  Validation validate() const;
};

/// Which annotation wrote a box of prior voxels (build_prior()'s optional output).
struct PriorSource {
  enum class Kind : std::uint8_t {
    MapCell,    ///< an occupied M2D cell (no structure set its column)
    Structure,  ///< semantics.structures[index]: the wall, window or door that set the column, or furniture
    Target,     ///< semantics.targets[index]: an object target
  };
  Kind kind = Kind::MapCell;
  std::uint32_t index = 0;  ///< index into the semantic map's structures or targets (0 for MapCell)
  friend bool operator==(const PriorSource&, const PriorSource&) = default;
};

/// A box of voxel keys the prior filled, and what filled it: keys `min` to `max - 1` on each axis
/// (finest-resolution octree keys; a box is never empty).
struct PriorSourceBox {
  std::array<std::uint16_t, 3> min{0, 0, 0};
  std::array<std::uint32_t, 3> max{0, 0, 0};  ///< exclusive (may be 65536)
  PriorSource source;
};

/// Adds the knowledge base's `person` and `state` target symbols to options.non_object_targets,
/// so that only targets of kind `object` become objects of the prior.
void add_non_object_targets(PriorOptions& options, const KnowledgeBase& knowledge);

/// Builds M3D from W: walls from occupied M2D cells, then windows, doors and objects from the
/// semantic map (see PriorOptions for the rules). A voxel is occupied when its centre lies in an
/// extruded cell and in [floor + bottom, floor + top), so a 2.0 m wall is 40 voxels of 0.05 m; the
/// cells of a rotated map (MapGeometry::yaw) are rotated squares in the axis-aligned octree, and
/// Point targets' boxes turn with them.
/// Samples are drawn in semantic-map order (structures, then targets), so the result is
/// deterministic for a given options.seed. The tree is pruned. Throws InvalidArgument on invalid
/// options, and on inputs out of range, checked before anything is filled (naming the structure
/// or target and the field, with metres in the message): the map's extent (origin and far corner)
/// and every Point target must lie inside the octree's xy range (±2^15·resolution_m metres,
/// 1638.4 m at 0.05 m), every height at most options.max_height_m. Polls `progress` for cancel
/// (qaview::Cancelled).
/// @param[out] sources when given, receives every box of voxels written, in the order written:
///   first one box per column (the M2D cell or the structure that decided its top), then the
///   furniture's cells, then the object targets. A voxel can lie in several boxes (an object on a
///   desk); the later box is the more specific annotation. The union of the boxes is exactly the
///   set of occupied voxels. Used to label what each voxel is (e.g. the ground truth's labels).
VoxelMap build_prior(const OccupancyMap& map, const SemanticMap& semantics, const PriorOptions& options = {},
                     std::vector<PriorSourceBox>* sources = nullptr, const Progress& progress = {});

/// Builds M3D from a loaded world: as above, with the knowledge base's person and state targets
/// excluded from the objects (add_non_object_targets()), which is what a world's prior should be.
/// Inputs out of range are a FormatError naming the map YAML's `origin` or the semantic map's
/// structure or target.
VoxelMap build_prior(const World& world, PriorOptions options = {}, const Progress& progress = {});

}  // namespace qaview::world
