#include "visibility/detail/occupied_voxels.hpp"

#include <algorithm>

namespace qaview::visibility::detail {
namespace {

// Appends the finest voxels of the leaf at `it` that lie in [lo, hi] (keys, inclusive).
template <class Iterator>
void expand_leaf(const octomap::OcTree& tree, const Iterator& it, const octomap::OcTreeKey& lo,
                 const octomap::OcTreeKey& hi, std::vector<PackedKey>& out) {
  const unsigned depth = it.getDepth();
  const unsigned max_depth = tree.getTreeDepth();
  if (depth == max_depth) {
    const auto k = it.getKey();
    for (int a = 0; a < 3; ++a)
      if (k[a] < lo[a] || k[a] > hi[a]) return;
    out.push_back(pack(k));
    return;
  }
  const int n = 1 << (max_depth - depth);
  const double res = tree.getResolution();
  const auto c = it.getCoordinate();
  const double half = it.getSize() / 2;
  const octomap::OcTreeKey k0 = tree.coordToKey(octomap::point3d(static_cast<float>(c.x() - half + res / 2),
                                                                 static_cast<float>(c.y() - half + res / 2),
                                                                 static_cast<float>(c.z() - half + res / 2)));
  for (int i = 0; i < n; ++i) {
    const unsigned x = k0[0] + static_cast<unsigned>(i);
    if (x < lo[0] || x > hi[0]) continue;
    for (int j = 0; j < n; ++j) {
      const unsigned y = k0[1] + static_cast<unsigned>(j);
      if (y < lo[1] || y > hi[1]) continue;
      for (int l = 0; l < n; ++l) {
        const unsigned z = k0[2] + static_cast<unsigned>(l);
        if (z < lo[2] || z > hi[2]) continue;
        out.push_back(pack(x, y, z));
      }
    }
  }
}

}  // namespace

std::vector<PackedKey> occupied_voxels(const octomap::OcTree& tree) {
  return occupied_voxels(tree, octomap::OcTreeKey(0, 0, 0), octomap::OcTreeKey(0xFFFF, 0xFFFF, 0xFFFF));
}

std::vector<PackedKey> occupied_voxels(const octomap::OcTree& tree, const octomap::OcTreeKey& min_key,
                                       const octomap::OcTreeKey& max_key) {
  std::vector<PackedKey> out;
  if (tree.getRoot() == nullptr) return out;
  for (auto it = tree.begin_leafs_bbx(min_key, max_key), end = tree.end_leafs_bbx(); it != end; ++it)
    if (tree.isNodeOccupied(*it)) expand_leaf(tree, it, min_key, max_key, out);
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

}  // namespace qaview::visibility::detail
