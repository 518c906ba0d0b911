// ViewpointScorer: ray casting per viewpoint (or per place, panoramic), the visibility index,
// its incremental update, and the sparse sums that answer a descriptor.
//
// Scores are summed in fixed point (weights scaled to 2^40 of the field's largest weight), so a
// viewpoint's score does not depend on the order its voxels are visited: direct casting, the
// index, an incrementally updated index and any thread count give bit-identical scores.
#include "qaview/visibility/viewpoint_scorer.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <unordered_map>

#include <tbb/enumerable_thread_specific.h>
#include <tbb/info.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "qaview/core/error.hpp"
#include "qaview/visibility/camera_rays.hpp"
#include "visibility/detail/key_table.hpp"

namespace qaview::visibility {
namespace {

using detail::KeyTable;
using detail::PackedKey;
using Clock = std::chrono::steady_clock;

constexpr double kFixedScale = 1099511627776.0;  // 2^40
constexpr double kDeg = std::numbers::pi / 180.0;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

double wrap_pi(double a) {
  a = std::fmod(a + std::numbers::pi, 2 * std::numbers::pi);
  if (a < 0) a += 2 * std::numbers::pi;
  return a - std::numbers::pi;
}

/// A unit of casting: one viewpoint, or one place's panorama shared by several viewpoints.
struct Unit {
  bool panoramic = false;
  double x = 0, y = 0, base = 0;
  std::vector<std::size_t> views;  // indices into the viewpoints
  std::vector<int> columns;        // panoramic: centre column of each view
};

struct Scratch {
  std::vector<Ray> rays;
  std::vector<RayHit> hits;
  std::vector<int> column_of;
  std::vector<std::vector<PackedKey>> by_column;
  std::vector<PackedKey> keys;
  std::vector<PackedKey> tmp;
  detail::SeenSet seen;
};

/// The distinct keys of `hits`, sorted, into `keys`.
void distinct_hits(const RayHit* hits, std::size_t n, Scratch& s) {
  s.seen.begin(n);
  PackedKey last = KeyTable::kEmpty;
  for (std::size_t i = 0; i < n; ++i) {
    if (!hits[i].hit) continue;
    const PackedKey p = detail::pack(hits[i].key);
    if (p == last) continue;
    last = p;
    if (s.seen.insert(p)) s.keys.push_back(p);
  }
}

/// The field P(I|x,z) as a lookup table with fixed-point weights.
struct FieldTable {
  KeyTable table{16};
  std::vector<std::int64_t> fixed;
  double scale = 0;  // score = fixed sum * scale
  unsigned lo[3] = {0xFFFF, 0xFFFF, 0xFFFF}, hi[3] = {0, 0, 0};
  bool empty() const noexcept { return fixed.empty(); }
  bool in_box(PackedKey p) const noexcept {
    const unsigned k0 = static_cast<unsigned>(p >> 32), k1 = static_cast<unsigned>((p >> 16) & 0xFFFF),
                   k2 = static_cast<unsigned>(p & 0xFFFF);
    return k0 >= lo[0] && k0 <= hi[0] && k1 >= lo[1] && k1 <= hi[1] && k2 >= lo[2] && k2 <= hi[2];
  }
};

FieldTable make_field_table(const world::InformationField& field) {
  FieldTable f;
  double wmax = 0;
  for (const auto& v : field.voxels)
    if (v.weight > 0 && std::isfinite(v.weight)) wmax = std::max(wmax, v.weight);
  if (wmax <= 0) return f;
  f.table = KeyTable(field.voxels.size());
  f.scale = wmax / kFixedScale;
  for (const auto& v : field.voxels) {
    if (!(v.weight > 0) || !std::isfinite(v.weight)) continue;
    const PackedKey p = detail::pack(v.key);
    if (f.table.contains(p)) continue;
    f.table.insert(p, static_cast<std::uint32_t>(f.fixed.size()));
    f.fixed.push_back(std::llround(v.weight / wmax * kFixedScale));
    for (int a = 0; a < 3; ++a) {
      f.lo[a] = std::min<unsigned>(f.lo[a], v.key[a]);
      f.hi[a] = std::max<unsigned>(f.hi[a], v.key[a]);
    }
  }
  return f;
}

void sort_unique(std::vector<PackedKey>& keys) {
  std::sort(keys.begin(), keys.end());
  keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
}

}  // namespace

std::string ScorerOptions::validate() const {
  if (threads < 0) return "threads: must be >= 0 (got " + std::to_string(threads) + ")";
  if (backend == RayCasterBackend::Embree && !ignore_unknown)
    return "ignore_unknown: the Embree backend needs ignore_unknown = true (use the OctoMap backend)";
  if (auto why = embree.validate(); !why.empty()) return "embree." + why;
  return {};
}

std::string to_string(ScoreStatus status) {
  switch (status) {
    case ScoreStatus::Ok: return "ok";
    case ScoreStatus::EmptyField: return "empty_field";
    case ScoreStatus::NothingVisible: return "nothing_visible";
    case ScoreStatus::NoViewpoints: return "no_viewpoints";
    case ScoreStatus::NoViewpointInsideMap: return "no_viewpoint_inside_map";
  }
  return "unknown";
}

struct ViewpointScorer::Impl {
  const octomap::OcTree* tree = nullptr;
  std::vector<topology::Viewpoint> views;
  world::CameraParameters camera;
  ScorerOptions options;
  std::unique_ptr<RayCaster> caster;
  EmbreeRayCaster* embree = nullptr;  // == caster when the backend is Embree
  CameraRayGrid grid;
  std::optional<PanoramicRayGrid> pano;
  std::vector<std::uint8_t> reachable;
  std::vector<std::uint8_t> inside;
  std::unordered_map<int, std::size_t> index_of;
  std::vector<Unit> units;
  // The visibility index.
  bool indexed = false;
  KeyTable key_to_id{16};
  std::vector<PackedKey> id_keys;
  std::vector<std::vector<std::uint32_t>> lists;  // per viewpoint, sorted ids
  VisibilityIndexStats index_stats;

