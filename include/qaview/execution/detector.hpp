#pragma once
/// @file
/// What a captured image shows: the Detector interface beside the robot's four (robot.hpp), the
/// Detection it returns, and sanitize_detections(), the check a consumer runs on any detector's
/// output before believing it.
///
/// A detector turns one colour image (and, when the robot has one, the depth frame taken with
/// it) into detections of the knowledge base's targets: `person`, objects such as `food` or
/// `stapler`, and states that can be seen, such as `door_closed`. On a real robot it is a neural
/// network the consumer plugs in; the simulated robot's reads the label image
/// (sim::SimulationDetector, sim/label_detector.hpp). Design: docs/design/detector.md.
///
/// Units and frames: boxes and masks are in pixels of the image they were detected in, x right
/// and y down from the top-left corner (the frame of PinholeIntrinsics); confidences are
/// probabilities in [0, 1].

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "qaview/execution/robot.hpp"

namespace qaview::execution {

/// An axis-aligned pixel box, half-open: columns x0 .. x1 − 1, rows y0 .. y1 − 1.
struct PixelBox {
  int x0 = 0;
  int y0 = 0;
  int x1 = 0;
  int y1 = 0;

  int width() const noexcept { return x1 - x0; }
  int height() const noexcept { return y1 - y0; }
  /// True when the box holds no pixel (x1 <= x0 or y1 <= y0).
  bool empty() const noexcept { return x1 <= x0 || y1 <= y0; }
  /// Pixels in the box (0 when empty).
  std::size_t area() const noexcept {
    return empty() ? 0 : static_cast<std::size_t>(width()) * static_cast<std::size_t>(height());
  }
  /// True when pixel (x, y) lies in the box.
  bool contains(int x, int y) const noexcept { return x >= x0 && x < x1 && y >= y0 && y < y1; }
  friend bool operator==(const PixelBox&, const PixelBox&) = default;
};

/// One thing a detector saw in an image.
struct Detection {
  /// The knowledge base's target symbol (world::TargetEntry::symbol, or `person`): `person`,
  /// `food`, `stapler`, `door_closed`, ...
  std::string target;
  /// Where it is: the pixels it covers lie in this box (non-empty, within the image).
  PixelBox box;
  /// Optional: the pixels it covers, row-major, top row first, non-zero = covered. Either empty
  /// (no mask: the box is all there is) or exactly width · height of the image, with every
  /// covered pixel inside `box`.
  std::vector<std::uint8_t> mask;
  /// How sure the detector is that the target is there, in [0, 1].
  double confidence = 1.0;
  friend bool operator==(const Detection&, const Detection&) = default;
};

/// Finds the knowledge base's targets in captured images (a neural network on a real robot, the
/// label image in simulation). Like the robot's interfaces, not to be called from more than one
/// thread at a time (detect() is non-const: a detector may keep state, such as a seeded noise
/// engine or a GPU context).
class Detector {
public:
  virtual ~Detector() = default;
  /// The detections in `image` (its picture, pose and stamp); `depth` is the depth frame taken
  /// with it, or nullptr when the robot has none. The output is not trusted: run it through
  /// sanitize_detections(). Throws qaview::Error when the detector cannot run.
  virtual std::vector<Detection> detect(const CameraImage& image, const DepthFrame* depth = nullptr) = 0;
  /// The target symbols it can report. A question about another target (a state such as
  /// `occupied`) keeps the paper's single-image answer (Verdict::NotChecked, the result says so).
  virtual std::vector<std::string> targets() const = 0;
};

/// How many detections sanitize_detections() dropped, by reason. A detection is counted once,
/// under the first check it fails, in this order.
struct DroppedDetections {
  std::size_t empty_box = 0;       ///< x1 <= x0 or y1 <= y0
  std::size_t outside_image = 0;   ///< not empty, but not within [0, width) × [0, height)
  std::size_t bad_confidence = 0;  ///< NaN or outside [0, 1]
  std::size_t unknown_target = 0;  ///< empty symbol, or not among the known targets
  std::size_t bad_mask = 0;        ///< neither empty nor width · height, or covering a pixel outside the box

  std::size_t total() const noexcept { return empty_box + outside_image + bad_confidence + unknown_target + bad_mask; }
  friend bool operator==(const DroppedDetections&, const DroppedDetections&) = default;
};

/// A detector's output after sanitize_detections().
struct SanitizedDetections {
  std::vector<Detection> kept;  ///< the detections that passed, in their original order
  DroppedDetections dropped;    ///< those that did not, counted by reason
};

/// Checks `detections` against `image`: drops, and counts by reason, every detection whose box
/// is empty or leaves the image, whose confidence is NaN or outside [0, 1], whose target symbol
/// is empty, or whose mask has the wrong size or covers a pixel outside its box. Never throws
/// on bad detections: a detector's faults are counted, not fatal.
SanitizedDetections sanitize_detections(const CameraImage& image, std::vector<Detection> detections);

/// The same, and also drops (as `unknown_target`) detections whose target is not one of
/// `known_targets` (e.g. the knowledge base's target symbols and `person`).
SanitizedDetections sanitize_detections(const CameraImage& image, std::vector<Detection> detections,
                                        std::span<const std::string> known_targets);

}  // namespace qaview::execution
