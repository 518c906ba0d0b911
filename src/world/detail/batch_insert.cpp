#include "world/detail/batch_insert.hpp"

#include <algorithm>
#include <atomic>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <utility>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "world/detail/checked_key.hpp"

namespace qaview::world::detail {
namespace {

constexpr int kDepth = 16;

/// Spreads the 16 bits of v to every third bit (bit i → bit 3i).
std::uint64_t spread3(std::uint64_t v) noexcept {
  v &= 0xffff;
  v = (v | (v << 16)) & 0x0000ff0000ffULL;
  v = (v | (v << 8)) & 0x00f00f00f00fULL;
  v = (v | (v << 4)) & 0x0c30c30c30c3ULL;
  v = (v | (v << 2)) & 0x249249249249ULL;
  return v;
}

/// The octree's depth-first order: level by level from the root, child index x + 2y + 4z.
std::uint64_t morton(const octomap::OcTreeKey& k) noexcept {
  return spread3(k[0]) | (spread3(k[1]) << 1) | (spread3(k[2]) << 2);
}

/// Child index of `code` at tree depth d (0 = the root's children).
unsigned child_at(std::uint64_t code, int d) noexcept {
  return static_cast<unsigned>((code >> (3 * (kDepth - 1 - d))) & 7u);
}

/// A key as a cell of the grid of every key (strides kPackedStride).
std::size_t pack_cell(const octomap::OcTreeKey& k) noexcept {
  return std::size_t{k[0]} | (std::size_t{k[1]} << 16) | (std::size_t{k[2]} << 32);
}
constexpr std::ptrdiff_t kPackedStride[3] = {1, std::ptrdiff_t{1} << 16, std::ptrdiff_t{1} << 32};
octomap::OcTreeKey unpack_cell(std::size_t c) noexcept {
  return {static_cast<octomap::key_type>(c & 0xffff), static_cast<octomap::key_type>((c >> 16) & 0xffff),
          static_cast<octomap::key_type>(c >> 32)};
}

struct Item {
  std::uint64_t code;
  octomap::OcTreeKey key;
  bool hit;
};

VoxelState state_of(float log_odds, float threshold) noexcept {
  return log_odds >= threshold ? VoxelState::Occupied : VoxelState::Free;
}

/// Sorts items with distinct codes by code: an LSD radix sort over the bits that differ (the
/// codes of one frame's box share their high bits), 11 bits per pass, stable.
void sort_by_code(std::vector<Item>& items) {
  if (items.size() < 2) return;
  std::uint64_t any = 0;
  for (const Item& it : items) any |= it.code ^ items[0].code;
  const int bits = any == 0 ? 0 : 64 - std::countl_zero(any);
  constexpr int kDigit = 11;
  std::vector<Item> other(items.size());
  std::vector<std::uint32_t> count(std::size_t{1} << kDigit);
  for (int shift = 0; shift < bits; shift += kDigit) {
    std::fill(count.begin(), count.end(), 0u);
    for (const Item& it : items) ++count[(it.code >> shift) & ((1u << kDigit) - 1)];
    std::uint32_t sum = 0;
    for (auto& c : count) sum += std::exchange(c, sum);
    for (const Item& it : items) other[count[(it.code >> shift) & ((1u << kDigit) - 1)]++] = it;
    items.swap(other);
  }
}

/// Calls mark(cell) for every key octomap's computeRayKeys(origin, end) puts into its KeyRay, in
/// the same order: the same 3D DDA (Amanatides & Woo) with the same float and double arithmetic,
/// so the keys are identical, but without the KeyRay buffer. A key is a cell of a grid with the
/// given strides (x, y, z), e.g. the frame's key box (x fastest; strides 1, sx, sx·sy) or the
/// packed keys (1, 2^16, 2^32; pack_cell); `cell_origin` and `cell_end` are the ends' cells.
template <class Mark>
void ray_cells(const octomap::OcTree& tree, const octomap::point3d& origin, const octomap::point3d& end,
               const octomap::OcTreeKey& key_origin, std::size_t cell_origin, std::size_t cell_end,
               const std::ptrdiff_t (&stride)[3], Mark&& mark) {
  if (cell_origin == cell_end) return;
  mark(cell_origin);
  octomap::point3d direction = end - origin;
  const float length = static_cast<float>(direction.norm());
  direction /= length;
  const double resolution = tree.getResolution();
  std::ptrdiff_t step[3];
  double t_max[3], t_delta[3];
  for (unsigned i = 0; i < 3; ++i) {
    const int s = direction(i) > 0.0 ? 1 : (direction(i) < 0.0 ? -1 : 0);
    step[i] = s * stride[i];
    if (s != 0) {
      double border = tree.keyToCoord(key_origin[i]);
      border += static_cast<float>(s * resolution * 0.5);
      t_max[i] = (border - origin(i)) / direction(i);
      t_delta[i] = resolution / std::fabs(direction(i));
    } else {
      t_max[i] = t_delta[i] = std::numeric_limits<double>::max();
    }
  }
  // The walk keeps the cell (its index) and the three t_max in registers (an array indexed by
  // the axis keeps them in memory: a store-to-load chain per step). The axis is octomap's
  // choice: x if t_x < t_y and t_x < t_z, else z if t_x < t_y, else y if t_y < t_z, else z.
  double tx = t_max[0], ty = t_max[1], tz = t_max[2];
  const double dx = t_delta[0], dy = t_delta[1], dz = t_delta[2];
  const std::ptrdiff_t sx = step[0], sy = step[1], sz = step[2];
  const double stop = length;
  std::ptrdiff_t cell = static_cast<std::ptrdiff_t>(cell_origin);
  const std::ptrdiff_t last = static_cast<std::ptrdiff_t>(cell_end);
  while (true) {
    if (tx < ty) {
      if (tx < tz) {
        cell += sx;
        tx += dx;
      } else {
        cell += sz;
        tz += dz;
      }
    } else if (ty < tz) {
      cell += sy;
      ty += dy;
    } else {
      cell += sz;
      tz += dz;
    }
    if (cell == last) return;
    if (std::min(std::min(tx, ty), tz) > stop) return;
    mark(static_cast<std::size_t>(cell));
  }
}

/// The rays of one frame as (key, hit) items, de-duplicated with occupied end points winning.
std::vector<Item> trace(const octomap::OcTree& tree, std::span<const Eigen::Vector3f> points,
                        std::span<const Eigen::Vector3f> ground, const octomap::point3d& origin, double max_range,
                        bool merge) {
  // End of every ray (the point, or the range along it) and what its end point is: 1 a hit,
  // 0 only the ray's free space (beyond the range), 2 free too (a ground point).
  const std::size_t n = points.size() + ground.size();
  std::vector<octomap::point3d> ends(n);
  std::vector<std::uint8_t> hits(n);
  std::vector<std::uint8_t> inside(n);  // the end has a key (else its ray gives no key at all)
  std::vector<octomap::OcTreeKey> end_keys(n);
  octomap::OcTreeKey origin_key;
  if (!checked_key(tree, origin, origin_key)) return {};
  octomap::OcTreeKey lo = origin_key, hi = origin_key;
  const auto grow = [&](const octomap::OcTreeKey& key) {
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], key[a]);
      hi[a] = std::max(hi[a], key[a]);
    }
  };
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3f& q = i < points.size() ? points[i] : ground[i - points.size()];
    const octomap::point3d p(q.x(), q.y(), q.z());
    if (max_range < 0.0 || (p - origin).norm() <= max_range) {
      ends[i] = p;
      hits[i] = i < points.size() ? 1 : 2;
    } else {
      ends[i] = origin + (p - origin).normalized() * static_cast<float>(max_range);
      hits[i] = 0;
    }
    inside[i] = checked_key(tree, ends[i], end_keys[i]);
    if (inside[i]) grow(end_keys[i]);
  }
  // computeRayKeys never leaves the box of its two end keys (ends outside the octree produce no
  // keys at all), so the box of the origin and the in-range ends holds every key.
  const std::size_t sx = hi[0] - lo[0] + 1u, sy = hi[1] - lo[1] + 1u, sz = hi[2] - lo[2] + 1u;
  const std::size_t cells = sx * sy * sz;
  constexpr std::size_t kMaxGridCells = std::size_t{64} << 20;  // 2 x 64 MB of marks; else sort and merge
  std::vector<Item> items;
  if (cells <= kMaxGridCells) {
    // Two mark grids, free and occupied: every write stores the same constant, so plain
    // (relaxed atomic) stores from both threads lose nothing, and no read-modify-write is needed.
    std::vector<std::uint8_t> free_marks(cells, 0), hit_marks(cells, 0);
    const auto index = [&](const octomap::OcTreeKey& key) {
      return (static_cast<std::size_t>(key[2] - lo[2]) * sy + (key[1] - lo[1])) * sx + (key[0] - lo[0]);
    };
    const auto mark = [](std::vector<std::uint8_t>& grid, std::size_t c) {
      std::atomic_ref<std::uint8_t>(grid[c]).store(1, std::memory_order_relaxed);
    };
    const std::size_t origin_cell = index(origin_key);
    const std::ptrdiff_t stride[3] = {1, static_cast<std::ptrdiff_t>(sx), static_cast<std::ptrdiff_t>(sx * sy)};
    // The rays to trace: all of them, or with `merge` the first of each end voxel (in input
    // order, so the choice does not depend on the threads). Every ray's end is marked either way.
    std::vector<std::uint32_t> traced;
    traced.reserve(n);
    if (merge) {
      std::vector<std::uint8_t> seen(cells, 0);
      for (std::size_t i = 0; i < n; ++i) {
        if (!inside[i]) continue;
        std::uint8_t& s = seen[index(end_keys[i])];
        if (!s) traced.push_back(static_cast<std::uint32_t>(i));
        s = 1;
      }
    } else {
      for (std::size_t i = 0; i < n; ++i)
        if (inside[i]) traced.push_back(static_cast<std::uint32_t>(i));
    }
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, traced.size(), 256),
                      [&](const tbb::blocked_range<std::size_t>& r) {
                        for (std::size_t j = r.begin(); j != r.end(); ++j) {
                          const std::size_t i = traced[j];
                          ray_cells(tree, origin, ends[i], origin_key, origin_cell, index(end_keys[i]), stride,
                                    [&](std::size_t c) { mark(free_marks, c); });
                        }
                      });
    for (std::size_t i = 0; i < n; ++i)
      if (inside[i] && hits[i]) mark(hits[i] == 1 ? hit_marks : free_marks, index(end_keys[i]));
    // The marked voxels in key order (x fastest), eight cells at a time where none is marked.
    for (std::size_t c = 0; c < cells;) {
      if (c + 8 <= cells) {
        std::uint64_t f, h;
        std::memcpy(&f, free_marks.data() + c, 8);
        std::memcpy(&h, hit_marks.data() + c, 8);
        if ((f | h) == 0) {
          c += 8;
          continue;
        }
      }
      const std::size_t end = std::min(cells, c + 8);
      for (; c < end; ++c) {
        if (!free_marks[c] && !hit_marks[c]) continue;
        const std::size_t x = c % sx, y = (c / sx) % sy, z = c / (sx * sy);
        const octomap::OcTreeKey key(static_cast<octomap::key_type>(lo[0] + x),
                                     static_cast<octomap::key_type>(lo[1] + y),
                                     static_cast<octomap::key_type>(lo[2] + z));
        items.push_back({morton(key), key, hit_marks[c] != 0});
      }
    }
  } else {
    // A frame spread over a huge box (no range limit): collect, sort, keep one item per key.
    for (std::size_t i = 0; i < n; ++i) {
      if (!inside[i]) continue;
      const octomap::OcTreeKey& k = end_keys[i];
      ray_cells(tree, origin, ends[i], origin_key, pack_cell(origin_key), pack_cell(k), kPackedStride,
                [&](std::size_t c) {
                  const octomap::OcTreeKey key = unpack_cell(c);
                  items.push_back({morton(key), key, false});
                });
      if (hits[i]) items.push_back({morton(k), k, hits[i] == 1});
    }
    std::sort(items.begin(), items.end(),
              [](const Item& a, const Item& b) { return a.code != b.code ? a.code < b.code : a.hit > b.hit; });
    items.erase(std::unique(items.begin(), items.end(), [](const Item& a, const Item& b) { return a.code == b.code; }),
                items.end());
    return items;
  }
  sort_by_code(items);
  return items;
}

}  // namespace

