#pragma once
// One run of the closed loop (execution::Executor::run): its state, its phases and stop rules as
// named steps in the order execute() takes them (as Ceres' minimiser reads). A stop rule that
// ends the run calls finish(), which sets the status and its reason. The phases of the loop are
// in run.cpp, those of look-until-sure (after an image, with a detector) in looking.cpp.
// Private to the execution module.

#include <atomic>
#include <functional>
#include <optional>
#include <string>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "execution/detail/look.hpp"
#include "qaview/core/stopwatch.hpp"
#include "qaview/execution/executor.hpp"
#include "qaview/execution/presence.hpp"
#include "world/detail/voxel_key.hpp"

namespace qaview::execution::detail {

class Run {
public:
  /// `clearance_m`: M2D's obstacle distance per cell (for the next look's travel estimate).
  Run(const base::Scene& scene, world::VoxelMap& m3d, const ExecutorOptions& options, const base::Query& query,
      Robot robot, const EventCallback& on_event, const std::atomic<bool>* cancel,
      const std::vector<float>* clearance_m);

  ExecutorResult execute();

private:
  // --- phases of the loop (run.cpp) -------------------------------------------------------------
  bool start();
  void wait_for_tick();
  void follow_pose();
  std::string integrate_frames();
  std::optional<std::string> follow_navigation();
  bool re_estimate(const std::string& cause, bool goal_failed);
  std::string change_goal(const visibility::ViewpointScore& best, double goal_score, bool goal_failed) const;
  void capture();
  void send_goal(const visibility::ViewpointScore& goal, const std::string& why);

  // --- look-until-sure (looking.cpp) ----------------------------------------------------------
  /// Which descriptors the detector can see; false (NotChecked) when none.
  bool start_looking();
  /// After an image: detect, update the belief, then decide (yes / no / cannot tell) or send the
  /// next look's goal.
  void look(CameraImage image);
  /// The detections of the question's targets in their locations, the others counted.
  std::vector<Detection> relevant_detections(const CameraImage& image, std::vector<Detection> raw,
                                             std::vector<std::size_t>& descriptor_of);
  /// Found: "yes" once the box is well framed (or the re-framing budget is spent), else a goal
  /// that re-frames it.
  void found(std::size_t evidence, const Detection& best);
  /// The detection at this spot is confirmed (PresenceOptions::confirmations further hits).
  bool confirmed() const { return found_evidence_ >= 0 && hits_ >= 1 + o_.presence.confirmations; }
  /// "Yes" with the first detection's image deciding (`how` says why not a later one).
  void yes_from_first(const std::string& how);
  /// The detection was not confirmed: counted, nothing ruled out, the search goes on (or ends
  /// undecided at the look budget). False when the run ended.
  bool unconfirmed(const std::string& why);
  /// The reachable, not yet looked-from viewpoint with the most mass ruled out per second.
  struct NextLook {
    visibility::ViewpointScore viewpoint;
    double gain = 0;  ///< expected field mass ruled out
    double rate = 0;  ///< gain per second of travel and look
  };
  std::optional<NextLook> next_look() const;
  /// Re-plans the next look after frames flipped occupancy or the goal failed (the looking
  /// phase's re_estimate). False when the run ended.
  bool re_plan(const std::string& cause, bool goal_failed);
  /// The next look chosen now (the beliefs refreshed), or the run ended undecided when none.
  std::optional<NextLook> plan_look();
  /// Makes `next` the goal (a step of the trace with `reason`).
  void take_look(const NextLook& next, const std::string& reason);
  /// Sends the next look's goal, or ends undecided when there is none.
  bool go_look(const std::string& why);
  /// Per tracked descriptor, the cells of its field the `observable_views` best permitted
  /// viewpoints show on the current M3D (dense casts, as a look counts them).
  std::vector<std::unordered_set<std::size_t>> observable_now() const;
  /// Once, when no viewpoint adds mass: the observable cells become
  /// what the views show now (plus what the looks saw), then "no" if P(present) is low enough,
  /// else the next look (std::nullopt when none, or the run ended).
  std::optional<NextLook> observe_again();
  /// The evidence image that saw the most field mass (the decisive image of a "no").
  int most_mass_seen() const;
  /// Per tracked descriptor, the cells an image from (x, y) at yaw theta would see (a dense cast
  /// on M3D within the target's detection range).
  std::vector<std::vector<std::size_t>> dense_view(double x, double y, double theta) const;
  /// The field mass such a view would rule out, weighted by P(z | q).
  double weighted_gain(const std::vector<std::vector<std::size_t>>& seen) const;
  /// Σ P(z | q) · f(k, belief of z) / Σ P(z | q) over the tracked descriptors (0 when none):
  /// how every per-descriptor quantity of the verdict is combined.
  double weighted(const std::function<double(std::size_t, const PresenceBelief&)>& f) const;
  /// The fraction of the field mass seen by at least one image, weighted by P(z | q).
  double mass_seen() const;
  /// P(present | the looks) over the tracked descriptors (weighted by P(z | q)).
  double p_present() const;
  /// Recomputes the beliefs' cell masses from the live fields (M3D changed).
  void refresh_beliefs();
  /// "P(present) = 0.126 after 9 images": how the reasons state where the belief stands.
  std::string p_after(double p) const;
  /// Why no viewpoint adds mass: the mass left, navigation failures, doors found closed.
  std::string undecided_reason() const;
  /// "; door_x is closed; navigation failed: ...": the doors of the semantic map the depth camera
  /// found closed and the navigation failures, or "".
  std::string blocked_by() const;
  /// The doors near the question's locations the depth camera found closed (voxels occupied now,
  /// free at the start, across at least half of the door's line between 0.3 and 1.8 m).
  std::vector<std::string> closed_doors() const;
  /// Sets the verdict of a run that ends without one (cannot tell, or not checked).
  void settle_verdict();
  void decide(Verdict verdict, std::string reason, int decisive);
  /// P(present) `p` (stated as `after`) at or below the "no" threshold: the verdict is no (with
  /// `why` when given), the run answered; true then.
  bool answer_no_if_sure(double p, const std::string& after, const std::string& why = {});

