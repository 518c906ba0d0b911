// The fast ray caster: Embree 3 over greedy-meshed exposed voxel faces.
//
// The occupied voxels are kept as chunked column bitsets (detail::VoxelChunks). Exposed faces of
// one direction and one slice are merged into maximal rectangles, never across a chunk border in
// x/y. Each chunk's rectangles are one Embree quad geometry of a dynamic (two-level) scene, so an
// update rebuilds only the touched chunks' BVHs and the top level. A hit maps back to its voxel:
// the axis key is the rectangle's slice (the owning voxel's); the in-plane keys come from the
// point where the ray meets the rectangle's plane, which is the same for coplanar neighbours, so
// a ray through their shared edge gets the same voxel whichever rectangle Embree reports.
#include <algorithm>
#include <cmath>
#include <map>
#include <string>

#include <embree3/rtcore.h>
#include <pmmintrin.h>
#include <xmmintrin.h>

#include "qaview/core/error.hpp"
#include "qaview/core/stopwatch.hpp"
#include "qaview/visibility/ray_caster.hpp"
#include "visibility/detail/cast_arguments.hpp"
#include "visibility/detail/voxel_chunks.hpp"

namespace qaview::visibility {
namespace {

using detail::ChunkId;
using detail::other_axes;
using detail::Rect;

constexpr int kKeyOffset = 32768;  // octomap's tree_max_val for depth 16

RTCBuildQuality to_rtc(EmbreeBuildQuality q) {
  switch (q) {
    case EmbreeBuildQuality::Low:
      return RTC_BUILD_QUALITY_LOW;
    case EmbreeBuildQuality::Medium:
      return RTC_BUILD_QUALITY_MEDIUM;
    case EmbreeBuildQuality::High:
      return RTC_BUILD_QUALITY_HIGH;
  }
  return RTC_BUILD_QUALITY_MEDIUM;
}

// Sets flush-to-zero and denormals-are-zero for the lifetime of the object, then restores.
class FlushToZero {
public:
  FlushToZero() : ftz_(_MM_GET_FLUSH_ZERO_MODE()), daz_(_MM_GET_DENORMALS_ZERO_MODE()) {
    _MM_SET_FLUSH_ZERO_MODE(_MM_FLUSH_ZERO_ON);
    _MM_SET_DENORMALS_ZERO_MODE(_MM_DENORMALS_ZERO_ON);
  }
  ~FlushToZero() {
    _MM_SET_FLUSH_ZERO_MODE(ftz_);
    _MM_SET_DENORMALS_ZERO_MODE(daz_);
  }
  FlushToZero(const FlushToZero&) = delete;
  FlushToZero& operator=(const FlushToZero&) = delete;

private:
  unsigned ftz_, daz_;
};

/// One chunk's Embree geometry and the buffers it shares with Embree (which must outlive it).
struct ChunkGeometry {
  std::vector<Rect> rects;      // quad id = index
  std::vector<float> vertices;  // 4 corners per quad, padded by 16 bytes
  std::vector<std::uint32_t> indices;
  std::size_t faces = 0;  // exposed voxel faces merged into `rects`
  unsigned geom_id = RTC_INVALID_GEOMETRY_ID;
};

}  // namespace

Validation EmbreeOptions::validate() const {
  if (chunk_voxels < 1 || chunk_voxels > 64)
    return invalid("chunk_voxels", "must be in [1, 64] (got " + std::to_string(chunk_voxels) + ")");
  return std::nullopt;
}

struct EmbreeRayCaster::Impl {
  RayCastOptions options;
  EmbreeOptions embree;
  double resolution = 0.05;
  double inv_resolution = 20;
  detail::VoxelChunks voxels;
  std::map<ChunkId, ChunkGeometry> geometries;
  std::vector<const ChunkGeometry*> by_geom_id;  // Embree geometry id → chunk geometry
  std::vector<ChunkGeometry> retired;            // detached; buffers kept until the next commit
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  EmbreeMeshStats stats;

