#pragma once
/// @file
/// The example office floor: a deterministic generator of W = (M2D, MS, D) and of a ground-truth
/// 3D world that differs from the prior the way a real building does.
///
/// Layout of one 40 m × 24 m tile (map frame, metres; the first tile's lower-left corner is the
/// origin; walls are centred on the coordinates given, 0.2 m exterior, 0.1 m interior):
///
/// ```
///  y=24 +------+------+-- ... --+----+  +------+-- ... --+------+
///       | cse121 ... cse126 (north row)   |  | cse127 ... cse132         |
///  19.6 +--d---+--d---+         +--d-+  +--d---+         +--d---+
///       |            north corridor            (17.4 .. 19.6)        |
///  17.4 +---d-------+--d------+-------+     +--d---+ ... +--d---+
///       | conference | kitchen | break- |  c  | cse115 ... cse120   |
///  12.0 +------------+---------+ out    |  e  +------+ ... +------+
///       | robotics lab (windows)| area  |  n  | cse109 ... cse114   |
///   6.6 +--www--www--www---d---+-------+  t  +--d---+ ... +--d---+
///       |            south corridor            (4.4 .. 6.6)          |
///   4.4 +--d---+ ... +--d---+           +--d--+--d--+--d--+--d-+--d-+
///       | cse101 ... cse106 (south row) |     |recep|mail |print|107|108|
///   y=0 +------+ ... +------+-----------+-----+-----+-----+-----+---+---+
///      x=0                            18   20.2                         40
/// ```
/// The central corridor (x 18 .. 20.2) runs the full height; the breakout area opens onto it.
/// Larger floors (`scale` K) lay K tiles out in a near-square grid whose corridors join; the
/// first tile keeps the symbols of the knowledge tables, tile t ≥ 1 renumbers its offices
/// `cse<t+1>01 ...` and suffixes its other rooms with `_<t+1>`.

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>
#include "qaview/core/validation.hpp"

#include <Eigen/Core>

#include "qaview/world/knowledge_base.hpp"
#include "qaview/world/occupancy_map.hpp"
#include "qaview/world/prior.hpp"
#include "qaview/world/semantic_map.hpp"
#include "qaview/world/voxel_map.hpp"

namespace qaview::examples {

/// Width of one tile of the floor along x, metres.
inline constexpr double kTileWidth = 40.0;
/// Height of one tile of the floor along y, metres.
inline constexpr double kTileHeight = 24.0;

/// Options of generate_building().
struct BuildingOptions {
  std::uint64_t seed = 1;                    ///< seed of the ground truth (doors, people, objects)
  int scale = 1;                             ///< area multiplier K ≥ 1: number of 40 × 24 m tiles
  double resolution_m = 0.05;                ///< M2D cell size, metres (must divide 0.05 m geometry: 0.05)
  double door_closed_probability = 0.3;      ///< per door, in the ground truth
  double person_present_probability = 0.55;  ///< per person with an office, in the ground truth

  /// std::nullopt when valid, else the field at fault and why.
  Validation validate() const;
};

/// A door of the layout (every room has one; the reception has an open counter instead).
struct DoorRecord {
  std::string id;        ///< structure id, e.g. `door_cse101`
  std::string location;  ///< location symbol of the room it belongs to
  Eigen::Vector2d a, b;  ///< ends of the opening on the wall centreline, map frame, metres
};

/// A person standing or sitting somewhere in the ground truth: a 0.4 × 0.4 m box.
struct PersonPresence {
  std::string person;      ///< full name (empty for a visitor who is not in the knowledge base)
  std::string location;    ///< location symbol
  Eigen::Vector2d center;  ///< box centre, map frame, metres
  double height_m = 1.7;   ///< box top above the floor
};

/// An object of the ground truth: present where the prior expects it, absent, or added.
struct ObjectPresence {
  std::string object;      ///< target symbol or furniture class (e.g. `stapler`, `whiteboard`)
  std::string location;    ///< location symbol
  Eigen::Vector2d center;  ///< map frame, metres
  bool present = true;     ///< false: the prior has it there but the truth does not
  bool in_prior = true;    ///< false: an addition the prior knows nothing about
};

/// How the ground truth differs from the prior (written to truth.json).
struct GroundTruth {
  std::vector<std::string> closed_doors;       ///< door ids closed in the truth (open in the prior)
  std::vector<PersonPresence> people_present;  ///< people in the building
  std::vector<std::string> people_absent;      ///< people with an office who are not in
  std::vector<ObjectPresence> objects;         ///< objects present / absent / added
};

/// The generated floor: W = (M2D, MS, D) and the ground-truth differences.
struct Building {
  int tiles = 1;    ///< number of tiles (= options.scale)
  int tiles_x = 1;  ///< grid columns
  int tiles_y = 1;  ///< grid rows
  world::OccupancyMap map;
  world::SemanticMap semantics;
  world::KnowledgeBaseContents knowledge;
  std::vector<DoorRecord> doors;
  GroundTruth truth;
};

/// Generates the floor from the knowledge tables (`tables`: the CSV contents of
/// examples/building/data; locations of tiles ≥ 1 are added to the knowledge). Deterministic for
/// options.seed. Throws InvalidArgument on invalid options and when the tables and the layout do
/// not name the same locations.
Building generate_building(const world::KnowledgeBaseContents& tables, const BuildingOptions& options = {});

/// The ground-truth 3D world: build_prior() of the floor with the truth's door states and without
/// its absent objects, plus the people and added objects as occupied boxes.
world::VoxelMap build_ground_truth(const Building& building, const world::PriorOptions& prior = {});

/// truth.json: the GroundTruth as JSON (doors, people, objects), pretty-printed.
std::string ground_truth_json(const Building& building);

/// Writes floor.yaml + floor.pgm, floor.geojson, knowledge.sqlite, world.yaml, truth.bt and
/// truth.json into `dir` (created if needed), each atomically.
void write_building(const Building& building, const std::filesystem::path& dir, const world::PriorOptions& prior = {});

}  // namespace qaview::examples
