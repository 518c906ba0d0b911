// Look-until-sure: the phases of a run after an image when the robot has a detector that sees
// the question's target (docs/design/verdict.md).
#include <algorithm>
#include <cmath>
#include <numbers>

#include "execution/detail/run.hpp"
#include "qaview/core/angles.hpp"
#include "qaview/core/error.hpp"
#include "qaview/core/strings.hpp"
#include "qaview/world/geometry.hpp"

namespace qaview::execution::detail {

namespace {

topology::Viewpoint as_viewpoint(const visibility::ViewpointScore& s) {
  return {s.viewpoint_id, s.place_id, s.x, s.y, s.theta};
}

}  // namespace

bool Run::start_looking() {
  if (!robot_.detector) {
    r_.verdict.reason = "no detector: the image of v* is the answer";
    return false;
  }
  known_targets_ = robot_.detector->targets();
  const auto& ds = live_->descriptors();
  const auto top =
      std::max_element(ds.begin(), ds.end(), [](const auto& a, const auto& b) { return a.score < b.score; });
  r_.verdict.target = top->descriptor().target;
  beliefs_.assign(ds.size(), std::nullopt);
  bool any = false;
  for (std::size_t k = 0; k < ds.size(); ++k) {
    const world::Descriptor z = ds[k].descriptor();
    if (std::find(known_targets_.begin(), known_targets_.end(), z.target) == known_targets_.end()) continue;
    beliefs_[k].emplace(o_.presence.prior_for(z.location, z.target), o_.presence.recall);
    any = true;
  }
  if (!any) {
    r_.verdict.reason = "the detector cannot see '" + r_.verdict.target + "': the image of v* is the answer";
    return false;
  }
  world::CameraParameters dense = scene_.camera;
  dense.rays_h = o_.presence.look_rays_h;
  dense.rays_v = o_.presence.look_rays_v;
  look_rays_.emplace(dense);
  // The cells a look could show, on the starting M3D.
  observable_ = observable_now();
  refresh_beliefs();
  r_.verdict.prior = r_.verdict.p_present = p_present();
  return true;
}

std::vector<std::unordered_set<std::size_t>> Run::observable_now() const {
  std::vector<std::unordered_set<std::size_t>> observable(beliefs_.size());
  int views = 0;
  for (const auto& v : live_->scores().ranked) {
    if (!(v.score > 0) || !v.reachable) continue;
    if (++views > o_.presence.observable_views) break;
    const auto seen = dense_view(v.x, v.y, v.theta);
    for (std::size_t k = 0; k < seen.size(); ++k) observable[k].insert(seen[k].begin(), seen[k].end());
  }
  return observable;
}

std::optional<Run::NextLook> Run::observe_again() {
  observed_again_ = true;
  std::vector<std::unordered_set<std::size_t>> now = observable_now();
  bool any = false;
  for (std::size_t k = 0; k < beliefs_.size(); ++k) {
    if (!beliefs_[k]) continue;
    for (const std::size_t c : observable_[k])  // what a look has seen stays
      if (beliefs_[k]->residual(c) < 1) now[k].insert(c);
    any = any || !now[k].empty();
  }
  if (!any) return std::nullopt;
  const double before = weighted([](std::size_t, const PresenceBelief& b) { return b.unobservable_mass(); });
  observable_ = std::move(now);
  refresh_beliefs();
  const double hidden = weighted([](std::size_t, const PresenceBelief& b) { return b.unobservable_mass(); }) - before;
  const double p = p_present();
  r_.verdict.p_present = p;
  const std::string after = p_after(p);
  std::string why = fixed_digits(100 * std::max(0.0, hidden), 0) +
                    " % of the field turned out hidden from every permitted viewpoint (what the depth camera "
                    "found since the start)";
  for (const auto& d : closed_doors()) why += "; " + d + " is closed";
  emit(EventKind::Looked, why + ": " + after, goal_);
  if (answer_no_if_sure(p, after, why)) return std::nullopt;
  return next_look();
}

bool Run::answer_no_if_sure(double p, const std::string& after, const std::string& why) {
  if (p > o_.presence.no_threshold) return false;
  decide(Verdict::No,
         "not detected: " + after + " (threshold " + fixed_digits(o_.presence.no_threshold, 3) + ")" +
             (why.empty() ? "" : "; " + why),
         most_mass_seen());
  finish(ExecutorStatus::Answered, r_.verdict.reason);
  return true;
}

int Run::most_mass_seen() const {
  int decisive = 0;
  for (std::size_t i = 0; i < r_.verdict.evidence.size(); ++i)
    if (r_.verdict.evidence[i].field_mass > r_.verdict.evidence[decisive].field_mass) decisive = static_cast<int>(i);
  return decisive;
}

std::vector<std::vector<std::size_t>> Run::dense_view(double x, double y, double theta) const {
  std::vector<std::vector<std::size_t>> seen(beliefs_.size());
  for (std::size_t k = 0; k < beliefs_.size(); ++k)
    if (beliefs_[k])
      seen[k] = seen_cells_dense(*live_, *look_rays_, x, y, theta, live_->fields()[k], scene_.map.geometry(),
                                 o_.presence.detection_range_for(live_->descriptors()[k].descriptor().target));
  return seen;
}

double Run::weighted(const std::function<double(std::size_t, const PresenceBelief&)>& f) const {
  double sum = 0, total = 0;
  for (std::size_t k = 0; k < beliefs_.size(); ++k)
    if (beliefs_[k]) {
      sum += live_->descriptors()[k].score * f(k, *beliefs_[k]);
      total += live_->descriptors()[k].score;
    }
  return total > 0 ? sum / total : 0.0;
}

double Run::weighted_gain(const std::vector<std::vector<std::size_t>>& seen) const {
  return weighted([&](std::size_t k, const PresenceBelief& b) { return b.gain(seen[k]); });
}

void Run::refresh_beliefs() {
  for (std::size_t k = 0; k < beliefs_.size(); ++k)
    if (beliefs_[k]) beliefs_[k]->set_field(live_->fields()[k], m3d_, scene_.map.geometry(), &observable_[k]);
}

double Run::mass_seen() const {
  return weighted([](std::size_t, const PresenceBelief& b) { return b.mass_seen(); });
}

double Run::p_present() const {
  return weighted([](std::size_t, const PresenceBelief& b) { return b.p_present(); });
}

std::vector<Detection> Run::relevant_detections(const CameraImage& image, std::vector<Detection> raw,
                                                std::vector<std::size_t>& descriptor_of) {
  SanitizedDetections s = sanitize_detections(image, std::move(raw), known_targets_);
  DroppedDetections& d = r_.verdict.dropped;
  d.empty_box += s.dropped.empty_box;
  d.outside_image += s.dropped.outside_image;
  d.bad_confidence += s.dropped.bad_confidence;
  d.unknown_target += s.dropped.unknown_target;
  d.bad_mask += s.dropped.bad_mask;
  const PinholeIntrinsics k = intrinsics_of(image, scene_.camera);
  std::vector<Detection> out;
  for (auto& det : s.kept) {
    std::optional<std::size_t> of;
    if (det.confidence >= o_.presence.min_confidence)
      for (std::size_t z = 0; z < beliefs_.size() && !of; ++z) {
        if (!beliefs_[z]) continue;
        const world::Descriptor dz = live_->descriptors()[z].descriptor();
        const world::Location* l = scene_.find_location(dz.location);
        if (dz.target == det.target && l && detection_in_area(m3d_, l->area, image, k, det, scene_.camera.max_range_m))
          of = z;
      }
    if (!of) {
      ++r_.verdict.ignored_detections;
      continue;
    }
    descriptor_of.push_back(*of);
    out.push_back(std::move(det));
  }
  return out;
}

void Run::look(CameraImage image) {
  std::vector<Detection> raw;
  try {
    raw = robot_.detector->detect(image, nullptr);
  } catch (const std::exception& e) {
    robot_.navigator.cancel();
    finish(ExecutorStatus::DetectorFailed, std::string("the detector failed: ") + e.what());
    return;
  }
  std::vector<std::size_t> descriptor_of;
  Evidence e;
  e.detections = relevant_detections(image, std::move(raw), descriptor_of);
  e.viewpoint_id = goal_.viewpoint_id;
  e.pose = pose_;
  e.time_s = elapsed();
  // The cells this image saw: a dense cast on M3D from where the robot stands.
  const std::vector<std::vector<std::size_t>> seen = dense_view(pose_.x, pose_.y, pose_.theta);
  e.field_mass = weighted([&](std::size_t k, const PresenceBelief& b) {
    double shown = 0;
    for (const std::size_t c : seen[k]) shown += b.mass(c);
    return shown;
  });
  e.image = std::move(image);
  r_.verdict.evidence.push_back(std::move(e));
  evidence_viewpoints_.push_back(goal_);
  const std::size_t index = r_.verdict.evidence.size() - 1;
  const Evidence& ev = r_.verdict.evidence.back();
  if (!ev.detections.empty()) {
    if (found_evidence_ < 0) found_descriptors_ = descriptor_of;
    ++hits_;
    // The largest detection is the one to frame.
    const auto best = std::max_element(ev.detections.begin(), ev.detections.end(),
                                       [](const auto& a, const auto& b) { return a.box.area() < b.box.area(); });
    emit(EventKind::Looked, "found " + best->target + " (confidence " + fixed_digits(best->confidence, 2) + ")", goal_);
    found(index, *best);
    return;
  }
  if (aim_ == Aim::Reframe && reframes_ < o_.presence.max_reframes) {
    // The image taken again missed it (the detector's recall): another one from where the
    // robot stands, after settling again.
    ++reframes_;
    settled_ = 0;
    emit(EventKind::Looked, "the image taken again missed the detection: taking it once more", goal_);
    return;
  }
  if (aim_ == Aim::Reframe) {  // the spot's images are spent
    if (confirmed()) {
      yes_from_first("the last image taken again missed it");
    } else {
      unconfirmed("the images taken again did not detect it");
    }
    return;
  }
  for (std::size_t k = 0; k < beliefs_.size(); ++k)
    if (beliefs_[k]) beliefs_[k]->observe_absent(seen[k]);
  looked_.insert(goal_.viewpoint_id);
  aim_ = Aim::Look;
  const double p = p_present();
  r_.verdict.p_present = p;
  const std::string after = p_after(p);
  emit(EventKind::Looked, "nothing found: " + after, goal_);
  if (answer_no_if_sure(p, after)) return;
  if (static_cast<int>(r_.verdict.evidence.size()) >= o_.presence.max_looks) {
    robot_.navigator.cancel();
    finish(ExecutorStatus::Undecided,
           "the look budget ran out (" + std::to_string(o_.presence.max_looks) + " images): " + after);
    return;
  }
  go_look("the next look: " + after);
}

void Run::found(std::size_t evidence, const Detection& best) {
  if (found_evidence_ < 0) found_evidence_ = static_cast<int>(evidence);
  const CameraImage& image = r_.verdict.evidence[evidence].image;
  const int w = image.image.width(), h = image.image.height();
  const std::string where =
      "image " + std::to_string(evidence + 1) + " of " + std::to_string(r_.verdict.evidence.size());
  const bool framed = well_framed(best.box, w, h);
  if (confirmed() && (framed || reframes_ >= o_.presence.max_reframes)) {
    // The decisive image: the well-framed one, else the one with the largest detection.
    int decisive = static_cast<int>(evidence);
    if (!framed)
      for (std::size_t i = static_cast<std::size_t>(found_evidence_); i < r_.verdict.evidence.size(); ++i)
        for (const auto& d : r_.verdict.evidence[i].detections)
          if (well_framed(d.box, w, h)) decisive = static_cast<int>(i);
    for (const std::size_t z : found_descriptors_) beliefs_[z]->observe_found();
    decide(Verdict::Yes, best.target + " detected in the location (" + where + ")", decisive);
    finish(ExecutorStatus::Answered, r_.verdict.reason);
    return;
  }
  if (reframes_ >= o_.presence.max_reframes) {
    unconfirmed("no image left to confirm it");
    return;
  }
  ++reframes_;
  aim_ = Aim::Reframe;
  if (framed) {  // well framed, not yet confirmed: the same view once more
    settled_ = 0;
    emit(EventKind::Looked, "confirming the detection: taking the image again", goal_);
    return;
  }
  // Turn in place toward the detection's centre (x right is a clockwise turn).
  const PinholeIntrinsics k = intrinsics_of(image, scene_.camera);
  const double bearing = std::atan((0.5 * (best.box.x0 + best.box.x1) - k.cx) / k.fx);
  visibility::ViewpointScore turn = goal_;
  turn.x = pose_.x;
  turn.y = pose_.y;
  turn.theta = wrap_pi(pose_.theta - bearing);
  send_goal(turn,
            "re-framing the detection: turning " + fixed_digits(-bearing * 180 / std::numbers::pi, 1) + " degrees");
}

void Run::yes_from_first(const std::string& how) {
  for (const std::size_t z : found_descriptors_) beliefs_[z]->observe_found();
  decide(Verdict::Yes, "detected in image " + std::to_string(found_evidence_ + 1) + " (" + how + ")", found_evidence_);
  finish(ExecutorStatus::Answered, r_.verdict.reason);
}

bool Run::unconfirmed(const std::string& why) {
  ++r_.verdict.unconfirmed_detections;
  emit(EventKind::Looked,
       "the detection in image " + std::to_string(found_evidence_ + 1) + " is not confirmed (" + why +
           "): taken for a false positive, it rules nothing out",
       goal_);
  found_evidence_ = -1;
  hits_ = 0;
  reframes_ = 0;
  found_descriptors_.clear();
  looked_.insert(goal_.viewpoint_id);
  aim_ = Aim::Look;
  if (static_cast<int>(r_.verdict.evidence.size()) >= o_.presence.max_looks) {
    robot_.navigator.cancel();
    finish(ExecutorStatus::Undecided, "the look budget ran out (" + std::to_string(o_.presence.max_looks) +
                                          " images), the last detection unconfirmed");
    return false;
  }
  return go_look("the next look: the detection was not confirmed");
}

std::optional<Run::NextLook> Run::next_look() const {
  std::vector<world::InformationField> residual(beliefs_.size());
  for (std::size_t k = 0; k < beliefs_.size(); ++k)
    if (beliefs_[k]) residual[k] = beliefs_[k]->residual_field(live_->fields()[k], m3d_, scene_.map.geometry());
  const visibility::ScoreResult scores = live_->scores_of(residual);
  const auto& ds = live_->descriptors();
  std::optional<TravelDistances> travel;
  if (clearance_m_) travel.emplace(scene_.map, *clearance_m_, scene_.robot.radius_m, Eigen::Vector2d(pose_.x, pose_.y));
  // The shortlist's gains from the index (coarse), then the best few cast densely.
  std::vector<NextLook> coarse;
  std::vector<double> seconds_of;
  int considered = 0;
  for (const auto& v : scores.ranked) {
    if (!(v.score > 0) || !v.reachable || looked_.count(v.viewpoint_id)) continue;
    if (++considered > o_.presence.shortlist) break;
    const double gain = weighted([&](std::size_t k, const PresenceBelief& b) {
      return b.gain(seen_cells(*live_, as_viewpoint(v), scene_.camera.height_m, scene_.map.geometry(),
                               o_.presence.detection_range_for(ds[k].descriptor().target)));
    });
    const Eigen::Vector2d to(v.x, v.y);
    const double metres = travel ? travel->to(to) : (to - Eigen::Vector2d(pose_.x, pose_.y)).norm();
    const double seconds = metres / o_.presence.travel_speed_mps +
                           std::abs(wrap_pi(v.theta - pose_.theta)) / o_.presence.turn_rate_rps +
                           o_.presence.look_overhead_s;
    coarse.push_back(NextLook{v, gain, gain / seconds});
    seconds_of.push_back(seconds);
  }
  std::vector<std::size_t> order(coarse.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return coarse[a].rate > coarse[b].rate; });
  std::optional<NextLook> best;
  for (std::size_t n = 0; n < order.size() && n < static_cast<std::size_t>(o_.presence.dense_candidates); ++n) {
    const NextLook& c = coarse[order[n]];
    const double gain = weighted_gain(dense_view(c.viewpoint.x, c.viewpoint.y, c.viewpoint.theta));
    if (gain < o_.presence.min_gain) continue;
    const double rate = gain / seconds_of[order[n]];
    if (!best || rate > best->rate) best = NextLook{c.viewpoint, gain, rate};
  }
  return best;
}

