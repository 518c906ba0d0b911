// The verdict of a recall: the stored images looked at with a detector (docs/design/verdict.md,
// "Recall").
#include "memory/detail/recall_verdict.hpp"

#include <algorithm>
#include <optional>
#include <unordered_set>

#include "qaview/base/scene_field.hpp"
#include "qaview/core/angles.hpp"
#include "qaview/core/strings.hpp"
#include "qaview/execution/detection_area.hpp"
#include "qaview/visibility/camera_rays.hpp"

namespace qaview::memory::detail {

namespace {

/// The presence belief of each descriptor whose target the detector sees, weighed by P(z | q),
/// and what an image shows of each one's field.
struct Beliefs {
  std::vector<language::ScoredDescriptor> descriptors;
  std::vector<std::shared_ptr<const world::InformationField>> fields;
  std::vector<execution::PresenceBelief> of;
  double total = 0;  // Σ P(z | q) over them

  /// Per descriptor, the cells of its field an image from (x, y) at yaw `theta` shows (a dense
  /// cast on the scene's M3D, execution::cells_shown).
  std::vector<std::vector<std::size_t>> shown(const base::Scene& scene, const RecallOptions& options,
                                              const visibility::RayCaster& caster,
                                              const visibility::CameraRayGrid& rays, double x, double y,
                                              double theta) const {
    std::vector<std::vector<std::size_t>> out(of.size());
    for (std::size_t k = 0; k < of.size(); ++k)
      out[k] = execution::cells_shown(caster, scene.voxels, rays, x, y, theta, *fields[k], scene.map.geometry(),
                                      options.presence.detection_range_for(descriptors[k].target));
    return out;
  }

