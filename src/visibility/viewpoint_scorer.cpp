// ViewpointScorer: ray casting per viewpoint (or per place, panoramic) and the orchestration of
// the visibility index, its incremental update and the sparse sums that answer a descriptor.
//
// The stages live in private headers: detail/field_table.hpp (the fixed-point field: why every
// path gives bit-identical scores), detail/visibility_index.hpp (ids, lists, ray counts, merge),
// detail/incremental_update.hpp (which viewpoints and rays a change can affect, net deltas) and
// detail/cast_units.hpp (viewpoints grouped by the ray set they share, and casting them).
#include "qaview/visibility/viewpoint_scorer.hpp"

#include <algorithm>
#include <cmath>
#include <unordered_map>

#include <tbb/enumerable_thread_specific.h>
#include <tbb/info.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "qaview/core/error.hpp"
#include "qaview/core/stopwatch.hpp"
#include "qaview/visibility/score_ranking.hpp"
#include "visibility/detail/cast_units.hpp"
#include "visibility/detail/field_table.hpp"
#include "visibility/detail/incremental_update.hpp"
#include "visibility/detail/interest.hpp"
#include "visibility/detail/key_table.hpp"
#include "visibility/detail/visibility_index.hpp"

namespace qaview::visibility {
namespace {

using detail::CastBuffers;
using detail::CastUnit;
using detail::FieldTable;
using detail::KeyTable;
using detail::PackedKey;
using detail::ViewKeyCounts;

}  // namespace

Validation ScorerOptions::validate() const {
  if (threads < 0) return invalid("threads", "must be >= 0 (got " + std::to_string(threads) + ")");
  if (backend == RayCasterBackend::Embree && !ignore_unknown)
    return invalid("ignore_unknown", "the Embree backend needs ignore_unknown = true (use the OctoMap backend)");
  for (std::size_t i = 0; i < interest.size(); ++i)
    if (interest[i].empty() || !interest[i].min.allFinite() || !interest[i].max.allFinite())
      return invalid("interest[" + std::to_string(i) + "]", "must be a finite, non-empty box");
  return nested("embree", embree.validate());
}

std::string to_string(ScoreStatus status) {
  switch (status) {
    case ScoreStatus::Ok:
      return "ok";
    case ScoreStatus::EmptyField:
      return "empty_field";
    case ScoreStatus::NothingVisible:
      return "nothing_visible";
    case ScoreStatus::NoViewpoints:
      return "no_viewpoints";
    case ScoreStatus::NoViewpointInsideMap:
      return "no_viewpoint_inside_map";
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
  detail::UnitCaster unit_caster;
  std::vector<std::uint8_t> reachable;
  std::vector<std::uint8_t> inside;
  world::Box3 bounds;  // the tree's metric bounds when `inside` was computed (empty: empty tree)
  std::unordered_map<int, std::size_t> index_of;
  std::vector<CastUnit> units;
  bool indexed = false;
  detail::VisibilityIndex index;
  VisibilityIndexStats index_stats;
  // Per unit, the first hit of each of its rays as last cast (detail::HitRecord codes; empty:
  // not cast, e.g. outside the map, or the camera's range does not fit a record): an update
  // re-casts only the rays that reach a changed box (detail::ReachFilter), and only after the
  // change. With interest boxes only the relevant rays are recorded, in the order of
  // `relevant[u]`.
  std::vector<std::vector<std::uint32_t>> hits;
  bool record_hits = false;
  // With interest boxes (ScorerOptions::interest): per unit, its rays that can pass through one
  // and the bounds of their segments up to where they leave the last (detail/interest.hpp).
  detail::Interest interest;
  std::vector<std::vector<std::uint32_t>> relevant;
  std::vector<world::Box3> unit_bounds;
  world::Box3 relevant_hull;  // of every unit's bounds: the caster matters only inside it

  Impl(const octomap::OcTree& t, std::vector<topology::Viewpoint> v, const world::CameraParameters& c, ScorerOptions o)
      : tree(&t), views(std::move(v)), camera(c), options(std::move(o)), unit_caster(c, options.panoramic) {
    throw_if_invalid(options.validate(), "ScorerOptions");
    if (options.backend == RayCasterBackend::Embree) {
      auto e = std::make_unique<EmbreeRayCaster>(t, RayCastOptions{options.ignore_unknown}, options.embree);
      embree = e.get();
      caster = std::move(e);
    } else {
      caster = std::make_unique<OctomapRayCaster>(t, RayCastOptions{options.ignore_unknown});
    }
    reachable.assign(views.size(), 1);
    for (std::size_t i = 0; i < views.size(); ++i) {
      if (!index_of.emplace(views[i].id, i).second)
        throw InvalidArgument("viewpoints", "duplicate viewpoint id " + std::to_string(views[i].id));
    }
    compute_inside();
    units = unit_caster.units(views);
    record_hits = detail::HitRecord::fits(camera.max_range_m, t.getResolution());
    if (!options.interest.empty()) find_relevant_rays();
  }

  /// With interest boxes: each unit's relevant rays and their bounds.
  void find_relevant_rays() {
    interest = detail::Interest(options.interest, *tree);
    relevant.assign(units.size(), {});
    unit_bounds.assign(units.size(), world::Box3{});
    tbb::enumerable_thread_specific<detail::InterestScratch> scratch;
    parallel(units.size(), [&](std::size_t u) {
      // A single view that cannot see a box (range, horizontal field of view) has no ray into it.
      if (!units[u].panoramic && std::none_of(interest.grown().begin(), interest.grown().end(), [&](const auto& b) {
            return detail::may_see(views[units[u].views[0]], camera, b);
          }))
        return;
      auto ui = detail::unit_interest(unit_caster, units[u], interest, tree->getResolution(), scratch.local());
      relevant[u] = std::move(ui.rays);
      unit_bounds[u] = ui.bounds;
    });
    relevant_hull = detail::bounding_box(unit_bounds);
  }

  /// Brings the caster up to date after a change inside `boxes` (their hull `changed`). With
  /// interest boxes, only for the boxes within some unit's bounds: a relevant ray meets the mesh
  /// elsewhere only after leaving the last interest box, where no hit matters.
  void update_caster(std::span<const world::Box3> boxes, const world::Box3& changed) {
    if (!embree) return;
    if (!interest.restricts()) {
      embree->update(*tree, changed.min, changed.max);
      return;
    }
    world::Box3 needed;
    for (const auto& b : boxes)
      if (b.intersects(relevant_hull) &&
          std::any_of(unit_bounds.begin(), unit_bounds.end(), [&](const world::Box3& u) { return b.intersects(u); }))
        needed.extend(b);
    if (!needed.empty()) embree->update(*tree, needed.min, needed.max);
  }

  /// Recomputes the tree's bounds (a walk over every leaf) and which viewpoints lie inside.
  void compute_inside() {
    inside.assign(views.size(), 0);
    bounds = world::Box3{};
    if (tree->size() == 0) return;
    double x0, y0, z0, x1, y1, z1;
    tree->getMetricMin(x0, y0, z0);
    tree->getMetricMax(x1, y1, z1);
    bounds.min = {x0, y0, z0};
    bounds.max = {x1, y1, z1};
    for (std::size_t i = 0; i < views.size(); ++i) {
      const auto& v = views[i];
      inside[i] = std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.theta) && v.x >= x0 && v.x <= x1 &&
                  v.y >= y0 && v.y <= y1;
    }
  }

  /// After a change inside `changed`: the bounds can only have grown past it (updates set
  /// voxels, they do not delete nodes), so they are recomputed only when it reaches outside.
  void update_inside(const world::Box3& changed) {
    const bool within = !bounds.empty() && (changed.min.array() >= bounds.min.array()).all() &&
                        (changed.max.array() <= bounds.max.array()).all();
    if (!within) compute_inside();
  }

  /// Casts the rays of unit `ui` into s.hits (with interest boxes only the relevant ones, the
  /// others no hit); the number of rays cast (0 when outside the map or none is relevant).
  std::size_t cast_unit(std::size_t ui, CastBuffers& s) const {
    const CastUnit& u = units[ui];
    if (!inside[u.views[0]]) return 0;
    if (!interest.restricts()) return unit_caster.cast(*caster, u, s);
    const auto& rays = relevant[ui];
    s.hits.assign(unit_caster.cells(u).size(), RayHit{});
    if (rays.empty()) return 0;
    unit_caster.cast_selected(*caster, u, rays, s, s.sub_hits);
    for (std::size_t i = 0; i < rays.size(); ++i) s.hits[rays[i]] = s.sub_hits[i];
    return rays.size();
  }

  /// The slack of the reach test: a voxel's diagonal (the hit voxel is entered within half of it
  /// before its centre; the rest covers float rounding).
  double reach_slack() const noexcept { return std::sqrt(3.0) * tree->getResolution(); }
  detail::HitRecord hit_record(const CastUnit& u) const {
    return detail::HitRecord(*tree, unit_caster.origin(u).cast<double>());
  }

  /// Casts the given units and returns their views' visible voxels with ray counts; records
  /// their rays' hits.
  std::vector<ViewKeyCounts> cast_units(const std::vector<std::size_t>& which, std::size_t& rays,
                                        const Progress& progress) {
    std::vector<std::vector<ViewKeyCounts>> per_unit(which.size());
    std::vector<std::size_t> unit_rays(which.size(), 0);
    tbb::enumerable_thread_specific<CastBuffers> buffers;
    hits.resize(units.size());
    parallel(which.size(), [&](std::size_t k) {
      progress.throw_if_cancelled();
      CastBuffers& s = buffers.local();
      const CastUnit& u = units[which[k]];
      unit_rays[k] = cast_unit(which[k], s);
      auto& r = hits[which[k]];
      r.clear();
      if (unit_rays[k] == 0) return;
      if (record_hits) {
        const detail::HitRecord record = hit_record(u);
        if (interest.restricts()) {
          const auto& kept = relevant[which[k]];
          r.resize(kept.size());
          for (std::size_t i = 0; i < kept.size(); ++i) r[i] = record.encode(s.hits[kept[i]]);
        } else {
          r.resize(s.hits.size());
          for (std::size_t n = 0; n < s.hits.size(); ++n) r[n] = record.encode(s.hits[n]);
        }
      }
      detail::keep_interest_hits(s.hits, interest);
      unit_caster.count_hits(u, s, per_unit[k]);
    });
    std::vector<ViewKeyCounts> out;
    for (auto& u : per_unit)
      for (auto& e : u) out.push_back(std::move(e));
    for (std::size_t r : unit_rays) rays += r;
    return out;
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

  /// Replaces the index entries of the given views; voxels new to the index get ids in key
  /// order after the existing ones (deterministic).
  /// `known`: every key already has an id (skips the scan for new voxels).
  void store_lists(const std::vector<ViewKeyCounts>& fresh, bool known = false) {
    if (!known) index.add_missing_ids(fresh);
    parallel(fresh.size(), [&](std::size_t f) { index.store(fresh[f].view, fresh[f].hits); });
  }

  void refresh_index_stats() {
    index_stats.viewpoints = views.size();
    index_stats.entries = index.entries();
    index_stats.voxels = index.voxels();
    index_stats.memory_bytes = index.memory_bytes();
    index_stats.reach_bytes = hits.capacity() * sizeof(hits[0]);
    for (const auto& r : hits) index_stats.reach_bytes += r.capacity() * sizeof(std::uint32_t);
  }
};

ViewpointScorer::ViewpointScorer(const octomap::OcTree& tree, std::vector<topology::Viewpoint> viewpoints,
                                 const world::CameraParameters& camera, ScorerOptions options)
    : impl_(std::make_unique<Impl>(tree, std::move(viewpoints), camera, std::move(options))) {}
ViewpointScorer::~ViewpointScorer() = default;
ViewpointScorer::ViewpointScorer(ViewpointScorer&&) noexcept = default;
ViewpointScorer& ViewpointScorer::operator=(ViewpointScorer&&) noexcept = default;

const std::vector<topology::Viewpoint>& ViewpointScorer::viewpoints() const noexcept {
  return impl_->views;
}
const RayCaster& ViewpointScorer::caster() const noexcept {
  return *impl_->caster;
}
bool ViewpointScorer::has_index() const noexcept {
  return impl_->indexed;
}
const VisibilityIndexStats& ViewpointScorer::index_stats() const noexcept {
  return impl_->index_stats;
}

void ViewpointScorer::set_reachable(int viewpoint_id, bool reachable) {
  const auto it = impl_->index_of.find(viewpoint_id);
  if (it == impl_->index_of.end())
    throw InvalidArgument("viewpoint_id", "no viewpoint " + std::to_string(viewpoint_id));
  impl_->reachable[it->second] = reachable ? 1 : 0;
}

bool ViewpointScorer::reachable(int viewpoint_id) const {
  const auto it = impl_->index_of.find(viewpoint_id);
  if (it == impl_->index_of.end())
    throw InvalidArgument("viewpoint_id", "no viewpoint " + std::to_string(viewpoint_id));
  return impl_->reachable[it->second] != 0;
}

std::vector<octomap::OcTreeKey> ViewpointScorer::visible_voxels(std::size_t viewpoint_index) const {
  const Impl& m = *impl_;
  if (viewpoint_index >= m.views.size())
    throw InvalidArgument("viewpoint_index", "must be < " + std::to_string(m.views.size()));
  std::vector<PackedKey> keys;
  if (m.indexed) {
    keys = m.index.keys(viewpoint_index);
  } else {
    for (std::size_t ui = 0; ui < m.units.size(); ++ui) {
      const CastUnit& u = m.units[ui];
      const auto it = std::find(u.views.begin(), u.views.end(), viewpoint_index);
      if (it == u.views.end()) continue;
      CastBuffers s;
      if (m.cast_unit(ui, s) == 0) break;
      m.unit_caster.for_each_view_hits(
          u, s, [&](PackedKey p) { return m.interest.contains(p); },
          [&](std::size_t k, const std::vector<PackedKey>& hits) {
            if (u.views[k] == viewpoint_index) keys = hits;
          });
      detail::sort_unique(keys);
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
  const Stopwatch clock;
  progress("visibility index", 0.0);
  std::vector<std::size_t> all(m.units.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
  std::size_t rays = 0;
  auto fresh = m.cast_units(all, rays, progress);
  // Ids in key order over the union of the visible voxels: lists sorted by key are then sorted
  // by id, and the ids of a region's voxels form a narrow window.
  std::vector<PackedKey> all_keys, tmp;
  for (const auto& [vi, kc] : fresh) all_keys.insert(all_keys.end(), kc.keys.begin(), kc.keys.end());
  detail::radix_sort(all_keys, tmp);
  all_keys.erase(std::unique(all_keys.begin(), all_keys.end()), all_keys.end());
  m.index.reset(m.views.size(), all_keys.size());
  m.index.add_ids(all_keys);
  m.store_lists(fresh, true);
  m.indexed = true;
  m.index_stats = {};
  m.refresh_index_stats();
  m.index_stats.rays_cast = rays;
  m.index_stats.build_seconds = clock.seconds();
  progress("visibility index", 1.0);
  return m.index_stats;
}

IndexUpdateStats ViewpointScorer::update(std::span<const world::Box3> boxes) {
  Impl& m = *impl_;
  IndexUpdateStats st;
  const world::Box3 changed = detail::bounding_box(boxes);
  if (changed.empty()) return st;
  const Stopwatch total;
  if (!m.indexed) {
    m.update_caster(boxes, changed);
    m.update_inside(changed);
    st.caster_seconds = st.seconds = total.seconds();
    return st;
  }
  std::vector<world::Box3> grown;
  for (const auto& b : boxes)
    if (!b.empty()) grown.push_back(detail::grown_for_rounding(b, m.tree->getResolution()));
  const auto old_inside = m.inside;
  m.update_inside(changed);
  // Units re-cast whole / ray by ray. The OctoMap caster reads the live tree: it cannot cast
  // "before", so its units go whole.
  detail::UpdatePlan plan =
      detail::plan_update(m.units, m.views, m.camera, old_inside, m.inside, grown, m.embree != nullptr, m.unit_bounds);
  auto& whole = plan.whole;
  const auto& per_ray = plan.per_ray;
  std::vector<detail::RayDelta> deltas(per_ray.size());
  tbb::enumerable_thread_specific<CastBuffers> buffers;
  tbb::enumerable_thread_specific<detail::ThroughScratch> through;
  tbb::enumerable_thread_specific<std::vector<world::Box3>> unit_boxes;
  tbb::enumerable_thread_specific<std::vector<std::uint32_t>> selected;
  Stopwatch lap;
  // The rays of unit k through the boxes (with a record, their slots in it): with interest boxes
  // only the relevant ones, through the boxes within their bounds.
  const auto select = [&](std::size_t k, const detail::ReachFilter& filter) {
    const std::size_t ui = per_ray[k];
    auto& d = deltas[k];
    if (!m.interest.restricts()) {
      detail::rays_through(m.unit_caster, m.units[ui], grown, d.rays, filter, &through.local());
      d.slots = d.rays;
      return;
    }
    auto& near = unit_boxes.local();
    near.clear();
    for (const auto& b : grown)
      if (b.intersects(m.unit_bounds[ui])) near.push_back(b);
    if (!filter.hits.empty()) {  // the record holds just the relevant rays
      detail::rays_through(m.unit_caster, m.units[ui], near, d.rays, filter, &through.local(), &d.slots);
      return;
    }
    auto& all = selected.local();
    detail::rays_through(m.unit_caster, m.units[ui], near, all, filter, &through.local());
    d.rays.clear();
    std::set_intersection(all.begin(), all.end(), m.relevant[ui].begin(), m.relevant[ui].end(),
                          std::back_inserter(d.rays));
  };
  // Before the change: the recorded hits, or (without a record) the rays cast on the old mesh.
  std::size_t rays = 0;
  m.parallel(per_ray.size(), [&](std::size_t k) {
    const std::size_t ui = per_ray[k];
    const CastUnit& u = m.units[ui];
    const auto& recorded = m.hits[ui];
    if (recorded.empty()) {
      select(k, {});
      m.unit_caster.cast_selected(*m.caster, u, deltas[k].rays, buffers.local(), deltas[k].before);
      return;
    }
    const detail::HitRecord record = m.hit_record(u);
    select(k, {recorded, &record, m.reach_slack(),
               m.interest.restricts() ? std::span<const std::uint32_t>(m.relevant[ui])
                                      : std::span<const std::uint32_t>{}});
    deltas[k].before.resize(deltas[k].rays.size());
    for (std::size_t i = 0; i < deltas[k].rays.size(); ++i)
      deltas[k].before[i] = record.decode(recorded[deltas[k].slots[i]]);
  });
  double cast_s = lap.restart();
  m.update_caster(boxes, changed);
  st.caster_seconds = lap.restart();
  m.parallel(per_ray.size(), [&](std::size_t k) {
    const CastUnit& u = m.units[per_ray[k]];
    m.unit_caster.cast_selected(*m.caster, u, deltas[k].rays, buffers.local(), deltas[k].after);
    auto& recorded = m.hits[per_ray[k]];
    if (!recorded.empty()) {
      const detail::HitRecord record = m.hit_record(u);
      for (std::size_t i = 0; i < deltas[k].rays.size(); ++i)
        recorded[deltas[k].slots[i]] = record.encode(deltas[k].after[i]);
    }
    // Hits outside the interest never enter the index (the records keep them for the reach test).
    detail::keep_interest_hits(deltas[k].before, m.interest);
    detail::keep_interest_hits(deltas[k].after, m.interest);
  });
  // Net count changes per view (parallel), ids for voxels new to the index (in key order), merge.
  std::vector<std::vector<detail::ViewDelta>> nets(per_ray.size());
  m.parallel(per_ray.size(), [&](std::size_t k) {
    nets[k] = detail::net_deltas(m.units[per_ray[k]], deltas[k], m.unit_caster.panorama());
  });
  m.index.add_missing_ids(nets);
  std::vector<std::uint8_t> failed(per_ray.size(), 0);
  m.parallel(per_ray.size(), [&](std::size_t k) {
    for (const auto& [vi, net] : nets[k])
      if (!m.index.merge(vi, net)) failed[k] = 1;
  });
  for (std::size_t k = 0; k < per_ray.size(); ++k) {
    rays += (m.hits[per_ray[k]].empty() ? 2 : 1) * deltas[k].rays.size();
    if (failed[k]) whole.push_back(per_ray[k]);
  }
  auto fresh = m.cast_units(whole, rays, {});
  for (std::size_t u : whole)
    for (std::size_t vi : m.units[u].views)
      if (!m.inside[vi]) m.index.clear(vi);
  m.store_lists(fresh);
  m.refresh_index_stats();
  cast_s += lap.seconds();
  st.cast_seconds = cast_s;
  for (std::size_t u : per_ray) st.viewpoints_recast += m.units[u].views.size();
  for (std::size_t u : whole) st.viewpoints_recast += m.units[u].views.size();
  st.rays_cast = rays;
  st.seconds = total.seconds();
  return st;
}

ScoreResult ViewpointScorer::score(const world::InformationField& field, const Progress& progress) const {
  const Impl& m = *impl_;
  const Stopwatch total;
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
  const FieldTable f = detail::make_field_table(field);
  if (m.interest.restricts())
    for (PackedKey p : f.keys)
      if (!m.interest.contains(p))
        throw InvalidArgument("field", "a weighted voxel lies outside every box of ScorerOptions::interest");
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
    const Stopwatch casting;
    if (m.indexed) {
      st.used_index = true;
      const detail::IdWeights w = m.index.weights(f);
      if (!w.empty()) {
        m.parallel(m.views.size(), [&](std::size_t i) {
          if (!m.reachable[i] || !m.inside[i]) return;
          const detail::IdSum s = m.index.sum(i, w);
          sums[i] = s.sum;
          counts[i] = s.voxels;
        });
      }
    } else {
      std::vector<std::size_t> which;
      std::vector<std::uint8_t> pruned(m.views.size(), 0);
      const double res = m.tree->getResolution();
      for (std::size_t u = 0; u < m.units.size(); ++u) {
        bool needed = false;
        for (std::size_t vi : m.units[u].views) {
          if (!m.inside[vi] || !m.reachable[vi]) continue;
          const Eigen::Vector3d camera_at(m.views[vi].x, m.views[vi].y, m.camera.height_m);
          if (m.options.prune && f.distance_to(camera_at, res) > m.camera.max_range_m + 1e-3) {
            pruned[vi] = 1;
            continue;
          }
          needed = true;
        }
        if (needed) which.push_back(u);
      }
      std::vector<std::size_t> unit_rays(which.size(), 0);
      tbb::enumerable_thread_specific<CastBuffers> buffers;
      m.parallel(which.size(), [&](std::size_t k) {
        progress.throw_if_cancelled();
        const CastUnit& u = m.units[which[k]];
        CastBuffers& sc = buffers.local();
        unit_rays[k] = m.cast_unit(which[k], sc);
        if (unit_rays[k] == 0) return;
        // Only hits inside the field's key box can carry weight: de-duplicate just those.
        m.unit_caster.for_each_view_hits(
            u, sc, [&](PackedKey p) { return f.in_box(p); },
            [&](std::size_t j, const std::vector<PackedKey>& keys) {
              std::int64_t sum = 0;
              std::size_t c = 0;
              sc.seen.begin(keys.size());
              for (PackedKey p : keys) {
                if (!sc.seen.insert(p)) continue;
                const std::uint32_t w = f.table.find(p);
                if (w == KeyTable::kNone) continue;
                sum += f.fixed[w];
                ++c;
              }
              sums[u.views[j]] = sum;
              counts[u.views[j]] = c;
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
    st.cast_seconds = casting.seconds();
    for (std::size_t i = 0; i < m.views.size(); ++i) {
      if (!m.reachable[i] || !m.inside[i]) continue;
      scores[i].score = static_cast<double>(sums[i]) * f.scale;
      scores[i].visible = counts[i];
    }
    progress("score", 1.0);
  }
  result.ranked = std::move(scores);
  rank_scores(result);
  if (result.best) {
    if (result.status == ScoreStatus::Ok) {
      result.message = "best viewpoint " + std::to_string(result.best->viewpoint_id) + " (place " +
                       std::to_string(result.best->place_id) + ")";
      if (inside_count < m.views.size())
        result.message +=
            "; " + std::to_string(m.views.size() - inside_count) + " viewpoint(s) outside the map scored 0";
    }
  } else if (result.status == ScoreStatus::Ok) {
    result.status = ScoreStatus::NothingVisible;
    result.message = "no reachable viewpoint sees a voxel of the region: all scores are 0";
  }
  st.seconds = total.seconds();
  return result;
}

}  // namespace qaview::visibility
