#include "qaview/execution/detector.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

namespace qaview::execution {

namespace {

/// True when every covered pixel of `mask` (width × height of the image) lies inside `box`
/// (which lies within the image).
bool mask_inside_box(const std::vector<std::uint8_t>& mask, const PixelBox& box, int width, int height) {
  const auto w = static_cast<std::size_t>(width);
  for (int y = 0; y < height; ++y) {
    const auto row = mask.begin() + static_cast<std::ptrdiff_t>(static_cast<std::size_t>(y) * w);
    if (y < box.y0 || y >= box.y1) {
      if (std::any_of(row, row + width, [](std::uint8_t m) { return m != 0; })) return false;
      continue;
    }
    if (std::any_of(row, row + box.x0, [](std::uint8_t m) { return m != 0; })) return false;
    if (std::any_of(row + box.x1, row + width, [](std::uint8_t m) { return m != 0; })) return false;
  }
  return true;
}

SanitizedDetections sanitize(const CameraImage& image, std::vector<Detection> detections,
                             std::optional<std::span<const std::string>> known) {
  const int width = image.image.width(), height = image.image.height();
  const std::size_t pixels =
      static_cast<std::size_t>(std::max(width, 0)) * static_cast<std::size_t>(std::max(height, 0));
  SanitizedDetections out;
  out.kept.reserve(detections.size());
  for (auto& d : detections) {
    const PixelBox& b = d.box;
    if (b.empty()) {
      ++out.dropped.empty_box;
    } else if (b.x0 < 0 || b.y0 < 0 || b.x1 > width || b.y1 > height) {
      ++out.dropped.outside_image;
    } else if (!(d.confidence >= 0.0 && d.confidence <= 1.0)) {  // NaN fails both
      ++out.dropped.bad_confidence;
    } else if (d.target.empty() || (known && std::find(known->begin(), known->end(), d.target) == known->end())) {
      ++out.dropped.unknown_target;
    } else if (!d.mask.empty() && (d.mask.size() != pixels || !mask_inside_box(d.mask, b, width, height))) {
      ++out.dropped.bad_mask;
    } else {
      out.kept.push_back(std::move(d));
    }
  }
  return out;
}

}  // namespace

SanitizedDetections sanitize_detections(const CameraImage& image, std::vector<Detection> detections) {
  return sanitize(image, std::move(detections), std::nullopt);
}

SanitizedDetections sanitize_detections(const CameraImage& image, std::vector<Detection> detections,
                                        std::span<const std::string> known_targets) {
  return sanitize(image, std::move(detections), known_targets);
}

}  // namespace qaview::execution