  /// P(present): the beliefs' mean weighted by P(z | q).
  double p_present() const {
    return mean([](const execution::PresenceBelief& b) { return b.p_present(); });
  }
  /// The share of the field seen by at least one image, weighted the same way.
  double mass_seen() const {
    return mean([](const execution::PresenceBelief& b) { return b.mass_seen(); });
  }
  template <typename F>
  double mean(F value) const {
    double sum = 0;
    for (std::size_t k = 0; k < of.size(); ++k) sum += descriptors[k].score * value(of[k]);
    return total > 0 ? sum / total : 0.0;
  }
};

/// The detections of `image` that count: sanitized against the detector's targets, confident
/// enough, of a descriptor's target and lying in its location (execution::detection_in_area);
/// which descriptor each is of goes to `found`.
std::vector<execution::Detection> relevant(const base::Scene& scene, const RecallOptions& options,
                                           const Beliefs& beliefs, const std::vector<std::string>& known,
                                           const execution::CameraImage& image, std::vector<execution::Detection> raw,
                                           execution::VerdictReport& v, std::vector<std::size_t>& found) {
  execution::SanitizedDetections s = execution::sanitize_detections(image, std::move(raw), known);
  v.dropped.empty_box += s.dropped.empty_box;
  v.dropped.outside_image += s.dropped.outside_image;
  v.dropped.bad_confidence += s.dropped.bad_confidence;
  v.dropped.unknown_target += s.dropped.unknown_target;
  v.dropped.bad_mask += s.dropped.bad_mask;
  const execution::PinholeIntrinsics k = execution::intrinsics_of(image, scene.camera);
  std::vector<execution::Detection> out;
  for (auto& det : s.kept) {
    std::optional<std::size_t> of;
    for (std::size_t z = 0; z < beliefs.descriptors.size() && !of && det.confidence >= options.presence.min_confidence;
         ++z) {
      const world::Location* l = scene.find_location(beliefs.descriptors[z].location);
      if (beliefs.descriptors[z].target == det.target && l &&
          execution::detection_in_area(scene.voxels, l->area, image, k, det, scene.camera.max_range_m))
        of = z;
    }
    if (!of) {
      ++v.ignored_detections;
      continue;
    }
    found.push_back(*of);
    out.push_back(std::move(det));
  }
  return out;
}

}  // namespace

void recall_verdict(const base::Scene& scene, const ImageMemory& memory, const RecallOptions& options,
                    const VerdictInputs& inputs, RecallResult& r) {
  execution::VerdictReport& v = r.verdict;
  v = {};
  if (!options.detector) {
    v.reason = "no detector: the stored image is the answer";
    return;
  }
  if (r.status == RecallStatus::NotAQuestion || r.descriptors.empty()) {
    v.reason = "not a question";
    return;
  }
  const std::vector<std::string> known = options.detector->targets();
  const auto top = std::max_element(r.descriptors.begin(), r.descriptors.end(),
                                    [](const auto& a, const auto& b) { return a.score < b.score; });
  v.target = top->target;
  Beliefs beliefs;
  for (const auto& d : r.descriptors) {
    if (std::find(known.begin(), known.end(), d.target) == known.end()) continue;
    beliefs.descriptors.push_back(d);
    beliefs.fields.push_back(inputs.field(base::field_descriptor(scene, d.descriptor())));
    beliefs.of.emplace_back(options.presence.prior_for(d.location, d.target), options.presence.recall);
    beliefs.total += d.score;
  }
  if (beliefs.of.empty()) {
    v.reason = "the detector cannot see '" + v.target + "': the stored image is the answer";
    return;
  }
  const auto decide = [&](execution::Verdict verdict, std::string reason, int decisive) {
    v.verdict = verdict;
    v.reason = std::move(reason);
    v.decisive = decisive;
    v.p_present = beliefs.p_present();
    v.mass_seen = beliefs.mass_seen();
  };
  if (r.status != RecallStatus::Answered) {  // nothing stored shows the location
    for (std::size_t k = 0; k < beliefs.of.size(); ++k)
      beliefs.of[k].set_field(*beliefs.fields[k], scene.voxels, scene.map.geometry());
    v.prior = beliefs.p_present();
    decide(execution::Verdict::CannotTell, r.message, -1);
    return;
  }
  // The field's observable cells, as the loop takes them: what the `observable_views` best
  // permitted viewpoints (reachable, outside inaccessible locations) show, cast as a look is.
  world::CameraParameters dense = scene.camera;
  dense.rays_h = options.presence.look_rays_h;
  dense.rays_v = options.presence.look_rays_v;
  const visibility::CameraRayGrid rays(dense);
  const visibility::RayCaster& caster = inputs.caster();
  std::vector<std::unordered_set<std::size_t>> observable(beliefs.of.size());
  int views = 0;
  for (const auto& s : inputs.all().ranked) {
    if (!(s.score > 0) || !s.reachable || (scene.world && !scene.world->semantics.accessible_at({s.x, s.y}))) continue;
    if (++views > options.presence.observable_views) break;
    const auto cells = beliefs.shown(scene, options, caster, rays, s.x, s.y, s.theta);
    for (std::size_t k = 0; k < beliefs.of.size(); ++k) observable[k].insert(cells[k].begin(), cells[k].end());
  }
  double hidden = 0;
  for (std::size_t k = 0; k < beliefs.of.size(); ++k) {
    beliefs.of[k].set_field(*beliefs.fields[k], scene.voxels, scene.map.geometry(), &observable[k]);
    hidden += beliefs.descriptors[k].score * beliefs.of[k].unobservable_mass();
  }
  v.unobservable_mass = hidden / beliefs.total;
  v.prior = v.p_present = beliefs.p_present();
  const auto images_text = [&] {
    return std::to_string(v.evidence.size()) + " stored image" + (v.evidence.size() == 1 ? "" : "s");
  };
  bool budget = false;
  for (const auto& s : r.scores.ranked) {
    if (!(s.score > 0)) break;
    const auto o = std::find_if(r.visited.begin(), r.visited.end(),
                                [&](const Observation& x) { return x.viewpoint_id == s.viewpoint_id; });
    if (o == r.visited.end()) continue;
    // The cells the image showed (a dense cast from where the robot stood), and what it rules out.
    const auto seen = beliefs.shown(scene, options, caster, rays, o->pose.x, o->pose.y, o->pose.theta);
    double gain = 0, shown = 0;
    for (std::size_t k = 0; k < beliefs.of.size(); ++k) {
      const double w = beliefs.descriptors[k].score / beliefs.total;
      gain += w * beliefs.of[k].gain(seen[k]);
      for (const std::size_t c : seen[k]) shown += w * beliefs.of[k].mass(c);
    }
    if (gain < options.presence.min_gain) continue;  // adds nothing: not looked at
    if (static_cast<int>(v.evidence.size()) >= options.presence.max_looks) {
      budget = true;
      break;
    }
    // The stored image as the camera took it: its pose from the record's robot pose and the
    // scene's camera mount.
    execution::Evidence e;
    try {
      e.image.image = memory.load_image(*o);
    } catch (const IoError&) {
      continue;  // a missing or refused image is no evidence: the next viewpoint is looked at
    } catch (const FormatError&) {
      continue;
    }
    e.image.pose = execution::camera_pose(o->pose, scene.camera.height_m, radians(scene.camera.pitch_deg));
    e.image.stamp = o->robot_stamp;
    e.viewpoint_id = o->viewpoint_id;
    e.pose = o->pose;
    e.time_s = o->time;
    e.field_mass = shown;
    std::vector<execution::Detection> raw;
    try {
      raw = options.detector->detect(e.image, nullptr);
    } catch (const std::exception& error) {
      decide(execution::Verdict::CannotTell, std::string("the detector failed: ") + error.what(), -1);
      return;
    }
    std::vector<std::size_t> found;
    e.detections = relevant(scene, options, beliefs, known, e.image, std::move(raw), v, found);
    v.evidence.push_back(std::move(e));
    const int index = static_cast<int>(v.evidence.size()) - 1;
    if (!found.empty()) {
      for (const std::size_t z : found) beliefs.of[z].observe_found();
      decide(execution::Verdict::Yes,
             v.evidence.back().detections.front().target + " detected in the location in the image of viewpoint " +
                 std::to_string(o->viewpoint_id) + " taken " + iso8601(o->time) + " (stored image " +
                 std::to_string(index + 1) + " checked)",
             index);
      return;
    }
    for (std::size_t k = 0; k < beliefs.of.size(); ++k) beliefs.of[k].observe_absent(seen[k]);
    if (const double p = beliefs.p_present(); p <= options.presence.no_threshold) {
      int decisive = 0;
      for (std::size_t i = 0; i < v.evidence.size(); ++i)
        if (v.evidence[i].field_mass > v.evidence[decisive].field_mass) decisive = static_cast<int>(i);
      decide(execution::Verdict::No,
             "not detected: P(present) = " + fixed_digits(p, 3) + " after " + images_text() + " (threshold " +
                 fixed_digits(options.presence.no_threshold, 3) + ")",
             decisive);
      return;
    }
  }
  std::string why = "P(present) = " + fixed_digits(beliefs.p_present(), 3) + " after " + images_text() + " (" +
                    fixed_digits(100 * beliefs.mass_seen(), 0) + " % of the location's field seen)";
  if (budget)
    why = "the look budget ran out (" + std::to_string(options.presence.max_looks) + " images): " + why;
  else
    why += ", and no other stored image rules out more of it";
  if (!r.would_see.empty()) {
    why += "; viewpoints";
    for (std::size_t i = 0; i < r.would_see.size(); ++i)
      why += (i ? ", " : " ") + std::to_string(r.would_see[i].viewpoint_id);
    why += " would see it";
  }
  decide(execution::Verdict::CannotTell, why, -1);
}

}  // namespace qaview::memory::detail