  ~Impl() { release(); }
  void release() {
    if (scene) rtcReleaseScene(scene);
    scene = nullptr;
    if (device) rtcReleaseDevice(device);
    device = nullptr;
  }

  void check_device(const char* what) const {
    const RTCError e = rtcGetDeviceError(device);
    if (e != RTC_ERROR_NONE)
      throw Error(std::string("Embree error ") + std::to_string(static_cast<int>(e)) + " in " + what);
  }

  /// Builds the scene from scratch over `tree`.
  void build(const octomap::OcTree& tree) {
    const Stopwatch meshing;
    if (scene) rtcReleaseScene(scene);
    geometries.clear();
    by_geom_id.clear();
    voxels = detail::VoxelChunks(tree, embree.chunk_voxels);
    scene = rtcNewScene(device);
    rtcSetSceneFlags(scene, static_cast<RTCSceneFlags>(RTC_SCENE_FLAG_DYNAMIC |
                                                       (embree.robust ? RTC_SCENE_FLAG_ROBUST : RTC_SCENE_FLAG_NONE)));
    // The top level over the chunks' BVHs: Low (Morton) builds in ~1 ms instead of ~11 ms for
    // High on the corridor model, at the same ray speed (measured); the chunks use `quality`.
    rtcSetSceneBuildQuality(scene, RTC_BUILD_QUALITY_LOW);
    for (ChunkId id : voxels.ids()) attach(id);
    stats.mesh_seconds = meshing.seconds();
    commit();
  }

