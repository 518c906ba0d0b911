#pragma once
/// @file
/// The simulated robot's detector: it reads the label image of a simulated capture (what each
/// pixel shows, RgbFrame::labels) and reports one detection per true instance of a detectable
/// class in view, with its box and mask, through a documented, seeded noise model: each
/// instance covering at least `min_pixels` pixels is detected with probability `recall`, smaller
/// ones never, and an image gains a false detection (a random detectable target at a random box)
/// with probability `false_positive_rate`. Design, the class → target table and what cannot be
/// detected: docs/design/detector.md.
///
/// - LabelDetector works on RgbFrame (the label image in hand: tests, experiments).
/// - SimulationDetector is the execution::Detector of a Simulation: it finds the frame of a
///   CameraImage the simulation captured (or renders it again at the image's pose).

#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "qaview/core/validation.hpp"
#include "qaview/execution/detector.hpp"
#include "qaview/sim/rgb_camera.hpp"
#include "qaview/sim/simulation.hpp"
#include "qaview/sim/truth_labels.hpp"

namespace qaview::sim {

/// The truth's label classes a simulated detector sees, and the knowledge-base target each is
/// reported as: `person` → `person`; the object classes (`coffee`, `food`, `laptop`, `mail`,
/// `package`, `printer_paper`, `stapler`, `umbrella`, `whiteboard`) → the target of the same
/// symbol; `door` → `door_closed` (in qaview's truths an open door leaves no voxel, so a door
/// panel in view is a closed door).
std::map<std::string, std::string> default_class_targets();

/// Options of the simulated detector. Defaults: a good detector of the kind the paper's
/// follow-up work assumes (docs/design/detector.md); exact() is the noise-free one for tests.
struct LabelDetectorOptions {
  /// Probability that an instance covering >= min_pixels pixels is detected, in [0, 1].
  double recall = 0.9;
  /// Instances covering fewer pixels are never detected, >= 1 (the judge's decisive size).
  std::size_t min_pixels = 40;
  /// Probability that an image gains one false detection, in [0, 1].
  double false_positive_rate = 0.02;
  /// Confidence reported on every detection, true or false (the detector cannot tell which of
  /// its detections are false), in [0, 1].
  double confidence = 0.9;
  /// Whether true detections carry their pixel mask (false positives never do).
  bool masks = true;
  /// Seed of the noise engine (std::mt19937_64).
  std::uint64_t seed = 0;
  /// Label class name → target symbol reported (keys and values non-empty, not empty as a whole).
  std::map<std::string, std::string> class_targets = default_class_targets();

  /// The noise-free detector: recall 1, no false positives, confidence 1; the rest default.
  static LabelDetectorOptions exact();
  /// std::nullopt when valid, else the field at fault and why.
  Validation validate() const;
};

/// A detection with what the truth knows about it.
struct LabelDetection {
  execution::Detection detection;
  InstanceId instance = 0;  ///< the true instance detected; 0 for a false positive
  std::size_t pixels = 0;   ///< pixels of that instance in the image (0 for a false positive)
};

/// Detections from label images, with a seeded noise model. Deterministic: the same options,
/// labels and sequence of frames give the same detections. Not thread-safe (one noise engine).
class LabelDetector {
public:
  /// A detector over label images whose class ids index `labels.classes()` (the class names are
  /// copied: `labels` need not outlive it). Throws InvalidArgument naming the field of invalid
  /// options.
  explicit LabelDetector(const TruthLabels& labels, LabelDetectorOptions options = {});

  const LabelDetectorOptions& options() const noexcept { return options_; }
  /// The target symbols it can report (the values of class_targets), sorted, each once.
  const std::vector<std::string>& targets() const noexcept { return targets_; }

  /// The detections in `frame`: first the true ones in increasing instance id, then the false
  /// one, if any. Noise draws, in this order, u = (engine() >> 11) · 2⁻⁵³: one per instance of
  /// a detectable class covering >= min_pixels (detected when u < recall), then one for a false
  /// positive (when u < false_positive_rate), then its target, width, height, x0 and y0.
  /// Throws InvalidArgument when the label image does not have width · height pixels or holds a
  /// class id the labels do not know.
  std::vector<LabelDetection> detect(const RgbFrame& frame);

private:
  double uniform();

  LabelDetectorOptions options_;
  std::vector<std::string> targets_;
  std::vector<std::optional<std::size_t>> class_target_;  // class id → index into targets_
  std::mt19937_64 engine_;
};

/// The execution::Detector of a simulated robot: detect() looks up the label image of the
/// CameraImage in the simulation and runs a LabelDetector on it. The image is the simulation's
/// last capture when its stamp, pose and size match (the usual case: detect right after
/// capture()); any other image of this simulation's camera (a stored one, say) is rendered again
/// at its pose, which gives the same labels because the truth never changes. The image's pixels
/// and the depth frame are not used. The simulation must outlive the detector.
class SimulationDetector final : public execution::Detector {
public:
  /// Throws InvalidArgument naming the field of invalid options.
  explicit SimulationDetector(const Simulation& simulation, LabelDetectorOptions options = {});

  /// The detections (see LabelDetector::detect). Throws InvalidArgument `image` when the image's
  /// size is not the simulation camera's.
  std::vector<execution::Detection> detect(const execution::CameraImage& image,
                                           const execution::DepthFrame* depth = nullptr) override;
  /// The label detector's targets (LabelDetector::targets).
  std::vector<std::string> targets() const override { return detector_.targets(); }
  /// The same, with the true instance of each detection.
  std::vector<LabelDetection> detect_labelled(const execution::CameraImage& image);

  const LabelDetector& label_detector() const noexcept { return detector_; }

private:
  const Simulation* simulation_;
  LabelDetector detector_;
};

}  // namespace qaview::sim