  Impl(const octomap::OcTree& t, std::vector<topology::Viewpoint> v, const world::CameraParameters& c, ScorerOptions o)
      : tree(&t), views(std::move(v)), camera(c), options(std::move(o)), grid(c) {
    if (auto why = options.validate(); !why.empty())
      throw InvalidArgument("ScorerOptions::" + why.substr(0, why.find(':')), why);
    if (options.backend == RayCasterBackend::Embree) {
      auto e = std::make_unique<EmbreeRayCaster>(t, RayCastOptions{options.ignore_unknown}, options.embree);
      embree = e.get();
      caster = std::move(e);
    } else {
      caster = std::make_unique<OctomapRayCaster>(t, RayCastOptions{options.ignore_unknown});
    }
    if (options.panoramic) pano.emplace(c);
    reachable.assign(views.size(), 1);
    for (std::size_t i = 0; i < views.size(); ++i) {
      if (!index_of.emplace(views[i].id, i).second)
        throw InvalidArgument("viewpoints", "duplicate viewpoint id " + std::to_string(views[i].id));
    }
    compute_inside();
    make_units();
  }

  void compute_inside() {
    inside.assign(views.size(), 0);
    if (tree->size() == 0) return;
    double x0, y0, z0, x1, y1, z1;
    tree->getMetricMin(x0, y0, z0);
    tree->getMetricMax(x1, y1, z1);
    for (std::size_t i = 0; i < views.size(); ++i) {
      const auto& v = views[i];
      inside[i] = std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.theta) && v.x >= x0 && v.x <= x1 &&
                  v.y >= y0 && v.y <= y1;
    }
  }

  void make_units() {
    units.clear();
    if (!pano) {
      for (std::size_t i = 0; i < views.size(); ++i) {
        Unit u;
        u.x = views[i].x;
        u.y = views[i].y;
        u.views = {i};
        units.push_back(std::move(u));
      }
      return;
    }
    // Group by place (first appearance order); views at the place's position on the column
    // lattice share its panorama, the others are cast on their own.
    std::unordered_map<int, std::size_t> unit_of_place;
    for (std::size_t i = 0; i < views.size(); ++i) {
      const auto& v = views[i];
      auto it = unit_of_place.find(v.place_id);
      if (it == unit_of_place.end()) {
        Unit u;
        u.panoramic = true;
        u.x = v.x;
        u.y = v.y;
        u.base = v.theta;
        it = unit_of_place.emplace(v.place_id, units.size()).first;
        units.push_back(std::move(u));
      }
      Unit& u = units[it->second];
      const int column = pano->column_for(u.base, v.theta);
      if (v.x == u.x && v.y == u.y && column >= 0) {
        u.views.push_back(i);
        u.columns.push_back(column);
      } else {
        Unit single;
        single.x = v.x;
        single.y = v.y;
        single.views = {i};
        units.push_back(std::move(single));
      }
    }
  }

