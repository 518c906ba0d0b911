#include "visibility/detail/voxel_chunks.hpp"

#include <algorithm>
#include <bit>

namespace qaview::visibility::detail {
namespace {

/// An occupied leaf: its lowest finest key and its width in finest voxels.
struct Leaf {
  octomap::OcTreeKey lo;
  unsigned width = 1;
};

std::vector<Leaf> occupied_leaves(const octomap::OcTree& tree, const octomap::OcTreeKey& lo,
                                  const octomap::OcTreeKey& hi) {
  std::vector<Leaf> out;
  if (tree.getRoot() == nullptr) return out;
  const unsigned max_depth = tree.getTreeDepth();
  for (auto it = tree.begin_leafs_bbx(lo, hi), end = tree.end_leafs_bbx(); it != end; ++it)
    if (tree.isNodeOccupied(*it)) out.push_back({it.getIndexKey(), 1u << (max_depth - it.getDepth())});
  return out;
}

/// Emits the maximal rectangles of one slice's face mask (`rows` rows of 64-bit u-masks),
/// clearing the mask: grow along u from the lowest set bit, then along v while the next row
/// holds the whole run.
void greedy(std::uint64_t* mask, unsigned rows, Rect proto, unsigned u_base, unsigned v_base, std::vector<Rect>& out) {
  for (unsigned v = 0; v < rows; ++v) {
    while (mask[v] != 0) {
      const unsigned u0 = static_cast<unsigned>(std::countr_zero(mask[v]));
      const std::uint64_t shifted = mask[v] >> u0;
      const unsigned len = shifted == ~std::uint64_t{0} ? 64 - u0 : static_cast<unsigned>(std::countr_one(shifted));
      const std::uint64_t run = (len >= 64 ? ~std::uint64_t{0} : ((std::uint64_t{1} << len) - 1)) << u0;
      unsigned ve = v;
      while (ve + 1 < rows && (mask[ve + 1] & run) == run) ++ve;
      for (unsigned y = v; y <= ve; ++y) mask[y] &= ~run;
      Rect r = proto;
      r.u0 = static_cast<std::uint16_t>(u_base + u0);
      r.u1 = static_cast<std::uint16_t>(u_base + u0 + len - 1);
      r.v0 = static_cast<std::uint16_t>(v_base + v);
      r.v1 = static_cast<std::uint16_t>(v_base + ve);
      out.push_back(r);
    }
  }
}

}  // namespace

VoxelChunks::VoxelChunks(const octomap::OcTree& tree, int chunk_voxels)
    : chunk_(static_cast<unsigned>(std::clamp(chunk_voxels, 1, 64))) {
  const auto leaves = occupied_leaves(tree, octomap::OcTreeKey(0, 0, 0), octomap::OcTreeKey(0xFFFF, 0xFFFF, 0xFFFF));
  unsigned zmin = 0xFFFF, zmax = 0;
  for (const Leaf& l : leaves) {
    zmin = std::min<unsigned>(zmin, l.lo[2]);
    zmax = std::max<unsigned>(zmax, l.lo[2] + l.width - 1);
  }
  if (leaves.empty()) zmin = zmax = 0x8000;
  // A margin of 8 voxels below and above lets updates grow a little without a rebuild.
  z_lo_ = zmin >= 8 ? zmin - 8 : 0;
  words_ = std::max(1u, (std::min(zmax + 8, 0xFFFFu) - z_lo_ + 64) / 64);
  fill(tree, octomap::OcTreeKey(0, 0, 0), octomap::OcTreeKey(0xFFFF, 0xFFFF, 0xFFFF), chunks_);
}

bool VoxelChunks::fill(const octomap::OcTree& tree, const octomap::OcTreeKey& lo, const octomap::OcTreeKey& hi,
                       std::map<ChunkId, Chunk>& out) const {
  const auto leaves = occupied_leaves(tree, lo, hi);
  for (const Leaf& l : leaves) {
    const unsigned z0 = std::max<unsigned>(l.lo[2], lo[2]), z1 = std::min<unsigned>(l.lo[2] + l.width - 1, hi[2]);
    if (z0 > z1) continue;
    if (z0 < z_lo_ || z1 >= z_lo_ + 64 * words_) return false;
  }
  const unsigned C = chunk_;
  ChunkId cached_id = ~ChunkId{0};
  Chunk* cached = nullptr;
  for (const Leaf& l : leaves) {
    const unsigned x0 = std::max<unsigned>(l.lo[0], lo[0]), x1 = std::min<unsigned>(l.lo[0] + l.width - 1, hi[0]);
    const unsigned y0 = std::max<unsigned>(l.lo[1], lo[1]), y1 = std::min<unsigned>(l.lo[1] + l.width - 1, hi[1]);
    const unsigned z0 = std::max<unsigned>(l.lo[2], lo[2]), z1 = std::min<unsigned>(l.lo[2] + l.width - 1, hi[2]);
    if (x0 > x1 || y0 > y1 || z0 > z1) continue;
    const unsigned b0 = z0 - z_lo_, b1 = z1 - z_lo_;
    for (unsigned x = x0; x <= x1; ++x)
      for (unsigned y = y0; y <= y1; ++y) {
        const ChunkId id = chunk_of(x, y);
        if (id != cached_id) {
          cached_id = id;
          cached = &out[id];
          if (cached->bits.empty()) cached->bits.assign(static_cast<std::size_t>(C) * C * words_, 0);
        }
        std::uint64_t* col = &cached->bits[(static_cast<std::size_t>(y % C) * C + x % C) * words_];
        for (unsigned w = b0 / 64; w <= b1 / 64; ++w) {
          const unsigned from = std::max(b0, w * 64) - w * 64, to = std::min(b1, w * 64 + 63) - w * 64;
          const std::uint64_t m = (to - from == 63 ? ~std::uint64_t{0} : ((std::uint64_t{1} << (to - from + 1)) - 1))
                                  << from;
          cached->count += static_cast<std::size_t>(std::popcount(m & ~col[w]));
          col[w] |= m;
        }
      }
  }
  return true;
}

bool VoxelChunks::reload(const octomap::OcTree& tree, unsigned kx0, unsigned kx1, unsigned ky0, unsigned ky1,
                         std::vector<ChunkId>& touched) {
  touched.clear();
  std::map<ChunkId, Chunk> fresh;
  const unsigned C = chunk_;
  for (unsigned cx = kx0 / C; cx <= kx1 / C; ++cx)
    for (unsigned cy = ky0 / C; cy <= ky1 / C; ++cy) {
      const octomap::OcTreeKey lo(static_cast<octomap::key_type>(cx * C), static_cast<octomap::key_type>(cy * C), 0);
      const octomap::OcTreeKey hi(static_cast<octomap::key_type>(std::min(cx * C + C - 1, 0xFFFFu)),
                                  static_cast<octomap::key_type>(std::min(cy * C + C - 1, 0xFFFFu)), 0xFFFF);
      if (!fill(tree, lo, hi, fresh)) return false;
      touched.push_back((cx << 16) | cy);
    }
  for (ChunkId id : touched) {
    auto it = fresh.find(id);
    if (it == fresh.end() || it->second.count == 0)
      chunks_.erase(id);
    else
      chunks_[id] = std::move(it->second);
  }
  return true;
}

const std::uint64_t* VoxelChunks::column(unsigned kx, unsigned ky) const noexcept {
  const auto it = chunks_.find(chunk_of(kx, ky));
  if (it == chunks_.end()) return nullptr;
  return &it->second.bits[(static_cast<std::size_t>(ky % chunk_) * chunk_ + kx % chunk_) * words_];
}

bool VoxelChunks::occupied(unsigned kx, unsigned ky, unsigned kz) const noexcept {
  if (kz < z_lo_ || kz >= z_lo_ + 64 * words_) return false;
  const std::uint64_t* col = column(kx, ky);
  const unsigned b = kz - z_lo_;
  return col != nullptr && ((col[b / 64] >> (b % 64)) & 1u) != 0;
}

std::vector<ChunkId> VoxelChunks::ids() const {
  std::vector<ChunkId> out;
  out.reserve(chunks_.size());
  for (const auto& [id, c] : chunks_) out.push_back(id);
  return out;
}

std::size_t VoxelChunks::occupied_count() const noexcept {
  std::size_t n = 0;
  for (const auto& [id, c] : chunks_) n += c.count;
  return n;
}

std::size_t VoxelChunks::memory_bytes() const noexcept {
  std::size_t n = 0;
  for (const auto& [id, c] : chunks_) n += c.bits.capacity() * sizeof(std::uint64_t) + sizeof(c) + 48;
  return n;
}

std::vector<Rect> VoxelChunks::mesh(ChunkId id, std::size_t& faces) const {
  std::vector<Rect> rects;
  const auto self = chunks_.find(id);
  if (self == chunks_.end()) return rects;
  const unsigned C = chunk_, W = words_, Z = 64 * W;
  const unsigned x0 = (id >> 16) * C, y0 = (id & 0xFFFF) * C;
  const std::vector<std::uint64_t> zero(W, 0);
  // Column at chunk-local (i, j), i, j in [−1, C]: own columns, neighbours' border columns, or empty.
  const std::uint64_t* own = self->second.bits.data();
  auto col = [&](int i, int j) -> const std::uint64_t* {
    if (i >= 0 && j >= 0 && i < static_cast<int>(C) && j < static_cast<int>(C))
      return own + (static_cast<std::size_t>(j) * C + static_cast<std::size_t>(i)) * W;
    const long kx = static_cast<long>(x0) + i, ky = static_cast<long>(y0) + j;
    if (kx < 0 || ky < 0 || kx > 0xFFFF || ky > 0xFFFF) return zero.data();
    const std::uint64_t* c = column(static_cast<unsigned>(kx), static_cast<unsigned>(ky));
    return c ? c : zero.data();
  };
  // Face masks: for x faces, per slice i (C) a row per z bit with u = y bits; for y faces per
  // slice j, rows z, u = x; for z faces per slice z, rows y, u = x. All zero between uses.
  std::vector<std::uint64_t> mask(static_cast<std::size_t>(std::max(C, Z)) * std::max(C, Z), 0);
  std::vector<std::uint64_t> face(W);
  auto scatter = [&](const std::uint64_t* f, std::size_t base, std::size_t stride, std::uint64_t bit) {
    for (unsigned w = 0; w < W; ++w)
      for (std::uint64_t m = f[w]; m != 0; m &= m - 1) {
        const unsigned b = w * 64 + static_cast<unsigned>(std::countr_zero(m));
        mask[base + b * stride] |= bit;
        ++faces;
      }
  };
  for (int axis = 0; axis < 3; ++axis) {
    for (int positive = 0; positive < 2; ++positive) {
      for (unsigned j = 0; j < C; ++j)
        for (unsigned i = 0; i < C; ++i) {
          const std::uint64_t* c = col(static_cast<int>(i), static_cast<int>(j));
          if (axis < 2) {
            const int d = positive ? 1 : -1;
            const std::uint64_t* n = axis == 0 ? col(static_cast<int>(i) + d, static_cast<int>(j))
                                               : col(static_cast<int>(i), static_cast<int>(j) + d);
            for (unsigned w = 0; w < W; ++w) face[w] = c[w] & ~n[w];
            // x faces: slice i, row z, bit j; y faces: slice j, row z, bit i.
            if (axis == 0)
              scatter(face.data(), static_cast<std::size_t>(i) * Z, 1, std::uint64_t{1} << j);
            else
              scatter(face.data(), static_cast<std::size_t>(j) * Z, 1, std::uint64_t{1} << i);
          } else {
            for (unsigned w = 0; w < W; ++w) {
              const std::uint64_t nb = positive ? (c[w] >> 1) | (w + 1 < W ? c[w + 1] << 63 : 0)
                                                : (c[w] << 1) | (w > 0 ? c[w - 1] >> 63 : 0);
              face[w] = c[w] & ~nb;
            }
            // z faces: slice z, row j, bit i.
            scatter(face.data(), j, C, std::uint64_t{1} << i);
          }
        }
      Rect proto;
      proto.axis = static_cast<std::uint8_t>(axis);
      proto.positive = static_cast<std::uint8_t>(positive);
      if (axis < 2) {
        for (unsigned s = 0; s < C; ++s) {
          proto.slice = static_cast<std::uint16_t>((axis == 0 ? x0 : y0) + s);
          greedy(&mask[static_cast<std::size_t>(s) * Z], Z, proto, axis == 0 ? y0 : x0, z_lo_, rects);
        }
      } else {
        for (unsigned s = 0; s < Z; ++s) {
          proto.slice = static_cast<std::uint16_t>(z_lo_ + s);
          greedy(&mask[static_cast<std::size_t>(s) * C], C, proto, x0, y0, rects);
        }
      }
    }
  }
  return rects;
}

}  // namespace qaview::visibility::detail