VoxelUpdate batch_insert(octomap::OcTree& tree, std::span<const Eigen::Vector3f> points,
                         std::span<const Eigen::Vector3f> ground, const Eigen::Vector3d& origin, double max_range,
                         bool merge) {
  const octomap::point3d o(static_cast<float>(origin.x()), static_cast<float>(origin.y()),
                           static_cast<float>(origin.z()));
  const std::vector<Item> items = trace(tree, points, ground, o, max_range, merge);
  VoxelUpdate update;
  if (items.empty()) return update;

  const float hit = tree.getProbHitLog(), miss = tree.getProbMissLog();
  const float lo = tree.getClampingThresMinLog(), hi = tree.getClampingThresMaxLog();
  const float threshold = tree.getOccupancyThresLog();
  const double half = 0.5 * tree.getResolution();
  const auto record = [&](const octomap::OcTreeKey& key, VoxelState before, VoxelState after) {
    if (before == after) return;
    const Eigen::Vector3d c(tree.keyToCoord(key[0]), tree.keyToCoord(key[1]), tree.keyToCoord(key[2]));
    ++update.voxels_changed;
    update.changed.extend(c - Eigen::Vector3d::Constant(half));
    update.changed.extend(c + Eigen::Vector3d::Constant(half));
    if ((before == VoxelState::Occupied) != (after == VoxelState::Occupied)) {
      update.flipped.push_back(key);
      update.occupancy_changed.extend(c - Eigen::Vector3d::Constant(half));
      update.occupancy_changed.extend(c + Eigen::Vector3d::Constant(half));
    }
  };

  std::size_t first = 0;
  if (tree.getRoot() == nullptr) {
    // An empty tree has no root to descend from: octomap creates it with the first update.
    const VoxelState before = VoxelState::Unknown;
    const octomap::OcTreeNode* n = tree.updateNode(items[0].key, items[0].hit ? hit : miss);
    record(items[0].key, before, state_of(n->getLogOdds(), threshold));
    first = 1;
  }
  struct Level {
    octomap::OcTreeNode* node;
    bool created;
  };
  Level path[kDepth + 1];
  path[0] = {tree.getRoot(), false};
  int valid = 0;  // path[0..valid] are the nodes of the previous item's descent
  // Leaves the nodes below depth d (prunes them or updates their occupancy from their children).
  const auto ascend_to = [&](int d) {
    for (int k = std::min(valid, kDepth - 1); k > d; --k)
      if (tree.nodeHasChildren(path[k].node) && !tree.pruneNode(path[k].node)) path[k].node->updateOccupancyChildren();
    valid = std::min(valid, d);
  };
  std::uint64_t previous = 0;
  for (std::size_t i = first; i < items.size(); ++i) {
    const Item& it = items[i];
    const float delta = it.hit ? hit : miss;
    int d = 0;
    if (i > first) {
      const std::uint64_t diff = it.code ^ previous;
      // Levels whose child indices agree: the 48-bit code has 16 groups of 3 bits.
      d = diff == 0 ? kDepth : (std::countl_zero(diff) - 16) / 3;
    }
    previous = it.code;
    ascend_to(std::min(d, valid));
    d = valid;
    bool skipped = false;
    for (; d < kDepth; ++d) {
      octomap::OcTreeNode* node = path[d].node;
      const unsigned pos = child_at(it.code, d);
      bool created = false;
      if (!tree.nodeChildExists(node, pos)) {
        if (!tree.nodeHasChildren(node) && !path[d].created) {
          // A pruned leaf covers this voxel: nothing changes when it is saturated this way.
          const float v = node->getLogOdds();
          if ((delta >= 0 && v >= hi) || (delta <= 0 && v <= lo)) {
            skipped = true;
            break;
          }
          tree.expandNode(node);
        } else {
          tree.createNodeChild(node, pos);
          created = true;
        }
      }
      path[d + 1] = {tree.getNodeChild(node, pos), created};
      valid = d + 1;
    }
    if (skipped) continue;
    octomap::OcTreeNode* leaf = path[kDepth].node;
    const float before = leaf->getLogOdds();
    const VoxelState was = path[kDepth].created ? VoxelState::Unknown : state_of(before, threshold);
    if (!path[kDepth].created && ((delta >= 0 && before >= hi) || (delta <= 0 && before <= lo))) continue;
    float v = before + delta;
    v = std::clamp(v, lo, hi);
    leaf->setLogOdds(v);
    path[kDepth].created = false;  // a second visit (never, keys are unique) would see a known voxel
    record(it.key, was, state_of(v, threshold));
  }
  ascend_to(0);
  if (tree.nodeHasChildren(path[0].node) && !tree.pruneNode(path[0].node)) path[0].node->updateOccupancyChildren();
  return update;
}

}  // namespace qaview::world::detail