  /// Meshes chunk `id` and attaches its geometry (replacing the old one); nothing when empty.
  void attach(ChunkId id) {
    auto old = geometries.find(id);
    if (old != geometries.end()) {
      rtcDetachGeometry(scene, old->second.geom_id);
      by_geom_id[old->second.geom_id] = nullptr;
      retired.push_back(std::move(old->second));
      geometries.erase(old);
    }
    std::size_t faces = 0;
    std::vector<Rect> rects = voxels.mesh(id, faces);
    if (rects.empty()) return;
    ChunkGeometry& c = geometries[id];
    c.faces = faces;
    c.rects = std::move(rects);
    c.vertices.assign(c.rects.size() * 12 + 4, 0.0f);  // +4 floats: Embree may read 16 bytes past the last vertex
    c.indices.resize(c.rects.size() * 4);
    const double res = resolution;
    for (std::size_t i = 0; i < c.rects.size(); ++i) {
      const Rect& r = c.rects[i];
      int ua = 0, va = 0;
      other_axes(r.axis, ua, va);
      const double plane = plane_of(r);
      const double u0 = (static_cast<double>(r.u0) - kKeyOffset) * res,
                   u1 = (static_cast<double>(r.u1) + 1 - kKeyOffset) * res;
      const double v0 = (static_cast<double>(r.v0) - kKeyOffset) * res,
                   v1 = (static_cast<double>(r.v1) + 1 - kKeyOffset) * res;
      const double corners[4][2] = {{u0, v0}, {u1, v0}, {u1, v1}, {u0, v1}};
      for (int k = 0; k < 4; ++k) {
        float* p = &c.vertices[i * 12 + static_cast<std::size_t>(k) * 3];
        p[r.axis] = static_cast<float>(plane);
        p[ua] = static_cast<float>(corners[k][0]);
        p[va] = static_cast<float>(corners[k][1]);
      }
      for (std::uint32_t k = 0; k < 4; ++k) c.indices[i * 4 + k] = static_cast<std::uint32_t>(i * 4 + k);
    }
    RTCGeometry g = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_QUAD);
    rtcSetGeometryBuildQuality(g, to_rtc(embree.quality));
    rtcSetSharedGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, c.vertices.data(), 0, 3 * sizeof(float),
                               c.rects.size() * 4);
    rtcSetSharedGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT4, c.indices.data(), 0,
                               4 * sizeof(std::uint32_t), c.rects.size());
    rtcCommitGeometry(g);
    c.geom_id = rtcAttachGeometry(scene, g);
    rtcReleaseGeometry(g);
    check_device("rtcAttachGeometry");
    if (c.geom_id >= by_geom_id.size()) by_geom_id.resize(c.geom_id + 1, nullptr);
    by_geom_id[c.geom_id] = &c;
  }

  void commit() {
    const Stopwatch building;
    rtcCommitScene(scene);
    check_device("rtcCommitScene");
    retired.clear();
    stats.build_seconds = building.seconds();
    stats.occupied_voxels = voxels.occupied_count();
    stats.chunks = geometries.size();
    stats.rectangles = 0;
    stats.exposed_faces = 0;
    std::size_t mem = voxels.memory_bytes() + by_geom_id.capacity() * sizeof(void*);
    for (const auto& [id, c] : geometries) {
      stats.rectangles += c.rects.size();
      stats.exposed_faces += c.faces;
      mem += c.rects.capacity() * sizeof(Rect) + c.vertices.capacity() * sizeof(float) +
             c.indices.capacity() * sizeof(std::uint32_t);
    }
    stats.triangles = 2 * stats.rectangles;
    stats.memory_bytes = mem;
  }

  /// The coordinate of rectangle r's plane on its normal axis, metres.
  double plane_of(const Rect& r) const noexcept {
    return (static_cast<double>(r.slice) - kKeyOffset + (r.positive ? 1 : 0)) * resolution;
  }

  /// The voxel a ray (origin o, direction d, as traced) hit on rectangle r at distance t.
  octomap::OcTreeKey hit_voxel(const Rect& r, const double o[3], const double d[3], double t) const {
    int ua = 0, va = 0;
    other_axes(r.axis, ua, va);
    // Where the ray meets the rectangle's plane (the same for every rectangle of that plane).
    const double plane = plane_of(r);
    if (d[r.axis] > 1e-12 || d[r.axis] < -1e-12) t = (plane - o[r.axis]) / d[r.axis];
    int ku = floor_key((o[ua] + t * d[ua]) * inv_resolution);
    int kv = floor_key((o[va] + t * d[va]) * inv_resolution);
    // On the rectangle's border the point may name the neighbouring voxel; keep it when that
    // voxel owns an exposed face of this plane too (a coplanar neighbour), else clamp.
    if (ku < r.u0 || ku > r.u1 || kv < r.v0 || kv > r.v1) {
      unsigned k[3], n[3];
      k[r.axis] = r.slice;
      k[ua] = static_cast<unsigned>(std::clamp(ku, 0, 0xFFFF));
      k[va] = static_cast<unsigned>(std::clamp(kv, 0, 0xFFFF));
      n[0] = k[0], n[1] = k[1], n[2] = k[2];
      n[r.axis] = r.positive ? k[r.axis] + 1 : k[r.axis] - 1;
      if (!(voxels.occupied(k[0], k[1], k[2]) && !voxels.occupied(n[0], n[1], n[2]))) {
        ku = std::clamp(ku, static_cast<int>(r.u0), static_cast<int>(r.u1));
        kv = std::clamp(kv, static_cast<int>(r.v0), static_cast<int>(r.v1));
      }
    }
    octomap::key_type k[3];
    k[r.axis] = r.slice;
    k[ua] = static_cast<octomap::key_type>(ku);
    k[va] = static_cast<octomap::key_type>(kv);
    return octomap::OcTreeKey(k[0], k[1], k[2]);
  }

  /// floor(v) + the key offset, as octomap's coordToKey, without a libm call.
  static int floor_key(double v) noexcept {
    if (!(v > -1e6 && v < 1e6)) v = v > 0 ? 1e6 : -1e6;  // far outside the key range (and NaN): no UB
    const int q = static_cast<int>(v);
    return (q > v ? q - 1 : q) + kKeyOffset;
  }

  /// The occupied voxel containing point o, if any.
  bool origin_voxel(const double o[3], octomap::OcTreeKey& key) const {
    int k[3];
    for (int a = 0; a < 3; ++a) {
      k[a] = floor_key(o[a] * inv_resolution);
      if (k[a] < 0 || k[a] > 0xFFFF) return false;
    }
    if (!voxels.occupied(static_cast<unsigned>(k[0]), static_cast<unsigned>(k[1]), static_cast<unsigned>(k[2])))
      return false;
    key = octomap::OcTreeKey(static_cast<octomap::key_type>(k[0]), static_cast<octomap::key_type>(k[1]),
                             static_cast<octomap::key_type>(k[2]));
    return true;
  }

  /// Traces n rays in packets of 16. `load(i, org, dir)` gives ray i (floats); `same_origin`
  /// says every ray starts at load(0)'s origin (one origin test instead of one per ray).
  template <class Load>
  void trace(std::size_t n, Load&& load, bool same_origin, double max_range_m, RayHit* hits) const {
    const FlushToZero ftz;
    const double res = resolution;
    const double range2 = max_range_m * max_range_m;
    // Embree finds the first surface; castRay cuts on the hit voxel's centre distance, which may
    // exceed the surface distance by up to half a voxel diagonal.
    const double half_diagonal = res * 0.87;
    const float tfar = static_cast<float>(max_range_m + half_diagonal + 1e-4);
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    alignas(64) RTCRayHit16 packet;
    alignas(64) int valid[16];
    float org[3], dir[3];
    // Origin-in-occupied-voxel test, cached on the origin.
    float last[3] = {NAN, NAN, NAN};
    bool inside_occupied = false;
    octomap::OcTreeKey origin_key;
    for (std::size_t i = 0; i < 16; ++i) {
      packet.ray.tnear[i] = 0.0f;
      packet.ray.time[i] = 0.0f;
      packet.ray.mask[i] = 0xFFFFFFFFu;
      packet.ray.id[i] = static_cast<unsigned>(i);
      packet.ray.flags[i] = 0;
      packet.hit.instID[0][i] = RTC_INVALID_GEOMETRY_ID;
    }
    for (std::size_t base = 0; base < n; base += 16) {
      const std::size_t m = std::min<std::size_t>(16, n - base);
      for (std::size_t i = 0; i < 16; ++i) {
        load(base + std::min(i, m - 1), org, dir);
        valid[i] = i < m ? -1 : 0;
        packet.ray.org_x[i] = org[0];
        packet.ray.org_y[i] = org[1];
        packet.ray.org_z[i] = org[2];
        packet.ray.dir_x[i] = dir[0];
        packet.ray.dir_y[i] = dir[1];
        packet.ray.dir_z[i] = dir[2];
        packet.ray.tfar[i] = tfar;
        packet.hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
      }
      if (!geometries.empty()) rtcIntersect16(valid, scene, &context, &packet);
      for (std::size_t i = 0; i < m; ++i) {
        RayHit h;
        const double o[3] = {packet.ray.org_x[i], packet.ray.org_y[i], packet.ray.org_z[i]};
        if (!(same_origin && base + i > 0) &&
            (packet.ray.org_x[i] != last[0] || packet.ray.org_y[i] != last[1] || packet.ray.org_z[i] != last[2])) {
          last[0] = packet.ray.org_x[i], last[1] = packet.ray.org_y[i], last[2] = packet.ray.org_z[i];
          inside_occupied = origin_voxel(o, origin_key);
        }
        if (inside_occupied) {
          h.hit = true;
          h.key = origin_key;
        } else if (packet.hit.geomID[i] != RTC_INVALID_GEOMETRY_ID) {
          const Rect& r = by_geom_id[packet.hit.geomID[i]]->rects[packet.hit.primID[i]];
          const double d[3] = {packet.ray.dir_x[i], packet.ray.dir_y[i], packet.ray.dir_z[i]};
          const double t = packet.ray.tfar[i];
          const octomap::OcTreeKey k = hit_voxel(r, o, d, t);
          bool in_range = t + half_diagonal < max_range_m;
          if (!in_range) {
            double d2 = 0;
            for (int a = 0; a < 3; ++a) {
              const double c = (static_cast<double>(k[a]) - kKeyOffset + 0.5) * res - o[a];
              d2 += c * c;
            }
            in_range = d2 <= range2;
          }
          if (in_range) {
            h.hit = true;
            h.key = k;
          }
        }
        hits[base + i] = h;
      }
    }
  }
};

