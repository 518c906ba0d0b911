#include "qaview/execution/live_scorer.hpp"

#include "qaview/execution/frame_insert.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <unordered_map>
#include <unordered_set>

#include "qaview/base/scene_field.hpp"
#include "qaview/core/error.hpp"
#include "qaview/core/stopwatch.hpp"
#include "qaview/visibility/score_ranking.hpp"
#include "qaview/world/rasterize.hpp"

namespace qaview::execution {

Validation LiveScorerOptions::validate() const {
  if (auto why = nested("scorer", scorer.validate())) return why;
  if (!(std::isfinite(ground_clearance_m) && ground_clearance_m >= 0))
    return invalid("ground_clearance_m", "must be finite and >= 0 metres");
  if (!std::isfinite(floor_z_m)) return invalid("floor_z_m", "must be finite");
  if (flip_group_voxels < 1 || flip_group_voxels > 1024 || (flip_group_voxels & (flip_group_voxels - 1)) != 0)
    return invalid("flip_group_voxels", "must be a power of two in [1, 1024]");
  return std::nullopt;
}

struct LiveScorer::Impl {
  const base::Scene* scene;
  world::VoxelMap* m3d;
  LiveScorerOptions options;
  std::vector<language::ScoredDescriptor> descriptors;
  std::vector<world::InformationField> fields;
  std::vector<world::FieldInputs> inputs;       // per descriptor: the location's cells, the target's prior
  std::vector<topology::Viewpoint> all;         // the scene's viewpoints
  std::vector<topology::Viewpoint> candidates;  // those within range of a location
  std::unordered_set<int> candidate_ids;
  std::unordered_set<int> unreachable;  // every viewpoint marked unreachable (candidates or not)
  std::size_t inaccessible = 0;
  std::unique_ptr<visibility::ViewpointScorer> scorer;

