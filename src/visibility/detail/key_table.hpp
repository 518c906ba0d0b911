#pragma once
// Packed voxel keys and a small open-addressing hash table keyed by them (private).

#include <algorithm>
#include <cstdint>
#include <vector>

#include <octomap/OcTreeKey.h>

#include "world/detail/voxel_key.hpp"

namespace qaview::visibility::detail {

// The packing is world/detail/voxel_key.hpp's; pack() and unpack() are its short names here.
using world::detail::PackedKey;

inline PackedKey pack(const octomap::OcTreeKey& k) noexcept {
  return world::detail::pack_key(k);
}
inline octomap::OcTreeKey unpack(PackedKey p) noexcept {
  return world::detail::unpack_key(p);
}
inline PackedKey pack(unsigned k0, unsigned k1, unsigned k2) noexcept {
  return world::detail::pack_key(k0, k1, k2);
}

/// Linear-probing hash map PackedKey → uint32 value, with backward-shift deletion.
class KeyTable {
public:
  static constexpr PackedKey kEmpty = ~PackedKey{0};  // never a valid packed key (bits 48..63 set)
  static constexpr std::uint32_t kNone = ~std::uint32_t{0};

  explicit KeyTable(std::size_t expected = 16) { rehash(capacity_for(expected)); }

  std::size_t size() const noexcept { return size_; }
  std::size_t memory_bytes() const noexcept { return keys_.capacity() * sizeof(PackedKey) + values_.capacity() * 4; }

  /// Value of `k`, or kNone.
  std::uint32_t find(PackedKey k) const noexcept {
    std::size_t i = slot(k);
    while (true) {
      const PackedKey s = keys_[i];
      if (s == k) return values_[i];
      if (s == kEmpty) return kNone;
      i = (i + 1) & mask_;
    }
  }
  bool contains(PackedKey k) const noexcept { return find(k) != kNone; }

  /// Inserts or overwrites.
  void insert(PackedKey k, std::uint32_t v) {
    if ((size_ + 1) * 2 > keys_.size()) rehash(keys_.size() * 2);
    std::size_t i = slot(k);
    while (keys_[i] != kEmpty && keys_[i] != k) i = (i + 1) & mask_;
    if (keys_[i] == kEmpty) ++size_;
    keys_[i] = k;
    values_[i] = v;
  }

  /// Removes `k` if present.
  void erase(PackedKey k) noexcept {
    std::size_t i = slot(k);
    while (keys_[i] != k) {
      if (keys_[i] == kEmpty) return;
      i = (i + 1) & mask_;
    }
    // Backward-shift deletion keeps probe chains intact without tombstones.
    std::size_t j = i;
    while (true) {
      j = (j + 1) & mask_;
      if (keys_[j] == kEmpty) break;
      const std::size_t home = slot(keys_[j]);
      // Move j into the hole at i when its home does not lie cyclically in (i, j].
      const bool between = (i <= j) ? (home > i && home <= j) : (home > i || home <= j);
      if (!between) {
        keys_[i] = keys_[j];
        values_[i] = values_[j];
        i = j;
      }
    }
    keys_[i] = kEmpty;
    --size_;
  }

private:
  static std::size_t capacity_for(std::size_t n) {
    std::size_t c = 16;
    while (c < 2 * n + 2) c *= 2;
    return c;
  }
  std::size_t slot(PackedKey k) const noexcept {
    k ^= k >> 29;
    k *= 0xbf58476d1ce4e5b9ULL;
    k ^= k >> 32;
    return static_cast<std::size_t>(k) & mask_;
  }
  void rehash(std::size_t capacity) {
    std::vector<PackedKey> old_keys(capacity, kEmpty);
    std::vector<std::uint32_t> old_values(capacity, 0);
    old_keys.swap(keys_);
    old_values.swap(values_);
    mask_ = capacity - 1;
    size_ = 0;
    for (std::size_t i = 0; i < old_keys.size(); ++i)
      if (old_keys[i] != kEmpty) insert(old_keys[i], old_values[i]);
  }

  std::vector<PackedKey> keys_;
  std::vector<std::uint32_t> values_;
  std::size_t mask_ = 0;
  std::size_t size_ = 0;
};

/// Sorts `keys` ascending and removes repetitions.
inline void sort_unique(std::vector<PackedKey>& keys) {
  std::sort(keys.begin(), keys.end());
  keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
}

/// Sorts packed keys ascending (LSD radix sort on the 48 key bits, 8 bits per pass, passes
/// where every key has the same digit skipped); `tmp` is scratch space.
inline void radix_sort(std::vector<PackedKey>& keys, std::vector<PackedKey>& tmp) {
  if (keys.size() < 64) {
    std::sort(keys.begin(), keys.end());
    return;
  }
  tmp.resize(keys.size());
  for (int shift = 0; shift < 48; shift += 8) {
    std::size_t count[257] = {};
    for (PackedKey k : keys) ++count[((k >> shift) & 0xFF) + 1];
    if (count[((keys[0] >> shift) & 0xFF) + 1] == keys.size()) continue;  // all the same digit
    for (int d = 0; d < 256; ++d) count[d + 1] += count[d];
    for (PackedKey k : keys) tmp[count[(k >> shift) & 0xFF]++] = k;
    keys.swap(tmp);
  }
}

/// A reusable set of packed keys for de-duplicating one viewpoint's hits: begin() empties it in
/// O(1) (generation stamps), insert() reports whether the key is new.
class SeenSet {
public:
  /// Starts a new set for up to `n` keys.
  void begin(std::size_t n) {
    std::size_t c = 64;
    while (c < 2 * n + 2) c *= 2;
    if (c > keys_.size()) {
      keys_.assign(c, 0);
      stamps_.assign(c, 0);
      mask_ = c - 1;
      stamp_ = 0;
    }
    if (++stamp_ == 0) {
      std::fill(stamps_.begin(), stamps_.end(), 0);
      stamp_ = 1;
    }
  }
  /// True when `k` was not in the set (and adds it).
  bool insert(PackedKey k) noexcept {
    std::uint64_t h = k ^ (k >> 29);
    h *= 0xbf58476d1ce4e5b9ULL;
    h ^= h >> 32;
    std::size_t i = static_cast<std::size_t>(h) & mask_;
    while (stamps_[i] == stamp_) {
      if (keys_[i] == k) return false;
      i = (i + 1) & mask_;
    }
    stamps_[i] = stamp_;
    keys_[i] = k;
    return true;
  }

private:
  std::vector<PackedKey> keys_;
  std::vector<std::uint32_t> stamps_;
  std::size_t mask_ = 0;
  std::uint32_t stamp_ = 0;
};

}  // namespace qaview::visibility::detail