  /// Casts a unit; calls f(view index, distinct hit keys) for each of its viewpoints inside the
  /// map; the keys are sorted when `sorted`.
  template <class F>
  std::size_t cast_unit(const Unit& u, Scratch& s, bool sorted, F&& f) const {
    const double range = camera.max_range_m;
    if (!u.panoramic) {
      const std::size_t vi = u.views[0];
      if (!inside[vi]) return 0;
      grid.rays(views[vi].x, views[vi].y, views[vi].theta, s.rays);
      s.hits.resize(s.rays.size());
      caster->cast(s.rays, range, s.hits);
      s.keys.clear();
      distinct_hits(s.hits.data(), s.hits.size(), s);
      if (sorted) detail::radix_sort(s.keys, s.tmp);
      f(vi, s.keys);
      return s.rays.size();
    }
    if (!inside[u.views[0]]) return 0;
    pano->rays(u.x, u.y, u.base, s.rays, &s.column_of);
    s.hits.resize(s.rays.size());
    caster->cast(s.rays, range, s.hits);
    const int nc = pano->columns();
    s.by_column.resize(static_cast<std::size_t>(nc));
    for (auto& c : s.by_column) c.clear();
    for (std::size_t n = 0; n < s.hits.size(); ++n)
      if (s.hits[n].hit) s.by_column[static_cast<std::size_t>(s.column_of[n])].push_back(detail::pack(s.hits[n].key));
    const int hw = pano->half_width();
    for (std::size_t k = 0; k < u.views.size(); ++k) {
      s.keys.clear();
      s.seen.begin(static_cast<std::size_t>(2 * hw + 1) * static_cast<std::size_t>(pano->rows()));
      for (int d = -hw; d <= hw; ++d) {
        const int c = ((u.columns[k] + d) % nc + nc) % nc;
        for (PackedKey p : s.by_column[static_cast<std::size_t>(c)])
          if (s.seen.insert(p)) s.keys.push_back(p);
      }
      if (sorted) detail::radix_sort(s.keys, s.tmp);
      f(u.views[k], s.keys);
    }
    return s.rays.size();
  }