  // --- stop rules (run.cpp) -------------------------------------------------------------------
  bool cancelled();
  bool settled() const { return arrived_ && settled_ >= o_.settle_frames; }
  bool out_of_time();
  bool out_of_distance();
  void nothing_to_see();

  // --- bookkeeping ----------------------------------------------------------------------------
  bool ended() const noexcept { return ended_; }
  void finish(ExecutorStatus status, std::string message);
  /// The voxels whose occupancy now differs from the start (ExecutorResult::discovered).
  std::vector<Eigen::Vector3d> discovered() const;
  double elapsed() const { return robot_.clock.now() - t0_; }
  void emit(EventKind kind, std::string message, std::optional<visibility::ViewpointScore> v = {},
            const FrameIntegration* frame = nullptr) const;

  const base::Scene& scene_;
  world::VoxelMap& m3d_;
  const ExecutorOptions& o_;
  const base::Query& query_;
  Robot robot_;
  const EventCallback& on_event_;
  const std::atomic<bool>* cancel_;
  const std::vector<float>* clearance_m_;
  const Stopwatch wall_;
  const double t0_;
  Pose2D pose_;
  ExecutorResult r_;
  std::optional<LiveScorer> live_;
  // Voxels that flipped: occupied at the start? (Packed keys: the order `discovered` lists them in.)
  std::unordered_map<world::detail::PackedKey, bool> start_occupied_;
  visibility::ViewpointScore goal_;
  std::uint64_t goal_id_ = 0;
  bool arrived_ = false;
  int settled_ = 0;  // depth frames integrated since the goal was reached
  Pose2D progress_pose_;
  double progress_time_ = 0;
  double next_tick_ = 0;
  bool ended_ = false;
  std::vector<std::string> failures_;  // navigation failures, in order

  // Look-until-sure (with a detector that sees a target of the question).
  enum class Aim { Answer, Look, Reframe };
  Aim aim_ = Aim::Answer;
  bool looking_ = false;
  std::vector<std::optional<PresenceBelief>> beliefs_;       // per descriptor; nullopt: not detectable
  std::vector<std::unordered_set<std::size_t>> observable_;  // per descriptor: cells a permitted view sees
  std::vector<std::string> known_targets_;
  std::optional<visibility::CameraRayGrid> look_rays_;  // the dense grid a look is cast with
  std::unordered_set<int> looked_;                      // viewpoints looked from
  int reframes_ = 0;                                    // images taken again where the robot stands since the detection
  int found_evidence_ = -1;                     // the first evidence image with a detection (of the current spot)
  int hits_ = 0;                                // images with a detection at the current spot
  std::vector<std::size_t> found_descriptors_;  // the descriptors the first detection there is of
  double goal_rate_ = 0;                        // the current look goal's mass per second when it was chosen
  double last_plan_s_ = 0;                      // when the next look was last chosen
  bool verdict_decided_ = false;
  bool observed_again_ = false;                                  // observe_again() ran
  std::vector<visibility::ViewpointScore> evidence_viewpoints_;  // the goal of each evidence image
};

}  // namespace qaview::execution::detail
