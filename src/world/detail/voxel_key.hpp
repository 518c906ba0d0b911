#pragma once
// A voxel key packed into 64 bits (private): k0 << 32 | k1 << 16 | k2, so the packed order is the
// keys' (x, y, z) order. The one spelling of the packing; where only a hash is needed, octomap's
// OcTreeKey::KeyHash (octomap::KeySet, unordered_map<OcTreeKey, T, OcTreeKey::KeyHash>) serves.
#include <cstdint>

#include <octomap/OcTreeKey.h>

namespace qaview::world::detail {

/// A packed voxel key: bits 32..47 k0, 16..31 k1, 0..15 k2 (bits 48..63 zero).
using PackedKey = std::uint64_t;

/// The packed key of (k0, k1, k2), each < 2^16.
constexpr PackedKey pack_key(unsigned k0, unsigned k1, unsigned k2) noexcept {
  return (static_cast<PackedKey>(k0) << 32) | (static_cast<PackedKey>(k1) << 16) | static_cast<PackedKey>(k2);
}
/// The packed key of `k`.
inline PackedKey pack_key(const octomap::OcTreeKey& k) noexcept {
  return pack_key(k[0], k[1], k[2]);
}
/// The key `p` packs (inverse of pack_key).
inline octomap::OcTreeKey unpack_key(PackedKey p) noexcept {
  return octomap::OcTreeKey(static_cast<octomap::key_type>(p >> 32), static_cast<octomap::key_type>((p >> 16) & 0xFFFF),
                            static_cast<octomap::key_type>(p & 0xFFFF));
}

}  // namespace qaview::world::detail