  const world::Location& location_of(const world::Descriptor& z) const {
    if (scene->region && (z.location.empty() || z.location == scene->region->id)) return *scene->region;
    const world::Location* l = scene->world ? scene->world->semantics.find_location(z.location) : nullptr;
    if (!l) throw InvalidArgument("descriptor", "no location '" + z.location + "' in the scene");
    return *l;
  }
};

namespace {

/// Horizontal distance from p to a 2D box (0 inside).
double distance_to(const world::BoundingBox& b, const Eigen::Vector2d& p) {
  const double dx = std::max({b.min.x() - p.x(), 0.0, p.x() - b.max.x()});
  const double dy = std::max({b.min.y() - p.y(), 0.0, p.y() - b.max.y()});
  return std::hypot(dx, dy);
}

/// The boxes (voxel bounds, map frame) of the flipped voxels grouped by cubes of `side` voxels
/// (a power of two), in key order.
std::vector<world::Box3> group_boxes(const world::VoxelMap& m3d, const std::vector<octomap::OcTreeKey>& keys,
                                     int side) {
  int shift = 0;
  while ((1 << shift) < side) ++shift;
  struct Range {
    octomap::OcTreeKey lo, hi;
  };
  std::map<std::array<unsigned, 3>, Range> groups;
  for (const auto& k : keys) {
    const std::array<unsigned, 3> g{static_cast<unsigned>(k[0]) >> shift, static_cast<unsigned>(k[1]) >> shift,
                                    static_cast<unsigned>(k[2]) >> shift};
    auto [it, fresh] = groups.try_emplace(g, Range{k, k});
    if (fresh) continue;
    for (int a = 0; a < 3; ++a) {
      it->second.lo[a] = std::min(it->second.lo[a], k[a]);
      it->second.hi[a] = std::max(it->second.hi[a], k[a]);
    }
  }
  const double half = 0.5 * m3d.resolution();
  std::vector<world::Box3> boxes;
  boxes.reserve(groups.size());
  const Eigen::Vector3d h = Eigen::Vector3d::Constant(half);
  for (const auto& [g, r] : groups) boxes.push_back({m3d.center(r.lo) - h, m3d.center(r.hi) + h});
  return boxes;
}

}  // namespace

LiveScorer::LiveScorer(const base::Scene& scene, world::VoxelMap& m3d,
                       std::vector<language::ScoredDescriptor> descriptors, const LiveScorerOptions& options,
                       const Progress& progress)
    : impl_(std::make_unique<Impl>()) {
  throw_if_invalid(options.validate(), "LiveScorerOptions");
  if (descriptors.empty()) throw InvalidArgument("descriptors", "at least one descriptor is needed");
  Impl& m = *impl_;
  m.scene = &scene;
  m.m3d = &m3d;
  m.options = options;
  m.descriptors = std::move(descriptors);
  m.all = scene.topomap.viewpoints();
  // Fields and the locations' boxes and cells.
  std::vector<world::BoundingBox> boxes;
  for (const auto& d : m.descriptors) {
    const world::Location& l = m.location_of(d.descriptor());
    m.inputs.push_back(base::scene_field_inputs(scene, d.descriptor()));
    m.fields.push_back(world::compute_information_field(m3d, scene.map.geometry(), m.inputs.back()));
    boxes.push_back(world::bounding_box(l.area));
  }
  // Candidates: a camera farther than the range (horizontally) from every location's box cannot
  // see any voxel of the fields, now or after any update.
  const double reach = scene.camera.max_range_m + 1e-3;
  for (const auto& v : m.all) {
    bool near = false;
    for (const auto& b : boxes) near = near || distance_to(b, {v.x, v.y}) <= reach;
    if (near) {
      m.candidates.push_back(v);
      m.candidate_ids.insert(v.id);
    }
  }
  visibility::ScorerOptions scorer_options = options.scorer;
  if (options.index_locations_only)
    for (const auto& in : m.inputs)  // every voxel of a field lies in the box above its location
      if (!in.box.empty()) scorer_options.interest.push_back(in.box);
  m.scorer = std::make_unique<visibility::ViewpointScorer>(m3d, m.candidates, scene.camera, scorer_options);
  // Inaccessible locations: looked into from outside, never driven to.
  if (!options.allow_inaccessible && scene.world)
    for (const auto& v : m.all)
      if (!scene.world->semantics.accessible_at({v.x, v.y})) {
        set_reachable(v.id, false);
        ++m.inaccessible;
      }
  m.scorer->build_index(progress);
}

LiveScorer::~LiveScorer() = default;
LiveScorer::LiveScorer(LiveScorer&&) noexcept = default;
LiveScorer& LiveScorer::operator=(LiveScorer&&) noexcept = default;

FrameIntegration LiveScorer::integrate(const DepthFrame& frame) {
  Impl& m = *impl_;
  const Stopwatch total;
  FrameIntegration out;
  out.stamp = frame.stamp;
  Stopwatch lap;
  const FrameInsert in =
      insert_frame(*m.m3d, frame, {m.options.floor_z_m, m.options.ground_clearance_m, m.options.ray_tracing});
  out.points = in.points;
  out.ground_points = in.ground_points;
  out.dropped_points = in.dropped_points;
  out.skipped = in.skipped;
  const world::VoxelUpdate& u = in.update;
  out.insert_s = lap.restart();
  out.voxels_changed = u.voxels_changed;
  out.voxels_flipped = u.flipped.size();
  out.flipped = u.occupancy_changed;
  out.flipped_keys = u.flipped;
  if (!u.flipped.empty()) {
    // A field changes only in the columns of its location where occupancy flipped.
    for (std::size_t k = 0; k < m.descriptors.size(); ++k)
      if (world::update_information_field(m.fields[k], *m.m3d, m.scene->map.geometry(), m.inputs[k], u.flipped))
        ++out.fields_recomputed;
    out.field_s = lap.restart();
    const auto boxes = group_boxes(*m.m3d, u.flipped, m.options.flip_group_voxels);
    out.flip_groups = boxes.size();
    out.index = m.scorer->update(boxes);
    out.update_s = lap.restart();
  }
  out.total_s = total.seconds();
  return out;
}

visibility::ScoreResult LiveScorer::scores() const {
  return scores_of(impl_->fields);
}

visibility::ScoreResult LiveScorer::scores_of(std::span<const world::InformationField> fields) const {
  const Impl& m = *impl_;
  if (fields.size() != m.descriptors.size())
    throw InvalidArgument("fields", std::to_string(fields.size()) + " fields for " +
                                        std::to_string(m.descriptors.size()) + " descriptors");
  std::vector<visibility::ScoreResult> per_z;
  std::vector<double> probabilities;
  for (std::size_t k = 0; k < m.descriptors.size(); ++k) {
    per_z.push_back(m.scorer->score(fields[k]));
    probabilities.push_back(m.descriptors[k].score);
  }
  visibility::ScoreResult out = base::combine_scores(per_z, probabilities, m.options.combination);
  // The viewpoints out of range of every location: score 0, as pruned.
  for (const auto& v : m.all) {
    if (m.candidate_ids.count(v.id)) continue;
    visibility::ViewpointScore s;
    s.viewpoint_id = v.id;
    s.place_id = v.place_id;
    s.x = v.x;
    s.y = v.y;
    s.theta = v.theta;
    s.reachable = !m.unreachable.count(v.id);
    s.pruned = true;
    out.ranked.push_back(s);
  }
  out.stats.viewpoints = m.all.size();
  visibility::rank_scores(out);
  return out;
}

std::vector<octomap::OcTreeKey> LiveScorer::visible_voxels(int viewpoint_id) const {
  const Impl& m = *impl_;
  for (std::size_t i = 0; i < m.candidates.size(); ++i)
    if (m.candidates[i].id == viewpoint_id) return m.scorer->visible_voxels(i);
  if (std::none_of(m.all.begin(), m.all.end(), [&](const auto& v) { return v.id == viewpoint_id; }))
    throw InvalidArgument("viewpoint_id", "no viewpoint " + std::to_string(viewpoint_id));
  return {};
}

void LiveScorer::mark_place_unreachable(int place_id) {
  for (const auto& v : impl_->all)
    if (v.place_id == place_id) set_reachable(v.id, false);
}

void LiveScorer::set_reachable(int viewpoint_id, bool reachable) {
  Impl& m = *impl_;
  if (m.candidate_ids.count(viewpoint_id)) {
    m.scorer->set_reachable(viewpoint_id, reachable);
  } else if (std::none_of(m.all.begin(), m.all.end(), [&](const auto& v) { return v.id == viewpoint_id; })) {
    throw InvalidArgument("viewpoint_id", "no viewpoint " + std::to_string(viewpoint_id));
  }
  if (reachable)
    m.unreachable.erase(viewpoint_id);
  else
    m.unreachable.insert(viewpoint_id);
}

bool LiveScorer::reachable(int viewpoint_id) const {
  const Impl& m = *impl_;
  if (m.unreachable.count(viewpoint_id)) return false;
  return std::any_of(m.all.begin(), m.all.end(), [&](const auto& v) { return v.id == viewpoint_id; });
}

const std::vector<language::ScoredDescriptor>& LiveScorer::descriptors() const noexcept {
  return impl_->descriptors;
}
const std::vector<world::InformationField>& LiveScorer::fields() const noexcept {
  return impl_->fields;
}
const std::vector<topology::Viewpoint>& LiveScorer::candidates() const noexcept {
  return impl_->candidates;
}
std::size_t LiveScorer::inaccessible_viewpoints() const noexcept {
  return impl_->inaccessible;
}
const world::VoxelMap& LiveScorer::voxels() const noexcept {
  return *impl_->m3d;
}
const visibility::RayCaster& LiveScorer::caster() const {
  return impl_->scorer->caster();
}
const visibility::VisibilityIndexStats& LiveScorer::index_stats() const {
  return impl_->scorer->index_stats();
}

visibility::ScoreResult score_from_scratch(const base::Scene& scene, const world::VoxelMap& m3d, const LiveScorer& live,
                                           const LiveScorerOptions& options) {
  const auto all = scene.topomap.viewpoints();
  visibility::ViewpointScorer scorer(m3d, all, scene.camera, options.scorer);
  for (const auto& v : all)
    if (!live.reachable(v.id)) scorer.set_reachable(v.id, false);
  std::vector<visibility::ScoreResult> per_z;
  std::vector<double> probabilities;
  for (const auto& d : live.descriptors()) {
    per_z.push_back(scorer.score(base::scene_field(scene, m3d, d.descriptor())));
    probabilities.push_back(d.score);
  }
  return base::combine_scores(per_z, probabilities, options.combination);
}

}  // namespace qaview::execution
