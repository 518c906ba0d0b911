// The detector interface's check of a detector's output: bad boxes, NaN or out-of-range
// confidences, unknown targets and malformed masks are dropped and counted by reason, never
// fatal; good detections are kept in order, unchanged.
#include <catch2/catch.hpp>

#include <limits>
#include <string>
#include <vector>

#include "qaview/execution/detector.hpp"

using namespace qaview;
using namespace qaview::execution;

namespace {

CameraImage image_of(int width, int height) {
  CameraImage image;
  image.image = render::Image(width, height);
  image.stamp = 2.5;
  return image;
}

Detection detection(std::string target, PixelBox box, double confidence = 0.8) {
  Detection d;
  d.target = std::move(target);
  d.box = box;
  d.confidence = confidence;
  return d;
}

/// A detector that returns what it is given (a consumer's network stand-in).
class FixedDetector final : public Detector {
public:
  explicit FixedDetector(std::vector<Detection> out) : out_(std::move(out)) {}
  std::vector<Detection> detect(const CameraImage&, const DepthFrame* depth) override {
    saw_depth = depth != nullptr;
    return out_;
  }
  std::vector<std::string> targets() const override { return {"person"}; }
  bool saw_depth = false;

private:
  std::vector<Detection> out_;
};

}  // namespace

TEST_CASE("pixel box: half-open size, emptiness and containment") {
  const PixelBox b{2, 3, 6, 5};
  CHECK(b.width() == 4);
  CHECK(b.height() == 2);
  CHECK(b.area() == 8u);
  CHECK_FALSE(b.empty());
  CHECK(b.contains(2, 3));
  CHECK(b.contains(5, 4));
  CHECK_FALSE(b.contains(6, 4));
  CHECK_FALSE(b.contains(5, 5));
  CHECK(PixelBox{3, 3, 3, 9}.empty());
  CHECK(PixelBox{5, 0, 2, 4}.area() == 0u);
}

TEST_CASE("sanitize_detections keeps good detections unchanged and in order") {
  const auto image = image_of(64, 48);
  Detection masked = detection("person", {10, 10, 12, 13}, 1.0);
  masked.mask.assign(64 * 48, 0);
  masked.mask[11 * 64 + 10] = 1;
  masked.mask[12 * 64 + 11] = 1;
  const std::vector<Detection> good{detection("food", {0, 0, 64, 48}, 0.0), masked,
                                    detection("stapler", {63, 47, 64, 48})};
  FixedDetector detector(good);
  const DepthFrame depth;
  const auto out = sanitize_detections(image, detector.detect(image, &depth));
  CHECK(detector.saw_depth);
  CHECK(out.kept == good);
  CHECK(out.dropped.total() == 0u);
}

TEST_CASE("sanitize_detections drops bad boxes, confidences, targets and masks and counts them by reason") {
  const auto image = image_of(64, 48);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  Detection wrong_size = detection("person", {0, 0, 4, 4});
  wrong_size.mask.assign(64 * 47, 1);
  Detection spills = detection("person", {0, 0, 4, 4});
  spills.mask.assign(64 * 48, 0);
  spills.mask[4] = 1;  // pixel (4, 0): just right of the box
  Detection below = detection("person", {0, 0, 4, 4});
  below.mask.assign(64 * 48, 0);
  below.mask[4 * 64 + 1] = 1;                                             // pixel (1, 4): just below the box
  const std::vector<Detection> in{detection("person", {10, 10, 10, 20}),  // empty: no columns
                                  detection("person", {10, 20, 30, 5}),   // empty: inverted rows
                                  detection("person", {-1, 0, 10, 10}),   // outside: left
                                  detection("person", {0, 0, 65, 10}),    // outside: one column too far right
                                  detection("person", {0, 40, 10, 49}),   // outside: one row too far down
                                  detection("person", {0, 0, 10, 10}, nan),
                                  detection("person", {0, 0, 10, 10}, -0.01),
                                  detection("person", {0, 0, 10, 10}, 1.0 + 1e-9),
                                  detection("person", {0, 0, 10, 10}, inf),
                                  detection("", {0, 0, 10, 10}),         // unknown: no symbol
                                  detection("unicorn", {0, 0, 10, 10}),  // unknown among the known targets
                                  wrong_size,
                                  spills,
                                  below,
                                  detection("food", {5, 5, 9, 9}, 0.5),       // the one good detection
                                  detection("person", {0, 0, 10, 10}, nan)};  // bad confidences need not be adjacent
  const std::vector<std::string> known{"food", "person", "stapler"};
  const auto out = sanitize_detections(image, in, known);
  REQUIRE(out.kept.size() == 1u);
  CHECK(out.kept[0] == in[14]);
  CHECK(out.dropped.empty_box == 2u);
  CHECK(out.dropped.outside_image == 3u);
  CHECK(out.dropped.bad_confidence == 5u);
  CHECK(out.dropped.unknown_target == 2u);
  CHECK(out.dropped.bad_mask == 3u);
  CHECK(out.dropped.total() == in.size() - 1);

  // Without known targets any non-empty symbol passes: `unicorn` is kept, the empty one is not.
  const auto any = sanitize_detections(image, in);
  CHECK(any.dropped.unknown_target == 1u);
  REQUIRE(any.kept.size() == 2u);
  CHECK(any.kept[0].target == "unicorn");

  // A bad box with a bad confidence is counted once, under its box.
  const auto both = sanitize_detections(image, {detection("unicorn", {-5, -5, 0, 0}, nan)}, known);
  CHECK(both.dropped == DroppedDetections{0, 1, 0, 0, 0});
}

TEST_CASE("sanitize_detections on an empty image drops every box") {
  const auto out = sanitize_detections(image_of(0, 0), {detection("food", {0, 0, 1, 1})});
  CHECK(out.kept.empty());
  CHECK(out.dropped.outside_image == 1u);
}
