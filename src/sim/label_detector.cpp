#include "qaview/sim/label_detector.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <unordered_map>
#include <utility>

#include "qaview/core/error.hpp"

namespace qaview::sim {

namespace {

/// The pixels and bounding box of one instance in a label image.
struct InstanceExtent {
  std::size_t pixels = 0;
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // half-open
  ClassId class_id = 0;
};

/// An integer uniform in [lo, hi] from u in [0, 1).
int uniform_int(double u, int lo, int hi) {
  const int span = hi - lo + 1;
  return lo + std::min(span - 1, static_cast<int>(u * span));
}

}  // namespace

std::map<std::string, std::string> default_class_targets() {
  std::map<std::string, std::string> m{{"person", "person"}, {"door", "door_closed"}};
  for (const char* object :
       {"coffee", "food", "laptop", "mail", "package", "printer_paper", "stapler", "umbrella", "whiteboard"})
    m.emplace(object, object);
  return m;
}

LabelDetectorOptions LabelDetectorOptions::exact() {
  LabelDetectorOptions o;
  o.recall = 1.0;
  o.false_positive_rate = 0.0;
  o.confidence = 1.0;
  return o;
}

Validation LabelDetectorOptions::validate() const {
  auto in_unit = [](double v) { return v >= 0.0 && v <= 1.0; };  // false for NaN
  if (!in_unit(recall)) return invalid("recall", "must be in [0, 1] (got " + std::to_string(recall) + ")");
  if (min_pixels < 1) return invalid("min_pixels", "must be >= 1");
  if (!in_unit(false_positive_rate))
    return invalid("false_positive_rate", "must be in [0, 1] (got " + std::to_string(false_positive_rate) + ")");
  if (!in_unit(confidence)) return invalid("confidence", "must be in [0, 1] (got " + std::to_string(confidence) + ")");
  if (class_targets.empty()) return invalid("class_targets", "must map at least one class to a target");
  for (const auto& [cls, target] : class_targets)
    if (cls.empty() || target.empty())
      return invalid("class_targets", "class names and target symbols must not be empty (class '" + cls + "')");
  return std::nullopt;
}

LabelDetector::LabelDetector(const TruthLabels& labels, LabelDetectorOptions options)
    : options_(std::move(options)), engine_(options_.seed) {
  throw_if_invalid(options_.validate(), "LabelDetectorOptions");
  for (const auto& [cls, target] : options_.class_targets) targets_.push_back(target);
  std::sort(targets_.begin(), targets_.end());
  targets_.erase(std::unique(targets_.begin(), targets_.end()), targets_.end());
  class_target_.resize(labels.classes().size());
  for (std::size_t c = 1; c < labels.classes().size(); ++c)  // class 0, `unlabelled`, is never a target
    if (const auto it = options_.class_targets.find(labels.classes()[c]); it != options_.class_targets.end())
      class_target_[c] =
          static_cast<std::size_t>(std::lower_bound(targets_.begin(), targets_.end(), it->second) - targets_.begin());
}

double LabelDetector::uniform() {
  return static_cast<double>(engine_() >> 11) * 0x1.0p-53;
}

std::vector<LabelDetection> LabelDetector::detect(const RgbFrame& frame) {
  const LabelImage& l = frame.labels;
  if (l.width < 0 || l.height < 0) throw InvalidArgument("frame", "label image has a negative size");
  const std::size_t n = static_cast<std::size_t>(l.width) * static_cast<std::size_t>(l.height);
  if (l.instance.size() != n || l.class_id.size() != n)
    throw InvalidArgument("frame", "label image does not have width x height pixels");

  // One pass: pixels and box of every instance of a detectable class.
  std::unordered_map<InstanceId, InstanceExtent> extents;
  for (int y = 0; y < l.height; ++y) {
    const std::size_t row = static_cast<std::size_t>(y) * static_cast<std::size_t>(l.width);
    for (int x = 0; x < l.width; ++x) {
      const InstanceId id = l.instance[row + static_cast<std::size_t>(x)];
      if (id == 0) continue;
      const ClassId c = l.class_id[row + static_cast<std::size_t>(x)];
      if (c >= class_target_.size())
        throw InvalidArgument("frame", "label image holds class id " + std::to_string(c) + ", unknown to the labels");
      if (!class_target_[c]) continue;
      auto [it, added] = extents.try_emplace(id);
      InstanceExtent& e = it->second;
      if (added) e = {0, x, y, x + 1, y + 1, c};
      ++e.pixels;
      e.x0 = std::min(e.x0, x), e.x1 = std::max(e.x1, x + 1);
      e.y0 = std::min(e.y0, y), e.y1 = std::max(e.y1, y + 1);
    }
  }
  std::vector<std::pair<InstanceId, InstanceExtent>> seen(extents.begin(), extents.end());
  std::sort(seen.begin(), seen.end(), [](const auto& a, const auto& b) { return a.first < b.first; });

  std::vector<LabelDetection> out;
  for (const auto& [id, e] : seen) {
    if (e.pixels < options_.min_pixels) continue;  // never detected: no draw
    if (!(uniform() < options_.recall)) continue;
    LabelDetection d;
    d.instance = id;
    d.pixels = e.pixels;
    d.detection.target = targets_[*class_target_[e.class_id]];
    d.detection.box = {e.x0, e.y0, e.x1, e.y1};
    d.detection.confidence = options_.confidence;
    if (options_.masks) {
      d.detection.mask.assign(n, 0);
      for (int y = e.y0; y < e.y1; ++y) {
        const std::size_t row = static_cast<std::size_t>(y) * static_cast<std::size_t>(l.width);
        for (int x = e.x0; x < e.x1; ++x)
          if (l.instance[row + static_cast<std::size_t>(x)] == id)
            d.detection.mask[row + static_cast<std::size_t>(x)] = 1;
      }
    }
    out.push_back(std::move(d));
  }

  // At most one false detection per image: a random target at a random box whose sides are at
  // least ceil(sqrt(min_pixels)) (so it is no smaller than a true detection can be) and at most
  // a quarter of the image's, clamped to the image.
  if (uniform() < options_.false_positive_rate && n > 0) {
    const auto side = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(options_.min_pixels))));
    const int w_lo = std::min(side, l.width), h_lo = std::min(side, l.height);
    const int w_hi = std::max(w_lo, l.width / 4), h_hi = std::max(h_lo, l.height / 4);
    LabelDetection d;
    d.detection.target =
        targets_[static_cast<std::size_t>(uniform_int(uniform(), 0, static_cast<int>(targets_.size()) - 1))];
    const int w = uniform_int(uniform(), w_lo, w_hi), h = uniform_int(uniform(), h_lo, h_hi);
    const int x0 = uniform_int(uniform(), 0, l.width - w), y0 = uniform_int(uniform(), 0, l.height - h);
    d.detection.box = {x0, y0, x0 + w, y0 + h};
    d.detection.confidence = options_.confidence;
    out.push_back(std::move(d));
  }
  return out;
}

