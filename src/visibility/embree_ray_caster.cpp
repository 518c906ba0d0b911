// The fast ray caster: Embree 3 over greedy-meshed exposed voxel faces.
//
// Every finest occupied voxel face whose neighbour voxel is not occupied is exposed. Exposed
// faces of one direction (axis, sign) and one slice are merged into maximal rectangles (greedy:
// grow along u, then along v), never across a chunk border in x/y so that an update re-meshes
// few chunks. Each rectangle becomes one Embree quad; a hit maps back to its voxel: the axis key
// is the rectangle's slice (the owning voxel's), the two in-plane keys come from the hit point,
// clamped to the rectangle.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <string>

#include <embree3/rtcore.h>
#include <pmmintrin.h>
#include <xmmintrin.h>

#include "qaview/core/error.hpp"
#include "qaview/visibility/ray_caster.hpp"
#include "visibility/detail/key_table.hpp"
#include "visibility/detail/occupied_voxels.hpp"

namespace qaview::visibility {
namespace {

using detail::KeyTable;
using detail::PackedKey;

constexpr int kKeyOffset = 32768;  // octomap's tree_max_val for depth 16

/// A merged rectangle of exposed faces: direction (axis, sign), owning voxels' key on `axis`,
/// in-plane key ranges [u0, u1] × [v0, v1] (u, v = the other axes in increasing order).
struct Rect {
  std::uint8_t axis = 0;
  std::uint8_t positive = 0;  // face normal points to +axis
  std::uint16_t slice = 0;
  std::uint16_t u0 = 0, u1 = 0, v0 = 0, v1 = 0;
};

struct Chunk {
  std::vector<PackedKey> voxels;  // sorted
  std::vector<Rect> rects;
};

inline unsigned key_of(PackedKey p, int axis) noexcept {
  return static_cast<unsigned>((p >> (32 - 16 * axis)) & 0xFFFF);
}

void other_axes(int axis, int& u, int& v) noexcept {
  u = axis == 0 ? 1 : 0;
  v = axis == 2 ? 1 : 2;
}

// Greedy-meshes one chunk's voxels (neighbour occupancy from `occupied`).
std::vector<Rect> mesh_chunk(const std::vector<PackedKey>& voxels, const KeyTable& occupied, std::size_t& faces) {
  std::vector<Rect> rects;
  struct Face {
    unsigned slice, v, u;
    bool operator<(const Face& o) const noexcept {
      return slice != o.slice ? slice < o.slice : (v != o.v ? v < o.v : u < o.u);
    }
  };
  std::vector<Face> list;
  std::vector<std::int32_t> grid;
  std::vector<std::uint8_t> used;
  for (int axis = 0; axis < 3; ++axis) {
    int ua = 0, va = 0;
    other_axes(axis, ua, va);
    for (int positive = 0; positive < 2; ++positive) {
      list.clear();
      for (PackedKey p : voxels) {
        unsigned k[3] = {key_of(p, 0), key_of(p, 1), key_of(p, 2)};
        const unsigned own = k[axis];
        if (positive ? own == 0xFFFF : own == 0) continue;  // never at the key-space border in practice
        k[axis] = positive ? own + 1 : own - 1;
        if (occupied.contains(detail::pack(k[0], k[1], k[2]))) continue;
        list.push_back({own, k[va], k[ua]});
      }
      faces += list.size();
      std::sort(list.begin(), list.end());
      for (std::size_t b = 0; b < list.size();) {
        std::size_t e = b;
        while (e < list.size() && list[e].slice == list[b].slice) ++e;
        unsigned umin = list[b].u, umax = list[b].u;
        const unsigned vmin = list[b].v, vmax = list[e - 1].v;
        for (std::size_t i = b; i < e; ++i) {
          umin = std::min(umin, list[i].u);
          umax = std::max(umax, list[i].u);
        }
        const std::size_t w = umax - umin + 1, h = vmax - vmin + 1;
        grid.assign(w * h, -1);
        used.assign(w * h, 0);
        for (std::size_t i = b; i < e; ++i) grid[(list[i].v - vmin) * w + (list[i].u - umin)] = 1;
        for (std::size_t i = b; i < e; ++i) {
          const std::size_t cu = list[i].u - umin, cv = list[i].v - vmin;
          if (used[cv * w + cu]) continue;
          std::size_t ue = cu;
          while (ue + 1 < w && grid[cv * w + ue + 1] > 0 && !used[cv * w + ue + 1]) ++ue;
          std::size_t ve = cv;
          while (ve + 1 < h) {
            bool ok = true;
            for (std::size_t x = cu; x <= ue && ok; ++x) ok = grid[(ve + 1) * w + x] > 0 && !used[(ve + 1) * w + x];
            if (!ok) break;
            ++ve;
          }
          for (std::size_t y = cv; y <= ve; ++y)
            for (std::size_t x = cu; x <= ue; ++x) used[y * w + x] = 1;
          Rect r;
          r.axis = static_cast<std::uint8_t>(axis);
          r.positive = static_cast<std::uint8_t>(positive);
          r.slice = static_cast<std::uint16_t>(list[b].slice);
          r.u0 = static_cast<std::uint16_t>(umin + cu);
          r.u1 = static_cast<std::uint16_t>(umin + ue);
          r.v0 = static_cast<std::uint16_t>(vmin + cv);
          r.v1 = static_cast<std::uint16_t>(vmin + ve);
          rects.push_back(r);
        }
        b = e;
      }
    }
  }
  return rects;
}

RTCBuildQuality to_rtc(EmbreeBuildQuality q) {
  switch (q) {
    case EmbreeBuildQuality::Low: return RTC_BUILD_QUALITY_LOW;
    case EmbreeBuildQuality::Medium: return RTC_BUILD_QUALITY_MEDIUM;
    case EmbreeBuildQuality::High: return RTC_BUILD_QUALITY_HIGH;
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

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

std::string EmbreeOptions::validate() const {
  if (chunk_voxels < 1) return "chunk_voxels: must be >= 1 (got " + std::to_string(chunk_voxels) + ")";
  return {};
}

struct EmbreeRayCaster::Impl {
  RayCastOptions options;
  EmbreeOptions embree;
  double resolution = 0.05;
  KeyTable occupied;                    // every occupied voxel
  std::map<std::uint32_t, Chunk> chunks;  // chunk id (cx << 16 | cy) → voxels and rectangles
  std::vector<Rect> rects;              // all rectangles, quad id = index
  // Embree's shared buffers: must outlive the scene; vertices padded by 16 bytes.
  std::vector<float> vertices;
  std::vector<std::uint32_t> indices;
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

  std::uint32_t chunk_of(PackedKey p) const noexcept {
    const auto c = static_cast<unsigned>(embree.chunk_voxels);
    return ((key_of(p, 0) / c) << 16) | (key_of(p, 1) / c);
  }

  void check_device(const char* what) const {
    const RTCError e = rtcGetDeviceError(device);
    if (e != RTC_ERROR_NONE) throw Error(std::string("Embree error ") + std::to_string(static_cast<int>(e)) + " in " + what);
  }

  void remesh(Chunk& c, std::size_t& faces) { c.rects = mesh_chunk(c.voxels, occupied, faces); }

  void rebuild_scene() {
    const auto t0 = std::chrono::steady_clock::now();
    rects.clear();
    for (const auto& [id, c] : chunks) rects.insert(rects.end(), c.rects.begin(), c.rects.end());
    vertices.assign(rects.size() * 12 + 4, 0.0f);  // +4 floats: Embree may read 16 bytes past the last vertex
    indices.resize(rects.size() * 4);
    const double res = resolution;
    for (std::size_t i = 0; i < rects.size(); ++i) {
      const Rect& r = rects[i];
      int ua = 0, va = 0;
      other_axes(r.axis, ua, va);
      const double plane = (static_cast<double>(r.slice) - kKeyOffset + (r.positive ? 1 : 0)) * res;
      const double u0 = (static_cast<double>(r.u0) - kKeyOffset) * res, u1 = (static_cast<double>(r.u1) + 1 - kKeyOffset) * res;
      const double v0 = (static_cast<double>(r.v0) - kKeyOffset) * res, v1 = (static_cast<double>(r.v1) + 1 - kKeyOffset) * res;
      const double corners[4][2] = {{u0, v0}, {u1, v0}, {u1, v1}, {u0, v1}};
      for (int c = 0; c < 4; ++c) {
        float* p = &vertices[i * 12 + static_cast<std::size_t>(c) * 3];
        p[r.axis] = static_cast<float>(plane);
        p[ua] = static_cast<float>(corners[c][0]);
        p[va] = static_cast<float>(corners[c][1]);
      }
      for (std::uint32_t c = 0; c < 4; ++c) indices[i * 4 + c] = static_cast<std::uint32_t>(i * 4 + c);
    }
    if (scene) rtcReleaseScene(scene);
    scene = rtcNewScene(device);
    rtcSetSceneFlags(scene, embree.robust ? RTC_SCENE_FLAG_ROBUST : RTC_SCENE_FLAG_NONE);
    rtcSetSceneBuildQuality(scene, to_rtc(embree.quality));
    if (!rects.empty()) {
      RTCGeometry g = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_QUAD);
      rtcSetGeometryBuildQuality(g, to_rtc(embree.quality));
      rtcSetSharedGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, vertices.data(), 0, 3 * sizeof(float),
                                 rects.size() * 4);
      rtcSetSharedGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT4, indices.data(), 0,
                                 4 * sizeof(std::uint32_t), rects.size());
      rtcCommitGeometry(g);
      rtcAttachGeometry(scene, g);
      rtcReleaseGeometry(g);
    }
    rtcCommitScene(scene);
    check_device("rtcCommitScene");
    stats.rectangles = rects.size();
    stats.triangles = 2 * rects.size();
    stats.build_seconds = seconds_since(t0);
    std::size_t mem = occupied.memory_bytes() + rects.capacity() * sizeof(Rect) + vertices.capacity() * sizeof(float) +
                      indices.capacity() * sizeof(std::uint32_t);
    for (const auto& [id, c] : chunks) mem += c.voxels.capacity() * sizeof(PackedKey) + c.rects.capacity() * sizeof(Rect);
    stats.memory_bytes = mem;
  }
};

EmbreeRayCaster::EmbreeRayCaster(const octomap::OcTree& tree, RayCastOptions options, EmbreeOptions embree)
    : impl_(std::make_unique<Impl>()) {
  if (const auto why = options.validate(); !why.empty()) throw InvalidArgument("RayCastOptions", why);
  if (!options.ignore_unknown)
    throw InvalidArgument("RayCastOptions::ignore_unknown",
                          "EmbreeRayCaster supports only ignore_unknown = true (use OctomapRayCaster)");
  if (const auto why = embree.validate(); !why.empty()) throw InvalidArgument("EmbreeOptions::" + why, "invalid");
  impl_->options = options;
  impl_->embree = embree;
  impl_->resolution = tree.getResolution();
  const auto t0 = std::chrono::steady_clock::now();
  const auto voxels = detail::occupied_voxels(tree);
  impl_->occupied = KeyTable(voxels.size());
  for (std::size_t i = 0; i < voxels.size(); ++i) {
    impl_->occupied.insert(voxels[i], 1);
    impl_->chunks[impl_->chunk_of(voxels[i])].voxels.push_back(voxels[i]);
  }
  std::size_t faces = 0;
  for (auto& [id, c] : impl_->chunks) impl_->remesh(c, faces);
  impl_->stats.occupied_voxels = voxels.size();
  impl_->stats.exposed_faces = faces;
  impl_->stats.mesh_seconds = seconds_since(t0);
  impl_->device = rtcNewDevice(nullptr);
  if (!impl_->device) throw Error("Embree: rtcNewDevice failed");
  impl_->rebuild_scene();
}

EmbreeRayCaster::~EmbreeRayCaster() = default;
EmbreeRayCaster::EmbreeRayCaster(EmbreeRayCaster&&) noexcept = default;
EmbreeRayCaster& EmbreeRayCaster::operator=(EmbreeRayCaster&&) noexcept = default;

const EmbreeMeshStats& EmbreeRayCaster::stats() const noexcept { return impl_->stats; }

void EmbreeRayCaster::update(const octomap::OcTree& tree, const Eigen::Vector3d& changed_min,
                             const Eigen::Vector3d& changed_max) {
  if ((changed_min.array() > changed_max.array()).any()) return;
  if (tree.getResolution() != impl_->resolution)
    throw InvalidArgument("tree", "resolution differs from the caster's");
  const auto t0 = std::chrono::steady_clock::now();
  const auto c = static_cast<unsigned>(impl_->embree.chunk_voxels);
  // Chunks overlapping the box grown by one voxel (a neighbour's change alters exposure).
  const double res = impl_->resolution;
  auto to_key = [&](double v) {
    const double k = std::floor(v / res) + kKeyOffset;
    return static_cast<unsigned>(std::clamp(k, 0.0, 65535.0));
  };
  const unsigned kx0 = to_key(changed_min.x() - res), kx1 = to_key(changed_max.x() + res);
  const unsigned ky0 = to_key(changed_min.y() - res), ky1 = to_key(changed_max.y() + res);
  std::size_t faces = 0;
  for (unsigned cx = kx0 / c; cx <= kx1 / c; ++cx) {
    for (unsigned cy = ky0 / c; cy <= ky1 / c; ++cy) {
      const std::uint32_t id = (cx << 16) | cy;
      auto it = impl_->chunks.find(id);
      if (it != impl_->chunks.end()) {
        for (PackedKey p : it->second.voxels) impl_->occupied.erase(p);
        impl_->chunks.erase(it);
      }
      const octomap::OcTreeKey lo(static_cast<octomap::key_type>(cx * c), static_cast<octomap::key_type>(cy * c), 0);
      const octomap::OcTreeKey hi(static_cast<octomap::key_type>(std::min(cx * c + c - 1, 65535u)),
                                  static_cast<octomap::key_type>(std::min(cy * c + c - 1, 65535u)), 0xFFFF);
      auto voxels = detail::occupied_voxels(tree, lo, hi);
      if (voxels.empty()) continue;
      for (PackedKey p : voxels) impl_->occupied.insert(p, 1);
      impl_->chunks[id].voxels = std::move(voxels);
    }
  }
  // Re-mesh the touched chunks and their neighbours' border faces (neighbour chunks too).
  for (unsigned cx = (kx0 / c == 0 ? 0 : kx0 / c - 1); cx <= kx1 / c + 1; ++cx)
    for (unsigned cy = (ky0 / c == 0 ? 0 : ky0 / c - 1); cy <= ky1 / c + 1; ++cy) {
      auto it = impl_->chunks.find((cx << 16) | cy);
      if (it != impl_->chunks.end()) impl_->remesh(it->second, faces);
    }
  std::size_t total_faces = 0, total_voxels = 0;
  for (const auto& [id, ch] : impl_->chunks) total_voxels += ch.voxels.size();
  (void)total_faces;
  impl_->stats.occupied_voxels = total_voxels;
  impl_->stats.mesh_seconds = seconds_since(t0);
  impl_->rebuild_scene();
}

void EmbreeRayCaster::cast(std::span<const Ray> rays, double max_range_m, std::span<RayHit> hits) const {
  if (hits.size() != rays.size())
    throw InvalidArgument("hits", "must have one entry per ray (" + std::to_string(rays.size()) + "), got " +
                                      std::to_string(hits.size()));
  if (!(max_range_m > 0)) throw InvalidArgument("max_range_m", "must be > 0");
  const Impl& m = *impl_;
  const FlushToZero ftz;
  const double res = m.resolution;
  const double range2 = max_range_m * max_range_m;
  // Embree finds the first surface; castRay cuts on the hit voxel's centre distance, which may
  // exceed the surface distance by up to half a voxel diagonal.
  const float tfar = static_cast<float>(max_range_m + res * 0.87 + 1e-4);
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  alignas(64) RTCRayHit16 packet;
  alignas(64) int valid[16];
  auto coord_key = [res](double v) { return static_cast<int>(std::floor(v / res)) + kKeyOffset; };
  PackedKey last_origin = KeyTable::kEmpty;
  bool last_origin_occupied = false;
  for (std::size_t base = 0; base < rays.size(); base += 16) {
    const std::size_t n = std::min<std::size_t>(16, rays.size() - base);
    for (std::size_t i = 0; i < 16; ++i) {
      const Ray& r = rays[base + std::min(i, n - 1)];
      valid[i] = i < n ? -1 : 0;
      packet.ray.org_x[i] = static_cast<float>(r.origin.x());
      packet.ray.org_y[i] = static_cast<float>(r.origin.y());
      packet.ray.org_z[i] = static_cast<float>(r.origin.z());
      packet.ray.dir_x[i] = static_cast<float>(r.direction.x());
      packet.ray.dir_y[i] = static_cast<float>(r.direction.y());
      packet.ray.dir_z[i] = static_cast<float>(r.direction.z());
      packet.ray.tnear[i] = 0.0f;
      packet.ray.tfar[i] = tfar;
      packet.ray.time[i] = 0.0f;
      packet.ray.mask[i] = 0xFFFFFFFFu;
      packet.ray.id[i] = static_cast<unsigned>(i);
      packet.ray.flags[i] = 0;
      packet.hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
      packet.hit.primID[i] = RTC_INVALID_GEOMETRY_ID;
      packet.hit.instID[0][i] = RTC_INVALID_GEOMETRY_ID;
    }
    if (!m.rects.empty()) rtcIntersect16(valid, m.scene, &context, &packet);
    for (std::size_t i = 0; i < n; ++i) {
      RayHit h;
      // Origin and direction as castRay sees them (float).
      const double ox = packet.ray.org_x[i], oy = packet.ray.org_y[i], oz = packet.ray.org_z[i];
      const int okx = coord_key(ox), oky = coord_key(oy), okz = coord_key(oz);
      if (okx >= 0 && oky >= 0 && okz >= 0 && okx <= 0xFFFF && oky <= 0xFFFF && okz <= 0xFFFF) {
        const PackedKey ok = detail::pack(static_cast<unsigned>(okx), static_cast<unsigned>(oky), static_cast<unsigned>(okz));
        if (ok != last_origin) {
          last_origin = ok;
          last_origin_occupied = m.occupied.contains(ok);
        }
        if (last_origin_occupied) {
          h.hit = true;
          h.key = detail::unpack(ok);
          hits[base + i] = h;
          continue;
        }
      }
      if (packet.hit.geomID[i] != RTC_INVALID_GEOMETRY_ID) {
        const Rect& r = m.rects[packet.hit.primID[i]];
        const double t = packet.ray.tfar[i];
        const double p[3] = {ox + t * static_cast<double>(packet.ray.dir_x[i]), oy + t * static_cast<double>(packet.ray.dir_y[i]),
                             oz + t * static_cast<double>(packet.ray.dir_z[i])};
        int ua = 0, va = 0;
        other_axes(r.axis, ua, va);
        unsigned k[3];
        k[r.axis] = r.slice;
        k[ua] = static_cast<unsigned>(std::clamp(coord_key(p[ua]), static_cast<int>(r.u0), static_cast<int>(r.u1)));
        k[va] = static_cast<unsigned>(std::clamp(coord_key(p[va]), static_cast<int>(r.v0), static_cast<int>(r.v1)));
        double d2 = 0;
        const double o[3] = {ox, oy, oz};
        for (int a = 0; a < 3; ++a) {
          const double c = (static_cast<double>(k[a]) - kKeyOffset + 0.5) * res - o[a];
          d2 += c * c;
        }
        if (d2 <= range2) {
          h.hit = true;
          h.key = octomap::OcTreeKey(static_cast<octomap::key_type>(k[0]), static_cast<octomap::key_type>(k[1]),
                                     static_cast<octomap::key_type>(k[2]));
        }
      }
      hits[base + i] = h;
    }
  }
}

}  // namespace qaview::visibility
