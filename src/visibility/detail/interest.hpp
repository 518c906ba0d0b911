#pragma once
// The scorer's interest boxes (private): where the fields it scores can carry weight. A ray
// that cannot pass through one within the camera's range can never hit a weighted voxel, so it is
// never cast; a hit outside them is never indexed; and a change beyond the point where a ray
// leaves the last box cannot alter whether or where it hits inside one.
//
// A voxel belongs to the interest when its centre lies in a box (the key boxes); a ray is relevant
// when it meets a box grown by a voxel (the cube of a voxel whose centre lies in a box is within
// half a voxel of it; the rest covers float rounding).

#include <cstdint>
#include <span>
#include <vector>

#include <octomap/OcTree.h>
#include <Eigen/Core>

#include "qaview/world/voxel_map.hpp"
#include "visibility/detail/cast_units.hpp"
#include "visibility/detail/incremental_update.hpp"
#include "visibility/detail/key_table.hpp"

namespace qaview::visibility::detail {

/// An inclusive box of voxel keys.
struct KeyBox {
  unsigned lo[3] = {1, 1, 1}, hi[3] = {0, 0, 0};
  bool contains(PackedKey p) const noexcept {
    const unsigned k0 = static_cast<unsigned>(p >> 32), k1 = static_cast<unsigned>((p >> 16) & 0xFFFF),
                   k2 = static_cast<unsigned>(p & 0xFFFF);
    return k0 >= lo[0] && k0 <= hi[0] && k1 >= lo[1] && k1 <= hi[1] && k2 >= lo[2] && k2 <= hi[2];
  }
};

/// The interest boxes of a scorer over one octree; none: everything is of interest.
class Interest {
public:
  Interest() = default;
  /// From boxes in the map frame (metres; validated by the caller) over `tree`'s keys.
  Interest(std::span<const world::Box3> boxes, const octomap::OcTree& tree);

  /// False when there are no boxes (every ray relevant, every voxel of interest).
  bool restricts() const noexcept { return !grown_.empty(); }
  /// Whether the voxel's centre lies in a box (always true without boxes).
  bool contains(PackedKey p) const noexcept {
    if (!restricts()) return true;
    for (const KeyBox& b : keys_)
      if (b.contains(p)) return true;
    return false;
  }
  /// The farthest distance (metres, <= range) at which the ray origin + t·dir (dir a unit
  /// vector) leaves a grown box it enters within [0, range]; negative when it enters none.
  double exit_distance(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, double range) const noexcept;
  /// The boxes grown by a voxel (those a relevant ray meets).
  const std::vector<world::Box3>& grown() const noexcept { return grown_; }

private:
  std::vector<world::Box3> grown_;
  std::vector<KeyBox> keys_;
};

/// The rays of one cast unit that can pass through an interest box, and the box bounding their
/// segments up to where they leave the last one (grown by a voxel): a change outside it cannot
/// alter whether or where one of the unit's rays hits a voxel of interest.
struct UnitInterest {
  std::vector<std::uint32_t> rays;  ///< ray indices, ascending
  world::Box3 bounds;               ///< empty when no ray is relevant
};

/// Scratch space of unit_interest (reused across units).
struct InterestScratch {
  std::vector<std::uint32_t> candidates;
  std::vector<Eigen::Vector3f> dirs;
  ThroughScratch through;
};

/// The relevant rays of unit `u` as `caster` casts it. Only the rays whose angles admit a grown
/// box (rays_through, a superset) are tested exactly.
UnitInterest unit_interest(const UnitCaster& caster, const CastUnit& u, const Interest& interest, double resolution,
                           InterestScratch& scratch);

/// Marks every hit outside the interest as no hit.
void keep_interest_hits(std::span<RayHit> hits, const Interest& interest) noexcept;

}  // namespace qaview::visibility::detail
