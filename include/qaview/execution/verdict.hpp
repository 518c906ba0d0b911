#pragma once
/// @file
/// The answer of look-until-sure: yes, no or cannot tell, with P(present), the reason and the
/// evidence images. Filled by execution::Executor when the robot has a detector (robot.hpp) that
/// can see the question's target; the model: docs/design/verdict.md.

#include <string>
#include <vector>

#include "qaview/execution/detector.hpp"
#include "qaview/execution/robot.hpp"

namespace qaview::execution {

/// What the robot concluded.
enum class Verdict {
  NotChecked,  ///< no detector, or one that cannot see the target: the image alone is the answer (the paper)
  Yes,         ///< the target was detected in the location
  No,          ///< looked until P(present) <= the threshold without a detection
  CannotTell,  ///< stopped before either: no reachable viewpoint adds mass, a budget ran out, a failure
};

/// `not_checked`, `yes`, `no`, `cannot_tell`.
std::string to_string(Verdict verdict);

/// One image taken while looking, with what it showed.
struct Evidence {
  CameraImage image;
  int viewpoint_id = -1;  ///< the viewpoint it was taken from (-1: a re-framing turn off the viewpoints)
  Pose2D pose;            ///< the robot's pose then
  double time_s = 0;      ///< robot clock seconds since the start of the run
  /// The detections of the question's target in the location (sanitized, confidence >= the minimum).
  std::vector<Detection> detections;
  /// The fraction of the location's field mass on the cells this image saw (within the detection
  /// range), [0, 1]; for an image taken after a detection, the mass it saw all the same.
  double field_mass = 0;
};

/// The verdict of a run and how it was reached.
struct VerdictReport {
  Verdict verdict = Verdict::NotChecked;
  double p_present = 0;            ///< P(present | the images) at the end (the prior when nothing was looked at)
  double prior = 0;                ///< P(present) before the first look
  std::string reason;              ///< why, for people: what was found, the threshold, the closed door, the budget
  std::string target;              ///< the target looked for (the most probable descriptor's)
  std::vector<Evidence> evidence;  ///< every image taken, in order
  int decisive = -1;               ///< index into `evidence` of the image that decides (-1: none)
  double mass_seen = 0;  ///< fraction of the (observable) field mass on cells seen by at least one image, [0, 1]
  /// Fraction of the field mass on cells no permitted viewpoint sees on the starting M3D (inside
  /// walls and furniture, hidden from every place the robot may go): left out of P(present).
  double unobservable_mass = 0;
  DroppedDetections dropped;           ///< detections sanitize_detections() dropped, over every image
  std::size_t ignored_detections = 0;  ///< kept but not the target in the location (or below min_confidence)
  /// Detections the images taken again where the robot stood did not confirm
  /// (PresenceOptions::confirmations): taken for false positives, they ruled nothing out.
  std::size_t unconfirmed_detections = 0;
};

}  // namespace qaview::execution