EmbreeRayCaster::EmbreeRayCaster(const octomap::OcTree& tree, RayCastOptions options, EmbreeOptions embree)
    : impl_(std::make_unique<Impl>()) {
  throw_if_invalid(options.validate(), "RayCastOptions");
  if (!options.ignore_unknown)
    throw InvalidArgument("RayCastOptions::ignore_unknown",
                          "EmbreeRayCaster supports only ignore_unknown = true (use OctomapRayCaster)");
  throw_if_invalid(embree.validate(), "EmbreeOptions");
  impl_->options = options;
  impl_->embree = embree;
  impl_->resolution = tree.getResolution();
  impl_->inv_resolution = 1.0 / tree.getResolution();
  impl_->device = rtcNewDevice(nullptr);
  if (!impl_->device) throw Error("Embree: rtcNewDevice failed");
  impl_->build(tree);
}

EmbreeRayCaster::~EmbreeRayCaster() = default;
EmbreeRayCaster::EmbreeRayCaster(EmbreeRayCaster&&) noexcept = default;
EmbreeRayCaster& EmbreeRayCaster::operator=(EmbreeRayCaster&&) noexcept = default;

const EmbreeMeshStats& EmbreeRayCaster::stats() const noexcept {
  return impl_->stats;
}

void EmbreeRayCaster::update(const octomap::OcTree& tree, const Eigen::Vector3d& changed_min,
                             const Eigen::Vector3d& changed_max) {
  if ((changed_min.array() > changed_max.array()).any()) return;
  if (tree.getResolution() != impl_->resolution) throw InvalidArgument("tree", "resolution differs from the caster's");
  Impl& m = *impl_;
  const Stopwatch meshing;
  // Chunks overlapping the box grown by one voxel (a neighbour's change alters exposure).
  const double res = m.resolution;
  auto to_key = [&](double v) {
    const double k = std::floor(v / res) + kKeyOffset;
    return static_cast<unsigned>(std::clamp(k, 0.0, 65535.0));
  };
  const unsigned kx0 = to_key(changed_min.x() - res), kx1 = to_key(changed_max.x() + res);
  const unsigned ky0 = to_key(changed_min.y() - res), ky1 = to_key(changed_max.y() + res);
  std::vector<ChunkId> touched;
  if (!m.voxels.reload(tree, kx0, kx1, ky0, ky1, touched)) {
    m.build(tree);  // a voxel outside the z range: start over
    return;
  }
  for (ChunkId id : touched) m.attach(id);
  m.stats.mesh_seconds = meshing.seconds();
  m.commit();
}

void EmbreeRayCaster::cast(std::span<const Ray> rays, double max_range_m, std::span<RayHit> hits) const {
  detail::check_cast_arguments(rays.size(), hits.size(), max_range_m);
  impl_->trace(
      rays.size(),
      [&](std::size_t i, float* o, float* d) {
        const Ray& r = rays[i];
        for (int a = 0; a < 3; ++a) {
          o[a] = static_cast<float>(r.origin[a]);
          d[a] = static_cast<float>(r.direction[a]);
        }
      },
      false, max_range_m, hits.data());
}

void EmbreeRayCaster::cast_from(const Eigen::Vector3f& origin, std::span<const Eigen::Vector3f> directions,
                                double max_range_m, std::span<RayHit> hits) const {
  detail::check_cast_arguments(directions.size(), hits.size(), max_range_m);
  impl_->trace(
      directions.size(),
      [&](std::size_t i, float* o, float* d) {
        const Eigen::Vector3f& r = directions[i];
        o[0] = origin.x(), o[1] = origin.y(), o[2] = origin.z();
        d[0] = r.x(), d[1] = r.y(), d[2] = r.z();
      },
      true, max_range_m, hits.data());
}

}  // namespace qaview::visibility
