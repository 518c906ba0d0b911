#pragma once
// The information field P(I|x,z) as a lookup table of fixed-point weights (private).
//
// Scores are sums of weights. Summed as doubles they would depend on the order the voxels are
// visited (direct casting, the index, an updated index, the thread count); summed as integers
// (each weight scaled to 2^40 of the field's largest and rounded) they do not, so every path
// gives bit-identical scores: score = Σ fixed · scale.

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "qaview/world/information_field.hpp"
#include "visibility/detail/key_table.hpp"

namespace qaview::visibility::detail {

/// The fixed-point unit: the field's largest weight is 2^40.
inline constexpr double kFixedScale = 1099511627776.0;  // 2^40

/// The voxels of a field with a positive, finite weight, each once (the first occurrence of a
/// repeated key wins), with their fixed-point weights and their key bounding box.
struct FieldTable {
  KeyTable table{16};                                            ///< packed key → slot in `keys` and `fixed`
  std::vector<PackedKey> keys;                                   ///< the weighted voxels, in the field's order
  std::vector<std::int64_t> fixed;                               ///< llround(weight / largest weight · 2^40), per slot
  double scale = 0;                                              ///< score = Σ fixed · scale (largest weight / 2^40)
  unsigned lo[3] = {0xFFFF, 0xFFFF, 0xFFFF}, hi[3] = {0, 0, 0};  ///< key box (inclusive) of the voxels

  /// No voxel with a positive finite weight.
  bool empty() const noexcept { return fixed.empty(); }

  /// The key lies within the key box (only such keys can carry a weight).
  bool in_box(PackedKey p) const noexcept {
    const unsigned k0 = static_cast<unsigned>(p >> 32), k1 = static_cast<unsigned>((p >> 16) & 0xFFFF),
                   k2 = static_cast<unsigned>(p & 0xFFFF);
    return k0 >= lo[0] && k0 <= hi[0] && k1 >= lo[1] && k1 <= hi[1] && k2 >= lo[2] && k2 <= hi[2];
  }

  /// Distance (metres) from `p` (map frame, metres) to the box spanned by the weighted voxels'
  /// centres, on an octree of `resolution` metres; 0 inside it. Undefined for an empty table.
  double distance_to(const Eigen::Vector3d& p, double resolution) const noexcept;
};

/// The table of `field` (empty, scale 0, when no weight is positive and finite).
FieldTable make_field_table(const world::InformationField& field);

}  // namespace qaview::visibility::detail