  /// Runs body(i) for i in [0, n) on the configured number of threads.
  template <class F>
  void parallel(std::size_t n, F&& body) const {
    auto run = [&] {
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 1), [&](const tbb::blocked_range<std::size_t>& r) {
        for (std::size_t i = r.begin(); i != r.end(); ++i) body(i);
      });
    };
    if (options.threads > 0) {
      // More threads than cores only makes TBB complain; results do not depend on the count.
      tbb::task_arena arena(std::min(options.threads, tbb::info::default_concurrency()));
      arena.execute(run);
    } else {
      run();
    }
  }

  /// Distance from the camera of viewpoint i to the field's voxel-centre box, metres.
  double distance_to_field(std::size_t i, const FieldTable& f) const {
    const double res = tree->getResolution();
    const double p[3] = {views[i].x, views[i].y, camera.height_m};
    double d2 = 0;
    for (int a = 0; a < 3; ++a) {
      const double lo = (static_cast<double>(f.lo[a]) - 32768 + 0.5) * res;
      const double hi = (static_cast<double>(f.hi[a]) - 32768 + 0.5) * res;
      const double d = p[a] < lo ? lo - p[a] : (p[a] > hi ? p[a] - hi : 0.0);
      d2 += d * d;
    }
    return std::sqrt(d2);
  }

  /// Whether any ray of viewpoint i (any direction of its horizontal field of view, any
  /// pitch, within the range) can pass through the box.
  bool may_see(std::size_t i, const world::Box3& box) const {
    const auto& v = views[i];
    const Eigen::Vector3d o(v.x, v.y, camera.height_m);
    const Eigen::Vector3d nearest = o.cwiseMax(box.min).cwiseMin(box.max);
    if ((nearest - o).norm() > camera.max_range_m + 1e-3) return false;
    if (o.x() >= box.min.x() && o.x() <= box.max.x() && o.y() >= box.min.y() && o.y() <= box.max.y()) return true;
    const double cx = 0.5 * (box.min.x() + box.max.x()) - o.x(), cy = 0.5 * (box.min.y() + box.max.y()) - o.y();
    const double ac = std::atan2(cy, cx);
    double lo = 1e9, hi = -1e9;
    for (int k = 0; k < 4; ++k) {
      const double px = (k & 1 ? box.max.x() : box.min.x()) - o.x(), py = (k & 2 ? box.max.y() : box.min.y()) - o.y();
      const double rel = wrap_pi(std::atan2(py, px) - ac);
      lo = std::min(lo, rel);
      hi = std::max(hi, rel);
    }
    const double h = camera.hfov_deg * kDeg / 2 + 1e-6;
    const double c = wrap_pi(ac - v.theta);
    for (int k = -1; k <= 1; ++k) {
      const double shift = c + 2 * std::numbers::pi * k;
      if (shift + lo <= h && shift + hi >= -h) return true;
    }
    return false;
  }

  void store_lists(const std::vector<std::pair<std::size_t, std::vector<PackedKey>>>& fresh) {
    // New voxels get ids in key order, after the existing ones (deterministic).
    std::vector<PackedKey> novel;
    for (const auto& [vi, keys] : fresh)
      for (PackedKey p : keys)
        if (!key_to_id.contains(p)) novel.push_back(p);
    sort_unique(novel);
    for (PackedKey p : novel) {
      key_to_id.insert(p, static_cast<std::uint32_t>(id_keys.size()));
      id_keys.push_back(p);
    }
    for (const auto& [vi, keys] : fresh) {
      auto& l = lists[vi];
      l.clear();
      l.reserve(keys.size());
      for (PackedKey p : keys) l.push_back(key_to_id.find(p));
      if (!std::is_sorted(l.begin(), l.end())) std::sort(l.begin(), l.end());
      l.shrink_to_fit();
    }
  }

  void refresh_index_stats() {
    std::size_t entries = 0, mem = key_to_id.memory_bytes() + id_keys.capacity() * sizeof(PackedKey) +
                                   lists.capacity() * sizeof(lists[0]);
    for (const auto& l : lists) {
      entries += l.size();
      mem += l.capacity() * sizeof(std::uint32_t);
    }
    index_stats.viewpoints = views.size();
    index_stats.entries = entries;
    index_stats.voxels = id_keys.size();
    index_stats.memory_bytes = mem;
  }

  /// Casts the given units and returns the fresh sorted key lists of their viewpoints.
  std::vector<std::pair<std::size_t, std::vector<PackedKey>>> cast_units(const std::vector<std::size_t>& which,
                                                                         std::size_t& rays, const Progress& progress) const {
    std::vector<std::vector<std::pair<std::size_t, std::vector<PackedKey>>>> per_unit(which.size());
    std::vector<std::size_t> unit_rays(which.size(), 0);
    tbb::enumerable_thread_specific<Scratch> scratch;
    parallel(which.size(), [&](std::size_t k) {
      progress.throw_if_cancelled();
      unit_rays[k] = cast_unit(units[which[k]], scratch.local(), true, [&](std::size_t vi, const std::vector<PackedKey>& keys) {
        per_unit[k].emplace_back(vi, keys);
      });
    });
    std::vector<std::pair<std::size_t, std::vector<PackedKey>>> out;
    for (auto& u : per_unit)
      for (auto& e : u) out.push_back(std::move(e));
    for (std::size_t r : unit_rays) rays += r;
    return out;
  }
};

ViewpointScorer::ViewpointScorer(const octomap::OcTree& tree, std::vector<topology::Viewpoint> viewpoints,
                                 const world::CameraParameters& camera, ScorerOptions options)
    : impl_(std::make_unique<Impl>(tree, std::move(viewpoints), camera, std::move(options))) {}
ViewpointScorer::~ViewpointScorer() = default;
ViewpointScorer::ViewpointScorer(ViewpointScorer&&) noexcept = default;
ViewpointScorer& ViewpointScorer::operator=(ViewpointScorer&&) noexcept = default;

