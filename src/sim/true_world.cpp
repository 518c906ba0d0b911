#include "qaview/sim/true_world.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <cmath>
#include <limits>
#include <mutex>
#include <string>
#include <vector>

#include "qaview/core/error.hpp"

namespace qaview::sim {
namespace {

/// Rays per parallel block: a multiple of the caster's 16-ray packets.
constexpr std::size_t kBlock = 1024;

std::string resolution_mismatch(double labels, double truth) {
  return "the labels' resolution " + std::to_string(labels) + " m differs from the truth's " + std::to_string(truth) +
         " m";
}

}  // namespace

SurfaceHit enter_voxel(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, const octomap::OcTreeKey& key,
                       double resolution) {
  SurfaceHit h;
  h.hit = true;
  h.key = key;
  double t_near = -std::numeric_limits<double>::infinity(), t_far = std::numeric_limits<double>::infinity();
  int axis = 2;
  for (int a = 0; a < 3; ++a) {
    // Voxel k covers [(k - 32768)·res, (k - 32767)·res) on each axis.
    const double lo = (static_cast<double>(key[static_cast<unsigned>(a)]) - 32768.0) * resolution;
    const double hi = lo + resolution;
    const double d = direction[a], o = origin[a];
    if (std::abs(d) < 1e-15) continue;  // parallel to this slab: it does not bound the entry
    const double t0 = ((d > 0 ? lo : hi) - o) / d, t1 = ((d > 0 ? hi : lo) - o) / d;
    if (t0 > t_near) t_near = t0, axis = a;
    t_far = std::min(t_far, t1);
  }
  if (!(t_near > 0)) {
    // The origin lies inside the box: distance 0, facing the ray.
    t_near = 0;
    axis = 0;
    for (int a = 1; a < 3; ++a)
      if (std::abs(direction[a]) > std::abs(direction[axis])) axis = a;
  }
  h.distance_m = static_cast<float>(t_near);
  h.exit_m = static_cast<float>(std::max(t_near, t_far));
  h.normal_axis = static_cast<std::int8_t>(axis);
  h.normal_sign = static_cast<std::int8_t>(direction[axis] > 0 ? -1 : 1);
  return h;
}

struct TrueWorld::ColumnCache {
  std::mutex mutex;
  std::vector<std::shared_ptr<const ObstacleColumns>> bands;
};

TrueWorld::TrueWorld(world::VoxelMap voxels, std::optional<TruthLabels> labels, visibility::RayCasterBackend backend)
    : voxels_(std::move(voxels)),
      labels_(voxels_.resolution()),
      bounds_(voxels_.bounds()),
      columns_(std::make_unique<ColumnCache>()) {
  if (labels) {
    if (std::abs(labels->resolution() - voxels_.resolution()) > 1e-9 * voxels_.resolution())
      throw InvalidArgument("TrueWorld::labels", resolution_mismatch(labels->resolution(), voxels_.resolution()));
    labels_ = std::move(*labels);
    has_labels_ = true;
  }
  caster_ = visibility::make_ray_caster(voxels_.octree(), backend);
}

TrueWorld TrueWorld::load(const std::filesystem::path& truth, const std::filesystem::path& labels,
                          visibility::RayCasterBackend backend) {
  world::VoxelMap voxels = world::VoxelMap::load(truth);
  std::optional<TruthLabels> l;
  std::filesystem::path labels_path = labels;
  if (labels_path.empty()) {
    const auto sidecar = sidecar_labels_path(truth);
    std::error_code ec;
    if (std::filesystem::is_regular_file(sidecar, ec)) labels_path = sidecar;
  }
  if (!labels_path.empty()) {
    l = TruthLabels::load(labels_path);
    if (std::abs(l->resolution() - voxels.resolution()) > 1e-9 * voxels.resolution())
      throw FormatError(labels_path.string(), "resolution", resolution_mismatch(l->resolution(), voxels.resolution()));
  }
  return TrueWorld(std::move(voxels), std::move(l), backend);
}

std::filesystem::path TrueWorld::sidecar_labels_path(const std::filesystem::path& truth) {
  auto p = truth;
  p.replace_extension(".labels");
  return p;
}

std::shared_ptr<const ObstacleColumns> TrueWorld::obstacle_columns(double z_lo, double z_hi) const {
  std::lock_guard lock(columns_->mutex);
  for (const auto& c : columns_->bands)
    if (c->z_lo == z_lo && c->z_hi == z_hi) return c;
  columns_->bands.push_back(std::make_shared<const ObstacleColumns>(sim::obstacle_columns(voxels_, z_lo, z_hi)));
  return columns_->bands.back();
}

TrueWorld::TrueWorld(TrueWorld&&) noexcept = default;
TrueWorld& TrueWorld::operator=(TrueWorld&&) noexcept = default;
TrueWorld::~TrueWorld() = default;

void TrueWorld::cast(const Eigen::Vector3d& origin, std::span<const Eigen::Vector3f> directions, double max_range_m,
                     std::span<SurfaceHit> hits, bool parallel) const {
  if (hits.size() != directions.size())
    throw InvalidArgument("hits", "must have one entry per direction (" + std::to_string(directions.size()) +
                                      "), got " + std::to_string(hits.size()));
  if (!(max_range_m > 0)) throw InvalidArgument("max_range_m", "must be > 0");
  const double res = voxels_.resolution();
  // castRay's range test is on voxel centres: cast a little farther, then cut at the exact entry.
  const double cast_range = max_range_m + res;
  const Eigen::Vector3f o = origin.cast<float>();
  const std::size_t blocks = (directions.size() + kBlock - 1) / kBlock;
  auto cast_blocks = [&](const tbb::blocked_range<std::size_t>& r) {
    std::vector<visibility::RayHit> raw;
    for (std::size_t b = r.begin(); b != r.end(); ++b) {
      const std::size_t i0 = b * kBlock, n = std::min(kBlock, directions.size() - i0);
      raw.assign(n, {});
      caster_->cast_from(o, directions.subspan(i0, n), cast_range, raw);
      for (std::size_t k = 0; k < n; ++k) {
        SurfaceHit& h = hits[i0 + k];
        if (!raw[k].hit) {
          h = SurfaceHit{};
          continue;
        }
        h = enter_voxel(origin, directions[i0 + k].cast<double>(), raw[k].key, res);
        if (h.distance_m > max_range_m) h = SurfaceHit{};
      }
    }
  };
  if (parallel)
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, blocks), cast_blocks);
  else
    cast_blocks(tbb::blocked_range<std::size_t>(0, blocks));
}

}  // namespace qaview::sim