SimulationDetector::SimulationDetector(const Simulation& simulation, LabelDetectorOptions options)
    : simulation_(&simulation), detector_(simulation.truth().labels(), std::move(options)) {}

std::vector<LabelDetection> SimulationDetector::detect_labelled(const execution::CameraImage& image) {
  const auto& camera = simulation_->rgb_camera().intrinsics();
  if (image.image.width() != camera.width || image.image.height() != camera.height)
    throw InvalidArgument("image", "is " + std::to_string(image.image.width()) + " x " +
                                       std::to_string(image.image.height()) + " pixels, the simulation's camera " +
                                       std::to_string(camera.width) + " x " + std::to_string(camera.height));
  const auto& last = simulation_->last_capture();
  if (last && last->camera.stamp == image.stamp && last->camera.pose.matrix() == image.pose.matrix())
    return detector_.detect(*last);
  return detector_.detect(simulation_->rgb_camera().render(image.pose, image.stamp));
}

std::vector<execution::Detection> SimulationDetector::detect(const execution::CameraImage& image,
                                                             const execution::DepthFrame* /*depth*/) {
  auto labelled = detect_labelled(image);
  std::vector<execution::Detection> out;
  out.reserve(labelled.size());
  for (auto& d : labelled) out.push_back(std::move(d.detection));
  return out;
}

}  // namespace qaview::sim