const std::vector<topology::Viewpoint>& ViewpointScorer::viewpoints() const noexcept { return impl_->views; }
const RayCaster& ViewpointScorer::caster() const noexcept { return *impl_->caster; }
bool ViewpointScorer::has_index() const noexcept { return impl_->indexed; }
const VisibilityIndexStats& ViewpointScorer::index_stats() const noexcept { return impl_->index_stats; }

void ViewpointScorer::set_reachable(int viewpoint_id, bool reachable) {
  const auto it = impl_->index_of.find(viewpoint_id);
  if (it == impl_->index_of.end()) throw InvalidArgument("viewpoint_id", "no viewpoint " + std::to_string(viewpoint_id));
  impl_->reachable[it->second] = reachable ? 1 : 0;
}

bool ViewpointScorer::reachable(int viewpoint_id) const {
  const auto it = impl_->index_of.find(viewpoint_id);
  if (it == impl_->index_of.end()) throw InvalidArgument("viewpoint_id", "no viewpoint " + std::to_string(viewpoint_id));
  return impl_->reachable[it->second] != 0;
}

std::vector<octomap::OcTreeKey> ViewpointScorer::visible_voxels(std::size_t viewpoint_index) const {
  const Impl& m = *impl_;
  if (viewpoint_index >= m.views.size())
    throw InvalidArgument("viewpoint_index", "must be < " + std::to_string(m.views.size()));
  std::vector<PackedKey> keys;
  if (m.indexed) {
    for (std::uint32_t id : m.lists[viewpoint_index]) keys.push_back(m.id_keys[id]);
    std::sort(keys.begin(), keys.end());
  } else {
    for (const Unit& u : m.units) {
      if (std::find(u.views.begin(), u.views.end(), viewpoint_index) == u.views.end()) continue;
      Scratch s;
      m.cast_unit(u, s, true, [&](std::size_t vi, const std::vector<PackedKey>& k) {
        if (vi == viewpoint_index) keys = k;
      });
      break;
    }
  }
  std::vector<octomap::OcTreeKey> out;
  out.reserve(keys.size());
  for (PackedKey p : keys) out.push_back(detail::unpack(p));
  return out;
}