std::optional<Run::NextLook> Run::plan_look() {
  refresh_beliefs();
  const Stopwatch lap;
  auto next = next_look();
  // Nothing left to look at: what the depth camera found may hide some of the field from every
  // view (furniture, people, a closed door).
  if (!next && !observed_again_) next = observe_again();
  r_.timing.score_s += lap.seconds();
  last_plan_s_ = elapsed();
  if (ended_) return std::nullopt;
  if (!next) {
    robot_.navigator.cancel();
    finish(ExecutorStatus::Undecided, undecided_reason());
  }
  return next;
}

void Run::take_look(const NextLook& next, const std::string& reason) {
  aim_ = Aim::Look;
  goal_rate_ = next.rate;
  r_.steps.push_back({elapsed(), pose_, next.viewpoint.viewpoint_id, next.viewpoint.score, next.viewpoint.viewpoint_id,
                      true, "look", reason});
  ++r_.goal_changes;
  send_goal(next.viewpoint, reason);
}

bool Run::go_look(const std::string& why) {
  const auto next = plan_look();
  if (!next) return false;
  take_look(*next, why + "; viewpoint " + std::to_string(next->viewpoint.viewpoint_id) + " rules out " +
                       fixed_digits(100 * next->gain, 1) + " % of the field (" + fixed_digits(100 * next->rate, 2) +
                       " %/s)");
  return true;
}

