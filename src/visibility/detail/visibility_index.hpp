#pragma once
// The visibility index (private): per viewpoint, the ids of the voxels it sees and how many of
// its rays hit each, so that a question is a sparse sum per viewpoint instead of a cast.
//
// Voxels get ids in key order when they first enter the index (all of them at build time, the
// new ones after each update): a viewpoint's list sorted by key is then sorted by id, and the
// ids of a region's voxels form a narrow window. Ray counts make updates exact: an update adds
// or removes single rays' hits (net deltas) and a voxel leaves a list when its count reaches 0.
//
// A ViewpointScorer owns one; store(), merge() and clear() of distinct viewpoints may run in
// parallel, everything that gives ids may not.

#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "visibility/detail/field_table.hpp"
#include "visibility/detail/key_table.hpp"

namespace qaview::visibility::detail {

/// A viewpoint's visible voxels with the number of its rays that hit each, sorted by key.
struct KeyCounts {
  std::vector<PackedKey> keys;
  std::vector<std::uint32_t> counts;
};

/// Sorts `keys` (the hits of a viewpoint's rays, with repetitions) and run-length encodes them
/// into `out`; `tmp` is scratch space.
void count_keys(std::vector<PackedKey>& keys, std::vector<PackedKey>& tmp, KeyCounts& out);

/// One viewpoint's visible voxels with ray counts, as cast.
struct ViewKeyCounts {
  std::size_t view = 0;  ///< index of the viewpoint
  KeyCounts hits;
};

/// The net change of the number of a viewpoint's rays that hit a voxel.
struct KeyDelta {
  PackedKey key = 0;
  long change = 0;  ///< never 0
};

/// One viewpoint's net changes, sorted by key.
struct ViewDelta {
  std::size_t view = 0;  ///< index of the viewpoint
  std::vector<KeyDelta> net;
};

/// The fixed-point weights of a field by voxel id over the window [lo, hi] of ids that carry
/// one: w[id − lo] is the weight, −1 where the voxel has none (0 is a valid tiny weight).
struct IdWeights {
  std::uint32_t lo = KeyTable::kNone, hi = 0;
  std::vector<std::int64_t> w;
  bool empty() const noexcept { return w.empty(); }
};

/// A viewpoint's sparse sum: Σ of the fixed-point weights of its listed voxels, and how many
/// of them carry a weight.
struct IdSum {
  std::int64_t sum = 0;
  std::size_t voxels = 0;
};

class VisibilityIndex {
public:
  /// Empties the index for `viewpoints` viewpoints (no ids; capacity for `expected_voxels`).
  void reset(std::size_t viewpoints, std::size_t expected_voxels);

  /// Gives ids to `keys`, after the existing ones in key order (deterministic); sorts and
  /// de-duplicates `keys`. None of them may have an id yet.
  void add_ids(std::vector<PackedKey>& keys);
  /// Gives ids (as add_ids) to the keys of `fresh` that have none.
  void add_missing_ids(const std::vector<ViewKeyCounts>& fresh);
  /// Gives ids (as add_ids) to the voxels that `nets` adds to some viewpoint and have none.
  void add_missing_ids(const std::vector<std::vector<ViewDelta>>& nets);
  /// The id of `p`, or KeyTable::kNone.
  std::uint32_t id(PackedKey p) const noexcept { return key_to_id_.find(p); }
  bool has_id(PackedKey p) const noexcept { return key_to_id_.contains(p); }

  /// Replaces the entries of viewpoint `view` by `hits` (every key must have an id).
  void store(std::size_t view, const KeyCounts& hits);
  /// Adds a viewpoint's net deltas (every key must have an id) to its ray counts; a voxel whose
  /// count reaches 0 leaves the list. Returns false, changing nothing, when a count would go
  /// negative (the deltas do not fit the list: the caller re-casts the viewpoint).
  bool merge(std::size_t view, const std::vector<KeyDelta>& net);
  /// Removes every entry of viewpoint `view`.
  void clear(std::size_t view) noexcept;

  /// Viewpoint `view`'s voxel ids (ascending) and the ray count of each.
  const std::vector<std::uint32_t>& ids(std::size_t view) const noexcept { return lists_[view]; }
  const std::vector<std::uint32_t>& counts(std::size_t view) const noexcept { return counts_[view]; }
  /// The packed keys of viewpoint `view`'s voxels, ascending.
  std::vector<PackedKey> keys(std::size_t view) const;

  /// The field's weights by id (empty when no voxel of the field has an id).
  IdWeights weights(const FieldTable& field) const;
  /// Viewpoint `view`'s sparse sum over `w`.
  IdSum sum(std::size_t view, const IdWeights& w) const noexcept;

  std::size_t viewpoints() const noexcept { return lists_.size(); }
  /// Σ over viewpoints of their listed voxels.
  std::size_t entries() const noexcept;
  /// Voxels with an id.
  std::size_t voxels() const noexcept { return id_keys_.size(); }
  /// Lists, ray counts, key table and id → key table, bytes (by capacity).
  std::size_t memory_bytes() const noexcept;

private:
  KeyTable key_to_id_{16};
  std::vector<PackedKey> id_keys_;                  // id → key
  std::vector<std::vector<std::uint32_t>> lists_;   // per viewpoint, ascending ids
  std::vector<std::vector<std::uint32_t>> counts_;  // per viewpoint, rays hitting each listed voxel
};

}  // namespace qaview::visibility::detail