const VisibilityIndexStats& ViewpointScorer::build_index(const Progress& progress) {
  Impl& m = *impl_;
  const auto t0 = Clock::now();
  progress("visibility index", 0.0);
  std::vector<std::size_t> all(m.units.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
  std::size_t rays = 0;
  auto fresh = m.cast_units(all, rays, progress);
  m.key_to_id = KeyTable(16);
  m.id_keys.clear();
  m.lists.assign(m.views.size(), {});
  // Ids in key order over the union of the visible voxels: lists sorted by key are then sorted
  // by id, and the ids of a region's voxels form a narrow window.
  KeyTable seen(1 << 16);
  std::vector<PackedKey> all_keys;
  for (const auto& [vi, keys] : fresh)
    for (PackedKey p : keys)
      if (!seen.contains(p)) {
        seen.insert(p, 0);
        all_keys.push_back(p);
      }
  std::vector<PackedKey> tmp;
  detail::radix_sort(all_keys, tmp);
  m.key_to_id = KeyTable(all_keys.size());
  for (PackedKey p : all_keys) {
    m.key_to_id.insert(p, static_cast<std::uint32_t>(m.id_keys.size()));
    m.id_keys.push_back(p);
  }
  m.store_lists(fresh);
  m.indexed = true;
  m.index_stats = {};
  m.refresh_index_stats();
  m.index_stats.rays_cast = rays;
  m.index_stats.build_seconds = seconds_since(t0);
  progress("visibility index", 1.0);
  return m.index_stats;
}

IndexUpdateStats ViewpointScorer::update(const world::Box3& changed) {
  Impl& m = *impl_;
  IndexUpdateStats st;
  if (changed.empty()) return st;
  const auto t0 = Clock::now();
  if (m.embree) m.embree->update(*m.tree, changed.min, changed.max);
  st.caster_seconds = seconds_since(t0);
  if (!m.indexed) {
    m.compute_inside();
    st.seconds = seconds_since(t0);
    return st;
  }
  const auto old_inside = m.inside;
  m.compute_inside();
  world::Box3 grown = changed;
  const double res = m.tree->getResolution();
  grown.min.array() -= res;
  grown.max.array() += res;
  std::vector<std::size_t> which;
  for (std::size_t u = 0; u < m.units.size(); ++u) {
    bool hit = false;
    for (std::size_t vi : m.units[u].views)
      hit = hit || old_inside[vi] != m.inside[vi] || (m.inside[vi] && m.may_see(vi, grown));
    if (hit) which.push_back(u);
  }
  const auto t1 = Clock::now();
  std::size_t rays = 0;
  auto fresh = m.cast_units(which, rays, {});
  for (std::size_t u : which)
    for (std::size_t vi : m.units[u].views)
      if (!m.inside[vi]) m.lists[vi].clear();
  m.store_lists(fresh);
  m.refresh_index_stats();
  st.cast_seconds = seconds_since(t1);
  for (std::size_t u : which) st.viewpoints_recast += m.units[u].views.size();
  st.rays_cast = rays;
  st.seconds = seconds_since(t0);
  return st;
}

ScoreResult ViewpointScorer::score(const world::InformationField& field, const Progress& progress) const {
  const Impl& m = *impl_;
  const auto t0 = Clock::now();
  ScoreResult result;
  auto& st = result.stats;
  st.viewpoints = m.views.size();
  std::vector<ViewpointScore> scores(m.views.size());
  for (std::size_t i = 0; i < m.views.size(); ++i) {
    const auto& v = m.views[i];
    scores[i].viewpoint_id = v.id;
    scores[i].place_id = v.place_id;
    scores[i].x = v.x;
    scores[i].y = v.y;
    scores[i].theta = v.theta;
    scores[i].reachable = m.reachable[i] != 0;
    scores[i].inside_map = m.inside[i] != 0;
  }
  const FieldTable f = make_field_table(field);
  const std::size_t inside_count = static_cast<std::size_t>(std::count(m.inside.begin(), m.inside.end(), 1));
  if (m.views.empty()) {
    result.status = ScoreStatus::NoViewpoints;
    result.message = "no candidate viewpoints";
  } else if (inside_count == 0) {
    result.status = ScoreStatus::NoViewpointInsideMap;
    result.message = m.tree->size() == 0 ? "the voxel map is empty: no viewpoint lies inside it"
                                         : "every viewpoint lies outside the voxel map's bounds";
  } else if (f.empty()) {
    result.status = ScoreStatus::EmptyField;
    result.message = "no occupied voxel in the region: all scores are 0";
  } else {
    std::vector<std::int64_t> sums(m.views.size(), 0);
    std::vector<std::size_t> counts(m.views.size(), 0);
    progress("score", 0.0);
    const auto tc = Clock::now();
    if (m.indexed) {
      st.used_index = true;
      // Window of ids that carry weight, and their weights.
      std::uint32_t lo = KeyTable::kNone, hi = 0;
      std::vector<std::pair<std::uint32_t, std::int64_t>> ids;
      // Walk the field (small) rather than the index universe.
      {
        std::vector<PackedKey> field_keys;
        field_keys.reserve(f.fixed.size());
        for (const auto& v : field.voxels)
          if (v.weight > 0 && std::isfinite(v.weight)) field_keys.push_back(detail::pack(v.key));
        sort_unique(field_keys);
        for (PackedKey p : field_keys) {
          const std::uint32_t id = m.key_to_id.find(p);
          if (id == KeyTable::kNone) continue;
          ids.emplace_back(id, f.fixed[f.table.find(p)]);
          lo = std::min(lo, id);
          hi = std::max(hi, id);
        }
      }
      if (!ids.empty()) {
        std::vector<std::int64_t> w(hi - lo + 1, -1);  // -1: no weight (0 is a valid tiny weight)
        for (const auto& [id, fx] : ids) w[id - lo] = fx;
        m.parallel(m.views.size(), [&](std::size_t i) {
          if (!m.reachable[i] || !m.inside[i]) return;
          const auto& l = m.lists[i];
          std::int64_t s = 0;
          std::size_t c = 0;
          for (auto it = std::lower_bound(l.begin(), l.end(), lo); it != l.end() && *it <= hi; ++it) {
            const std::int64_t x = w[*it - lo];
            if (x >= 0) {
              s += x;
              ++c;
            }
          }
          sums[i] = s;
          counts[i] = c;
        });
      }
    } else {
      std::vector<std::size_t> which;
      std::vector<std::uint8_t> pruned(m.views.size(), 0);
      for (std::size_t u = 0; u < m.units.size(); ++u) {
        bool needed = false;
        for (std::size_t vi : m.units[u].views) {
          if (!m.inside[vi] || !m.reachable[vi]) continue;
          if (m.options.prune && m.distance_to_field(vi, f) > m.camera.max_range_m + 1e-3) {
            pruned[vi] = 1;
            continue;
          }
          needed = true;
        }
        if (needed) which.push_back(u);
      }
      std::vector<std::size_t> unit_rays(which.size(), 0);
      tbb::enumerable_thread_specific<Scratch> scratch;
      m.parallel(which.size(), [&](std::size_t k) {
        progress.throw_if_cancelled();
        unit_rays[k] = m.cast_unit(m.units[which[k]], scratch.local(), false, [&](std::size_t vi, const std::vector<PackedKey>& keys) {
          std::int64_t s = 0;
          std::size_t c = 0;
          for (PackedKey p : keys) {
            if (!f.in_box(p)) continue;
            const std::uint32_t j = f.table.find(p);
            if (j == KeyTable::kNone) continue;
            s += f.fixed[j];
            ++c;
          }
          sums[vi] = s;
          counts[vi] = c;
        });
      });
      for (std::size_t r : unit_rays) st.rays_cast += r;
      for (std::size_t u : which) st.viewpoints_cast += m.units[u].views.size();
      for (std::size_t i = 0; i < m.views.size(); ++i) {
        if (pruned[i]) {
          scores[i].pruned = true;
          ++st.viewpoints_pruned;
        }
      }
    }
    st.cast_seconds = seconds_since(tc);
    for (std::size_t i = 0; i < m.views.size(); ++i) {
      if (!m.reachable[i] || !m.inside[i]) continue;
      scores[i].score = static_cast<double>(sums[i]) * f.scale;
      scores[i].visible = counts[i];
    }
    progress("score", 1.0);
  }
  // Rank and summarise.
  std::unordered_map<int, std::size_t> place_slot;
  for (const auto& s : scores) {
    auto [it, fresh] = place_slot.emplace(s.place_id, result.places.size());
    if (fresh) {
      PlaceScore p;
      p.place_id = s.place_id;
      p.best_viewpoint_id = s.viewpoint_id;
      p.best_score = s.score;
      result.places.push_back(p);
    }
    PlaceScore& p = result.places[it->second];
    ++p.viewpoints;
    p.total_score += s.score;
    if (s.score > p.best_score || (s.score == p.best_score && s.viewpoint_id < p.best_viewpoint_id)) {
      p.best_score = s.score;
      p.best_viewpoint_id = s.viewpoint_id;
    }
  }
  std::sort(scores.begin(), scores.end(), [](const ViewpointScore& a, const ViewpointScore& b) {
    return a.score != b.score ? a.score > b.score : a.viewpoint_id < b.viewpoint_id;
  });
  std::sort(result.places.begin(), result.places.end(), [](const PlaceScore& a, const PlaceScore& b) {
    return a.best_score != b.best_score ? a.best_score > b.best_score : a.place_id < b.place_id;
  });
  result.ranked = std::move(scores);
  if (!result.ranked.empty() && result.ranked.front().score > 0) {
    result.best = result.ranked.front();
    if (result.status == ScoreStatus::Ok) {
      const auto inside_n = std::count(m.inside.begin(), m.inside.end(), 1);
      result.message = "best viewpoint " + std::to_string(result.best->viewpoint_id) + " (place " +
                       std::to_string(result.best->place_id) + ")";
      if (static_cast<std::size_t>(inside_n) < m.views.size())
        result.message += "; " + std::to_string(m.views.size() - static_cast<std::size_t>(inside_n)) +
                          " viewpoint(s) outside the map scored 0";
    }
  } else if (result.status == ScoreStatus::Ok) {
    result.status = ScoreStatus::NothingVisible;
    result.message = "no reachable viewpoint sees a voxel of the region: all scores are 0";
  }
  st.seconds = seconds_since(t0);
  return result;
}

}  // namespace qaview::visibility