bool Run::re_plan(const std::string& cause, bool goal_failed) {
  if (aim_ == Aim::Reframe) {
    if (!goal_failed) return true;
    if (!confirmed()) return unconfirmed("the re-framing turn failed");
    yes_from_first("the re-framing turn failed");
    return false;
  }
  if (goal_failed) return go_look("the look's goal failed (" + cause + ")");
  if (elapsed() - last_plan_s_ < o_.presence.replan_period_s) return true;
  const auto next = plan_look();
  if (!next) return false;
  if (next->viewpoint.viewpoint_id == goal_.viewpoint_id) {
    goal_rate_ = next->rate;
  } else if (next->rate > goal_rate_ * (1 + o_.hysteresis)) {
    take_look(*next, cause + ": viewpoint " + std::to_string(next->viewpoint.viewpoint_id) +
                         " rules out more per second (" + fixed_digits(100 * next->rate, 2) + " %/s against " +
                         fixed_digits(100 * goal_rate_, 2) + ")");
  }
  return true;
}

std::string Run::p_after(double p) const {
  const std::size_t n = r_.verdict.evidence.size();
  return "P(present) = " + fixed_digits(p, 3) + " after " + std::to_string(n) + " image" + (n == 1 ? "" : "s");
}

std::string Run::undecided_reason() const {
  const double p = p_present();
  std::string why = p_after(p) + ", and no reachable viewpoint rules out more of the location's field";
  why += " (" + fixed_digits(100 * mass_seen(), 0) + " % of it seen)";
  return why + blocked_by();
}

