#pragma once
// octomap's coordToKeyChecked without its undefined behaviour: octomap casts the scaled
// coordinate to int before its range test, so a far point (1e10 m, from a hostile depth frame)
// overflows the cast. These test the octree's range first; inside it they are octomap's.
#include <octomap/OcTree.h>

namespace qaview::world::detail {

/// Whether coordinate `c` (metres) can have a key in `tree` (false for NaN).
inline bool in_key_range(const octomap::OcTree& tree, double c) noexcept {
  const double limit = tree.getResolution() * 32768.0;  // 2^15 voxels either side of 0
  return c >= -limit && c < limit;
}

/// coordToKeyChecked of one coordinate.
inline bool checked_key(const octomap::OcTree& tree, double c, octomap::key_type& key) {
  return in_key_range(tree, c) && tree.coordToKeyChecked(c, key);
}

/// coordToKeyChecked of a point.
inline bool checked_key(const octomap::OcTree& tree, const octomap::point3d& p, octomap::OcTreeKey& key) {
  for (unsigned i = 0; i < 3; ++i)
    if (!in_key_range(tree, p(i))) return false;
  return tree.coordToKeyChecked(p, key);
}

}  // namespace qaview::world::detail
