#pragma once
// The occupied voxels of an octree as chunked column bitsets, and their greedy face mesh (private).
//
// A chunk holds C × C columns (x, y) of C = chunk_voxels ≤ 64 finest voxels; a column is a
// bitset over z keys [z_lo, z_lo + 64 · words). Face extraction is word arithmetic (a voxel's
// face is exposed when the neighbour's bit is clear), and merging exposed faces into maximal
// rectangles runs on 64-bit rows, so meshing costs O(columns · words + faces), not hash lookups.

#include <cstddef>
#include <cstdint>
#include <map>
#include <vector>

#include <octomap/OcTree.h>

namespace qaview::visibility::detail {

/// A merged rectangle of exposed faces: direction (axis, sign), owning voxels' key on `axis`,
/// in-plane key ranges [u0, u1] × [v0, v1] (u, v = the other two axes in increasing order).
struct Rect {
  std::uint8_t axis = 0;
  std::uint8_t positive = 0;  ///< face normal points to +axis
  std::uint16_t slice = 0;
  std::uint16_t u0 = 0, u1 = 0, v0 = 0, v1 = 0;
};

/// In-plane axes (u, v) of a face normal to `axis`, in increasing order.
inline void other_axes(int axis, int& u, int& v) noexcept {
  u = axis == 0 ? 1 : 0;
  v = axis == 2 ? 1 : 2;
}

/// Chunk id of column (kx, ky): (kx / C) << 16 | (ky / C).
using ChunkId = std::uint32_t;

class VoxelChunks {
public:
  VoxelChunks() = default;
  /// Reads every occupied leaf of `tree` (coarse leaves expanded to the finest voxels).
  /// `chunk_voxels` in [1, 64].
  VoxelChunks(const octomap::OcTree& tree, int chunk_voxels);

  /// Re-reads the columns of every chunk overlapping the key box [kx0, kx1] × [ky0, ky1] and
  /// returns those chunks' ids (also the ones now empty). Returns false, changing nothing, when
  /// an occupied voxel there lies outside the z range (the caller then rebuilds from scratch).
  bool reload(const octomap::OcTree& tree, unsigned kx0, unsigned kx1, unsigned ky0, unsigned ky1,
              std::vector<ChunkId>& touched);

  /// True when voxel (kx, ky, kz) is occupied.
  bool occupied(unsigned kx, unsigned ky, unsigned kz) const noexcept;

  /// The exposed faces of a chunk's voxels merged into maximal rectangles (greedy: grow along u,
  /// then along v; never across the chunk's x/y borders). Adds the number of exposed faces to `faces`.
  std::vector<Rect> mesh(ChunkId id, std::size_t& faces) const;

  /// Ids of the non-empty chunks, ascending.
  std::vector<ChunkId> ids() const;
  bool contains(ChunkId id) const noexcept { return chunks_.count(id) != 0; }
  ChunkId chunk_of(unsigned kx, unsigned ky) const noexcept { return ((kx / chunk_) << 16) | (ky / chunk_); }
  unsigned chunk_voxels() const noexcept { return chunk_; }
  std::size_t occupied_count() const noexcept;
  std::size_t memory_bytes() const noexcept;

private:
  struct Chunk {
    std::vector<std::uint64_t> bits;  // column (x − x0) + (y − y0) · C, then `words` words
    std::size_t count = 0;            // occupied voxels
  };
  const std::uint64_t* column(unsigned kx, unsigned ky) const noexcept;
  // Sets the bits of the occupied leaves of `tree` within [lo, hi]; false when one falls outside the z range.
  bool fill(const octomap::OcTree& tree, const octomap::OcTreeKey& lo, const octomap::OcTreeKey& hi,
            std::map<ChunkId, Chunk>& out) const;

  unsigned chunk_ = 64;
  unsigned z_lo_ = 0;
  unsigned words_ = 1;
  std::map<ChunkId, Chunk> chunks_;
};

}  // namespace qaview::visibility::detail