std::string Run::blocked_by() const {
  std::string why;
  for (const auto& d : closed_doors()) why += "; " + d + " is closed";
  std::vector<std::string> failures = failures_;
  std::sort(failures.begin(), failures.end());
  failures.erase(std::unique(failures.begin(), failures.end()), failures.end());
  for (const auto& f : failures) why += "; navigation failed: " + f;
  return why;
}

std::vector<std::string> Run::closed_doors() const {
  // Doors of the question's locations (their middle within 0.5 m of a location's box) that the
  // depth camera found closed (voxels occupied now, free at the start).
  std::vector<world::BoundingBox> boxes;
  for (const auto& d : live_->descriptors())
    if (const world::Location* l = scene_.find_location(d.location)) boxes.push_back(world::bounding_box(l->area));
  const auto near_location = [&](const Eigen::Vector2d& p) {
    return std::any_of(boxes.begin(), boxes.end(), [&](const world::BoundingBox& b) {
      return p.x() >= b.min.x() - 0.5 && p.x() <= b.max.x() + 0.5 && p.y() >= b.min.y() - 0.5 &&
             p.y() <= b.max.y() + 0.5;
    });
  };
  // A door is closed when the voxels found occupied (free at the start) between 0.3 and 1.8 m
  // block at least half of the points along its line (every 0.1 m, 0.15 m from the ends).
  std::vector<Eigen::Vector2d> found;
  for (const auto& [packed, was_occupied] : start_occupied_) {
    if (was_occupied) continue;
    const octomap::OcTreeKey key = world::detail::unpack_key(packed);
    if (m3d_.key_state(key) != world::VoxelState::Occupied) continue;
    const Eigen::Vector3d c = m3d_.center(key);
    if (c.z() >= 0.3 && c.z() <= 1.8) found.emplace_back(c.x(), c.y());
  }
  std::vector<std::string> closed;
  if (scene_.world)
    for (const auto& s : scene_.world->semantics.structures) {
      if (s.kind != world::StructureKind::Door || !s.line || s.line->size() < 2) continue;
      const Eigen::Vector2d a = s.line->front(), b = s.line->back();
      if (!near_location(0.5 * (a + b))) continue;
      const double length = (b - a).norm();
      int points = 0, blocked = 0;
      for (double t = 0.15; t <= length - 0.15; t += 0.1) {
        const Eigen::Vector2d p = a + (b - a) * (t / length);
        ++points;
        blocked +=
            std::any_of(found.begin(), found.end(), [&](const Eigen::Vector2d& f) { return (f - p).norm() <= 0.15; });
      }
      if (points > 0 && 2 * blocked >= points) closed.push_back(s.id.empty() ? "a door" : s.id);
    }
  return closed;
}

