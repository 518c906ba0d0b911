#pragma once
// Analytic test scenes for the visibility tests: unions of voxel-aligned boxes, with an
// independent first-hit computation (ray/box slab intersection, no voxel traversal).

#include <cmath>
#include <optional>
#include <set>
#include <vector>

#include <octomap/OcTree.h>
#include <Eigen/Core>

#include "qaview/visibility/ray_caster.hpp"
#include "qaview/world/camera.hpp"

namespace qaview::test {

/// An axis-aligned box of occupied space, metres (aligned to the voxel grid).
struct SolidBox {
  Eigen::Vector3d min, max;
};

/// A scene: boxes of occupied voxels in an octree of resolution `res` (free space elsewhere is
/// unknown, which the casters treat as transparent).
struct Scene {
  double res = 0.1;
  std::vector<SolidBox> boxes;

  /// Adds a box given in metres (must be multiples of res).
  void add(Eigen::Vector3d lo, Eigen::Vector3d hi) { boxes.push_back({lo, hi}); }

  octomap::OcTree tree() const {
    octomap::OcTree t(res);
    for (const auto& b : boxes)
      for (double x = b.min.x() + res / 2; x < b.max.x(); x += res)
        for (double y = b.min.y() + res / 2; y < b.max.y(); y += res)
          for (double z = b.min.z() + res / 2; z < b.max.z(); z += res) t.updateNode(octomap::point3d(x, y, z), true);
    return t;
  }

  /// Distance to the first box along the ray (slab method), or nullopt.
  std::optional<double> first_t(const visibility::Ray& r, double range) const {
    std::optional<double> best;
    for (const auto& b : boxes) {
      double t0 = 0, t1 = range + 1;
      bool ok = true;
      for (int a = 0; a < 3 && ok; ++a) {
        const double o = r.origin[a], d = r.direction[a];
        if (std::abs(d) < 1e-12) {
          ok = o >= b.min[a] && o <= b.max[a];
          continue;
        }
        double ta = (b.min[a] - o) / d, tb = (b.max[a] - o) / d;
        if (ta > tb) std::swap(ta, tb);
        t0 = std::max(t0, ta);
        t1 = std::min(t1, tb);
        ok = t0 <= t1;
      }
      if (ok && (!best || t0 < *best)) best = t0;
    }
    return best;
  }

  /// The voxel key of the analytic first hit, or nullopt; `tie` is set when the hit point lies
  /// within 1e-4 voxel of a voxel boundary on an axis other than the entry face's (ambiguous).
  std::optional<octomap::OcTreeKey> first_hit(const visibility::Ray& r, double range, bool* tie = nullptr) const {
    const auto t = first_t(r, range);
    if (tie) *tie = false;
    if (!t) return std::nullopt;
    const Eigen::Vector3d p = r.origin + *t * r.direction + 1e-7 * r.direction;  // just inside
    const Eigen::Vector3d q = r.origin + *t * r.direction;
    octomap::OcTreeKey k;
    int on_boundary = 0;
    for (int a = 0; a < 3; ++a) {
      k[a] = static_cast<octomap::key_type>(static_cast<int>(std::floor(p[a] / res)) + 32768);
      if (std::abs(q[a] / res - std::round(q[a] / res)) < 1e-4) ++on_boundary;
    }
    // The entry face lies on a voxel boundary; a second axis on one means an edge: ambiguous.
    if (tie) *tie = on_boundary >= 2;
    // Out of range as castRay: the hit voxel's centre farther than the range.
    Eigen::Vector3d c;
    for (int a = 0; a < 3; ++a) c[a] = (static_cast<double>(k[a]) - 32768 + 0.5) * res;
    if ((c - r.origin).norm() > range) return std::nullopt;
    return k;
  }
};

/// The default camera with a coarse grid (24 × 20 rays) and an 8 m range: fast scenes.
inline world::CameraParameters small_camera() {
  world::CameraParameters c;
  c.rays_h = 24;
  c.rays_v = 20;
  c.max_range_m = 8;
  return c;
}

inline bool same(const visibility::RayHit& h, const std::optional<octomap::OcTreeKey>& k) {
  return h.hit == k.has_value() && (!h.hit || h.key == *k);
}

}  // namespace qaview::test
