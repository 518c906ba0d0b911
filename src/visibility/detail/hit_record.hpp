#pragma once
// The recorded first hit of every ray (private): what an incremental update needs to know of a
// ray before a change without casting it again.
//
// A hit is stored in 32 bits as its voxel key relative to the key of the ray's origin (11 bits
// for x and y, 10 for z, biased), which holds every hit of a camera whose range spans at most
// kMaxOffset voxels (51 m at 5 cm). The record gives both the ray's hit before a change (the
// update casts each selected ray only after it) and its reach (a change beyond the hit voxel
// cannot alter the ray).

#include <cmath>
#include <cstdint>
#include <span>

#include <octomap/OcTree.h>
#include <Eigen/Core>

#include "qaview/visibility/ray_caster.hpp"

namespace qaview::visibility::detail {

/// Encodes and decodes the first hits of the rays cast from one origin.
class HitRecord {
public:
  static constexpr std::uint32_t kNoHit = 0xFFFFFFFFu;  // offsets (+1023, +1023, +511): never encoded
  static constexpr int kMaxOffset = 510;                // voxels, every axis

  /// Whether every hit within `range_m` of an origin fits (a voxel's diagonal of slack).
  static bool fits(double range_m, double resolution) noexcept { return range_m / resolution + 2 <= kMaxOffset; }

  HitRecord(const octomap::OcTree& tree, const Eigen::Vector3d& origin)
      : origin_(origin), key_(tree.coordToKey(origin.x(), origin.y(), origin.z())), res_(tree.getResolution()) {}

  std::uint32_t encode(const RayHit& h) const noexcept {
    if (!h.hit) return kNoHit;
    const auto dx = static_cast<std::uint32_t>(int(h.key[0]) - int(key_[0]) + 1024);
    const auto dy = static_cast<std::uint32_t>(int(h.key[1]) - int(key_[1]) + 1024);
    const auto dz = static_cast<std::uint32_t>(int(h.key[2]) - int(key_[2]) + 512);
    return (dx & 0x7FF) << 21 | (dy & 0x7FF) << 10 | (dz & 0x3FF);
  }

  RayHit decode(std::uint32_t c) const noexcept {
    RayHit h;
    if (c == kNoHit) return h;
    h.hit = true;
    h.key = octomap::OcTreeKey(static_cast<octomap::key_type>(int(key_[0]) + int(c >> 21) - 1024),
                               static_cast<octomap::key_type>(int(key_[1]) + int((c >> 10) & 0x7FF) - 1024),
                               static_cast<octomap::key_type>(int(key_[2]) + int(c & 0x3FF) - 512));
    return h;
  }

  /// Distance from the origin to the centre of the recorded hit voxel, metres (infinite without a
  /// hit): a change farther than this plus half a voxel diagonal cannot alter the ray.
  double reach_m(std::uint32_t c) const noexcept {
    if (c == kNoHit) return INFINITY;
    const Eigen::Vector3d offset(double(int(c >> 21) - 1024), double(int((c >> 10) & 0x7FF) - 1024),
                                 double(int(c & 0x3FF) - 512));
    return (centre() + offset * res_ - origin_).norm();
  }

private:
  Eigen::Vector3d centre() const noexcept {
    constexpr int kOffset = 32768;  // octomap's key of coordinate 0 at depth 16
    return Eigen::Vector3d((int(key_[0]) - kOffset + 0.5) * res_, (int(key_[1]) - kOffset + 0.5) * res_,
                           (int(key_[2]) - kOffset + 0.5) * res_);
  }

  Eigen::Vector3d origin_;
  octomap::OcTreeKey key_;
  double res_;
};

}  // namespace qaview::visibility::detail