void Run::decide(Verdict verdict, std::string reason, int decisive) {
  r_.verdict.verdict = verdict;
  r_.verdict.reason = std::move(reason);
  r_.verdict.decisive = decisive;
  r_.verdict.p_present = p_present();
  verdict_decided_ = true;
  if (decisive >= 0) {
    r_.image = r_.verdict.evidence[decisive].image;
    r_.final_viewpoint = evidence_viewpoints_[decisive];
  }
}

void Run::settle_verdict() {
  if (looking_) {
    r_.verdict.mass_seen = mass_seen();
    r_.verdict.unobservable_mass = weighted([](std::size_t, const PresenceBelief& b) { return b.unobservable_mass(); });
  }
  if (verdict_decided_) return;
  if (!looking_) {
    if (r_.status == ExecutorStatus::NotAQuestion) r_.verdict.reason = "not a question";
    return;
  }
  r_.verdict.verdict = Verdict::CannotTell;
  r_.verdict.p_present = p_present();
  r_.verdict.reason = r_.status == ExecutorStatus::Undecided ? r_.message : r_.message + blocked_by();
  if (confirmed()) {  // cancelled or out of budget while re-framing: it was seen all the same
    for (const std::size_t z : found_descriptors_) beliefs_[z]->observe_found();
    decide(Verdict::Yes, "detected in image " + std::to_string(found_evidence_ + 1) + " (" + r_.message + ")",
           found_evidence_);
    r_.status = ExecutorStatus::Answered;
  } else if (found_evidence_ >= 0) {
    r_.verdict.reason += "; the detection in image " + std::to_string(found_evidence_ + 1) + " was not confirmed";
  }
}

}  // namespace qaview::execution::detail
