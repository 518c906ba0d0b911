#pragma once
// Private: the rays of a pinhole camera, ordered in 4 × 4 pixel tiles (the caster traces packets
// of 16), cast against the true world from a camera pose; and a counter-based normal variate so
// that noise depends only on (seed, pixel), never on thread order.

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "qaview/core/validation.hpp"
#include "qaview/execution/robot.hpp"
#include "qaview/sim/true_world.hpp"

namespace qaview::sim::detail {

/// The unit rays of every pixel in the optical frame (z forward, x right, y down).
struct PinholeRays {
  std::vector<Eigen::Vector3f> rays;  // in tile order
  std::vector<std::uint32_t> pixel;   // row-major pixel index of each ray
};

/// The checks the cameras' options share: size >= 1, fields of view in (0, 180), a finite
/// height, a pitch in (-90, 90) degrees.
Validation validate_pinhole(int width, int height, double hfov_deg, double vfov_deg, double height_m, double pitch_deg);

/// The rays of `k`, tile by tile (4 × 4, row-major tiles; partial tiles at the right and bottom).
PinholeRays make_pinhole_rays(const execution::PinholeIntrinsics& k);

/// Rays per block of cast_pinhole() (a multiple of the caster's 16-ray packets).
inline constexpr std::size_t kPinholeBlock = 1024;

/// Casts the rays from a camera at `pose` (map ← optical) against `truth`, block by block in
/// parallel: `use(first, hits, directions)` receives the hits of rays[first ..] and their unit
/// map-frame directions (called concurrently for different blocks; each ray once).
template <class Use>
void cast_pinhole(const TrueWorld& truth, std::span<const Eigen::Vector3f> rays, const Eigen::Isometry3d& pose,
                  double max_range_m, Use&& use) {
  const Eigen::Matrix3f r = pose.linear().cast<float>();
  const std::size_t blocks = (rays.size() + kPinholeBlock - 1) / kPinholeBlock;
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, blocks), [&](const tbb::blocked_range<std::size_t>& range) {
    std::vector<Eigen::Vector3f> directions;
    std::vector<SurfaceHit> hits;
    for (std::size_t b = range.begin(); b != range.end(); ++b) {
      const std::size_t first = b * kPinholeBlock, n = std::min(kPinholeBlock, rays.size() - first);
      directions.resize(n);
      hits.resize(n);
      for (std::size_t i = 0; i < n; ++i) directions[i] = (r * rays[first + i]).normalized();
      truth.cast(pose.translation(), directions, max_range_m, hits, /*parallel=*/false);
      use(first, std::span<const SurfaceHit>(hits), std::span<const Eigen::Vector3f>(directions));
    }
  });
}

/// The length of the ray of pixel (u, v) at depth `depth_m`, computed exactly as
/// execution::back_project() does (so that range cuts agree bit for bit).
inline double ray_length(const execution::PinholeIntrinsics& k, int u, int v, float depth_m) {
  const double d = depth_m;
  return Eigen::Vector3d(d * (u - k.cx) / k.fx, d * (v - k.cy) / k.fy, d).norm();
}

/// A standard normal variate determined by (seed, index) alone.
double normal_variate(std::uint64_t seed, std::uint64_t index) noexcept;

/// SplitMix64: mixes a 64-bit value into a well-distributed one.
inline std::uint64_t splitmix64(std::uint64_t x) noexcept {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

}  // namespace qaview::sim::detail
