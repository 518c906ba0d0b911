// The simulated detector: noise-free it reports exactly the detectable instances in view with
// their boxes and masks (on a hand-made label image and on a capture of the example building
// that shows a person); with the default noise its measured recall and false-positive rate are
// the documented 0.9 and 0.02 within a tight binomial tolerance; the same seed gives the same
// detections; invalid options name the field.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <set>

#include "example_truth.hpp"
#include "qaview/core/error.hpp"
#include "qaview/execution/detector.hpp"
#include "qaview/sim/label_detector.hpp"
#include "qaview/sim/simulation.hpp"

using namespace qaview;

namespace {

/// Labels with two people, food of exactly 40 pixels' worth, a stapler of 39, a desk (not a
/// target class) and a closed door.
struct Scene {
  sim::TruthLabels labels;
  sim::InstanceId ann = 0, bob = 0, food = 0, stapler = 0, desk = 0, door = 0;
};

Scene scene_labels() {
  sim::TruthLabelsBuilder b;
  Scene s;
  s.desk = b.add_instance("desk_1", "desk");
  s.ann = b.add_instance("Ann", "person");
  s.bob = b.add_instance("Bob", "person");
  s.food = b.add_instance("food_kitchen", "food");
  s.stapler = b.add_instance("stapler_1", "stapler");
  s.door = b.add_instance("door_1", "door");
  s.labels = b.build();
  return s;
}

constexpr int kW = 80, kH = 60;

/// An 80 × 60 label image: Ann 10 × 20 at (5, 5), Bob an L shape, food 5 × 8 = 40 px, stapler
/// 39 px (13 × 3), the desk 20 × 10, the door 6 × 30.
sim::RgbFrame scene_frame(const Scene& s) {
  sim::RgbFrame f;
  f.labels.width = kW;
  f.labels.height = kH;
  f.labels.instance.assign(kW * kH, 0);
  f.labels.class_id.assign(kW * kH, 0);
  auto fill = [&](int x0, int y0, int x1, int y1, sim::InstanceId id) {
    for (int y = y0; y < y1; ++y)
      for (int x = x0; x < x1; ++x) {
        f.labels.instance[y * kW + x] = id;
        f.labels.class_id[y * kW + x] = s.labels.instances()[id].class_id;
      }
  };
  fill(40, 30, 60, 40, s.desk);
  fill(5, 5, 15, 25, s.ann);
  fill(30, 5, 34, 20, s.bob);  // L: a column and a foot
  fill(34, 16, 38, 20, s.bob);
  fill(50, 10, 55, 18, s.food);
  fill(60, 50, 73, 53, s.stapler);
  fill(70, 5, 76, 35, s.door);
  f.camera.image = render::Image(kW, kH);
  return f;
}

/// Pixels of `id` in `frame`, as a mask.
std::vector<std::uint8_t> mask_of(const sim::RgbFrame& frame, sim::InstanceId id) {
  std::vector<std::uint8_t> m(frame.labels.instance.size(), 0);
  for (std::size_t i = 0; i < m.size(); ++i) m[i] = frame.labels.instance[i] == id;
  return m;
}

const sim::LabelDetection* find(const std::vector<sim::LabelDetection>& ds, sim::InstanceId id) {
  const auto it = std::find_if(ds.begin(), ds.end(), [&](const auto& d) { return d.instance == id; });
  return it == ds.end() ? nullptr : &*it;
}

}  // namespace

TEST_CASE("label detector: noise-free, exactly the detectable instances of at least min_pixels", "[sim]") {
  const auto s = scene_labels();
  const auto frame = scene_frame(s);
  sim::LabelDetector detector(s.labels, sim::LabelDetectorOptions::exact());
  const auto ds = detector.detect(frame);
  // Ann, Bob, the food (40 px) and the door; not the stapler (39 px) nor the desk (no target).
  REQUIRE(ds.size() == 4u);
  CHECK(ds[0].instance == s.ann);
  CHECK(ds[1].instance == s.bob);
  CHECK(ds[2].instance == s.food);
  CHECK(ds[3].instance == s.door);
  CHECK(ds[0].detection.target == "person");
  CHECK(ds[1].detection.target == "person");
  CHECK(ds[2].detection.target == "food");
  CHECK(ds[3].detection.target == "door_closed");
  CHECK(ds[0].detection.box == execution::PixelBox{5, 5, 15, 25});
  CHECK(ds[1].detection.box == execution::PixelBox{30, 5, 38, 20});
  CHECK(ds[2].detection.box == execution::PixelBox{50, 10, 55, 18});
  CHECK(ds[0].pixels == 200u);
  CHECK(ds[1].pixels == 76u);
  CHECK(ds[2].pixels == 40u);
  for (const auto& d : ds) {
    CHECK(d.detection.confidence == 1.0);
    CHECK(d.detection.mask == mask_of(frame, d.instance));
  }
  // Valid for the interface's check against the knowledge base's targets.
  std::vector<execution::Detection> plain;
  for (const auto& d : ds) plain.push_back(d.detection);
  const auto checked = execution::sanitize_detections(frame.camera, plain, detector.targets());
  CHECK(checked.kept.size() == 4u);
  CHECK(checked.dropped.total() == 0u);

  // Without masks, the same boxes; a raised min_pixels drops Bob (76) and the food.
  auto o = sim::LabelDetectorOptions::exact();
  o.masks = false;
  o.min_pixels = 77;
  const auto big = sim::LabelDetector(s.labels, o).detect(frame);
  REQUIRE(big.size() == 2u);
  CHECK(big[0].instance == s.ann);
  CHECK(big[0].detection.box == ds[0].detection.box);
  CHECK(big[0].detection.mask.empty());
  CHECK(big[1].instance == s.door);

  // A class map of its own: the desk as `desk`, nothing else.
  auto desks = sim::LabelDetectorOptions::exact();
  desks.class_targets = {{"desk", "desk"}};
  const auto only = sim::LabelDetector(s.labels, desks).detect(frame);
  REQUIRE(only.size() == 1u);
  CHECK(only[0].instance == s.desk);
  CHECK(only[0].detection.box == execution::PixelBox{40, 30, 60, 40});
}

TEST_CASE("label detector: the default noise has recall 0.9 and 0.02 false positives per image", "[sim]") {
  const auto s = scene_labels();
  const auto frame = scene_frame(s);
  sim::LabelDetectorOptions options;  // the defaults
  options.masks = false;              // (speed; masks do not touch the noise)
  options.seed = 2024;
  sim::LabelDetector detector(s.labels, options);
  REQUIRE(detector.targets().size() == 11u);
  // Recall: 50 000 images of 4 detectable instances, 200 000 Bernoulli(0.9) trials, so the
  // measured recall has σ = sqrt(0.9 · 0.1 / 200 000) = 0.00067; 4σ = 0.0027 (a recall of 0.89
  // or 0.91 fails).
  constexpr int kImages = 50000;
  std::size_t detected = 0, stapler_or_desk = 0, scene_false = 0;
  bool boxes_ok = true;
  for (int i = 0; i < kImages; ++i)
    for (const auto& d : detector.detect(frame)) {
      if (d.instance != 0) {
        ++detected;
        stapler_or_desk += d.instance == s.stapler || d.instance == s.desk;
        continue;
      }
      ++scene_false;
      const auto& b = d.detection.box;
      boxes_ok = boxes_ok && b.x0 >= 0 && b.y0 >= 0 && b.x1 <= kW && b.y1 <= kH && b.width() >= 7 && b.height() >= 7 &&
                 b.width() <= kW / 4 && b.height() <= kH / 4 && d.detection.mask.empty() && d.pixels == 0 &&
                 d.detection.confidence == 0.9;
    }
  const double recall = static_cast<double>(detected) / (4.0 * kImages);
  const double recall_tol = 4 * std::sqrt(0.9 * 0.1 / (4.0 * kImages));
  INFO("measured recall " << recall << " (tolerance " << recall_tol << ")");
  CHECK(std::abs(recall - 0.9) <= recall_tol);
  CHECK(stapler_or_desk == 0u);
  CHECK(boxes_ok);
  CHECK(scene_false > 0u);

  // False positives: 400 000 images showing nothing detectable (a blank 40 × 30 label image), so
  // every detection is false: σ of the rate = sqrt(0.02 · 0.98 / 400 000) = 0.00022, 4σ = 0.00089
  // (a rate of 0.019 or 0.021 fails).
  sim::RgbFrame blank;
  blank.labels.width = 40;
  blank.labels.height = 30;
  blank.labels.instance.assign(40 * 30, 0);
  blank.labels.class_id.assign(40 * 30, 0);
  constexpr int kBlank = 400000;
  std::size_t false_positives = 0;
  std::map<std::string, int> false_targets;
  for (int i = 0; i < kBlank; ++i)
    for (const auto& d : detector.detect(blank)) {
      ++false_positives;
      ++false_targets[d.detection.target];
      const auto& b = d.detection.box;
      boxes_ok = boxes_ok && d.instance == 0 && b.x0 >= 0 && b.y0 >= 0 && b.x1 <= 40 && b.y1 <= 30 && b.width() >= 7 &&
                 b.height() >= 7 && b.width() <= 10 && b.height() <= 7;
    }
  const double fp_rate = static_cast<double>(false_positives) / kBlank;
  const double fp_tol = 4 * std::sqrt(0.02 * 0.98 / kBlank);
  INFO("measured false positives per image " << fp_rate << " (tolerance " << fp_tol << ")");
  CHECK(std::abs(fp_rate - 0.02) <= fp_tol);
  CHECK(boxes_ok);
  // Every detectable target is drawn (8000 draws of 11: each about 727).
  CHECK(false_targets.size() == 11u);
  for (const auto& [target, count] : false_targets) {
    INFO(target);
    CHECK(std::abs(count - 8000.0 / 11) < 4 * std::sqrt(8000.0 / 11));
  }
}

TEST_CASE("label detector: the same seed gives the same detections, another seed others", "[sim]") {
  const auto s = scene_labels();
  const auto frame = scene_frame(s);
  sim::LabelDetectorOptions options;
  options.seed = 5;
  options.false_positive_rate = 0.3;  // enough false positives to compare their boxes
  sim::LabelDetector a(s.labels, options), b(s.labels, options);
  options.seed = 6;
  sim::LabelDetector c(s.labels, options);
  bool same = true, differs = false;
  for (int i = 0; i < 200; ++i) {
    const auto da = a.detect(frame), db = b.detect(frame), dc = c.detect(frame);
    same = same && da.size() == db.size();
    for (std::size_t k = 0; same && k < da.size(); ++k)
      same = da[k].instance == db[k].instance && da[k].detection == db[k].detection;
    differs = differs || da.size() != dc.size() ||
              !std::equal(da.begin(), da.end(), dc.begin(), [](const auto& x, const auto& y) {
                return x.instance == y.instance && x.detection == y.detection;
              });
  }
  CHECK(same);
  CHECK(differs);
}

TEST_CASE("label detector: invalid options name the field, a malformed label image is refused", "[sim]") {
  const auto s = scene_labels();
  auto field_of = [](auto change) {
    sim::LabelDetectorOptions o;
    change(o);
    const auto v = o.validate();
    return v ? v->field : std::string("(valid)");
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  CHECK(field_of([](auto&) {}) == "(valid)");
  CHECK_FALSE(sim::LabelDetectorOptions::exact().validate());
  CHECK(field_of([](auto& o) { o.recall = 1.5; }) == "recall");
  CHECK(field_of([&](auto& o) { o.recall = nan; }) == "recall");
  CHECK(field_of([](auto& o) { o.min_pixels = 0; }) == "min_pixels");
  CHECK(field_of([](auto& o) { o.false_positive_rate = -0.1; }) == "false_positive_rate");
  CHECK(field_of([&](auto& o) { o.false_positive_rate = nan; }) == "false_positive_rate");
  CHECK(field_of([](auto& o) { o.confidence = 2; }) == "confidence");
  CHECK(field_of([](auto& o) { o.class_targets.clear(); }) == "class_targets");
  CHECK(field_of([](auto& o) { o.class_targets["person"] = ""; }) == "class_targets");
  CHECK(field_of([](auto& o) { o.class_targets[""] = "thing"; }) == "class_targets");
  sim::LabelDetectorOptions bad;
  bad.recall = -1;
  CHECK_THROWS_WITH(sim::LabelDetector(s.labels, bad), Catch::Contains("LabelDetectorOptions::recall"));

  sim::LabelDetector detector(s.labels);
  auto frame = scene_frame(s);
  frame.labels.class_id.pop_back();
  CHECK_THROWS_AS(detector.detect(frame), InvalidArgument);
  frame = scene_frame(s);
  frame.labels.class_id[0] = 99;
  frame.labels.instance[0] = s.ann;
  CHECK_THROWS_AS(detector.detect(frame), InvalidArgument);
}

TEST_CASE("label detector: on the example building a capture showing a person gives a person detection", "[sim]") {
  const auto building = test::example_building();
  auto labelled = test::example_truth(building);
  const auto truth = std::make_shared<sim::TrueWorld>(std::move(labelled.voxels), std::move(labelled.labels));
  const auto& labels = truth->labels();
  // Poses 2 m from the first people, facing them; the one whose camera sees most of a person.
  const sim::RgbCamera camera(*truth);
  std::vector<std::pair<std::size_t, execution::Pose2D>> candidates;  // person pixels, pose
  for (std::size_t p = 0; p < std::min<std::size_t>(4, building.truth.people_present.size()); ++p) {
    const auto c = building.truth.people_present[p].center;
    for (int k = 0; k < 8; ++k) {
      const double a = k * std::numbers::pi / 4;
      const execution::Pose2D pose{c.x() + 2.0 * std::cos(a), c.y() + 2.0 * std::sin(a), a + std::numbers::pi};
      const auto frame = camera.render(pose);
      std::size_t person_pixels = 0;
      for (const auto id : frame.labels.instance) person_pixels += id != 0 && labels.class_name_of(id) == "person";
      candidates.emplace_back(person_pixels, pose);
    }
  }
  std::sort(candidates.begin(), candidates.end(), [](const auto& x, const auto& y) { return x.first > y.first; });
  REQUIRE(candidates.front().first > 2000u);
  // A robot there (the first of the best poses where it fits), capturing.
  std::unique_ptr<sim::Simulation> simulation;
  for (const auto& [pixels, pose] : candidates) {
    if (pixels < 2000u) break;
    try {
      simulation = std::make_unique<sim::Simulation>(building.map, building.semantics, truth, pose);
      break;
    } catch (const InvalidArgument&) {
    }
  }
  REQUIRE(simulation);
  auto robot = simulation->robot();
  robot.clock.sleep_until(1.0);
  const execution::CameraImage image = robot.camera.capture();
  const sim::RgbFrame& frame = *simulation->last_capture();

  sim::SimulationDetector detector(*simulation, sim::LabelDetectorOptions::exact());
  const auto ds = detector.detect_labelled(image);
  // Every person instance of >= 40 pixels in the image is detected as `person`, its box is the
  // tight box of its pixels (so it contains them all) and its mask is exactly them.
  std::size_t people = 0;
  for (const auto& [id, count] : frame.labels.counts()) {
    if (id == 0 || labels.class_name_of(id) != "person" || count < 40) continue;
    ++people;
    INFO("person " << labels.instances()[id].name << ", " << count << " pixels");
    const auto* d = find(ds, id);
    REQUIRE(d);
    CHECK(d->detection.target == "person");
    CHECK(d->pixels == count);
    const auto& b = d->detection.box;
    int x0 = std::numeric_limits<int>::max(), y0 = x0, x1 = -1, y1 = -1;
    for (int y = 0; y < frame.labels.height; ++y)
      for (int x = 0; x < frame.labels.width; ++x)
        if (frame.labels.instance[static_cast<std::size_t>(y * frame.labels.width + x)] == id) {
          CHECK(b.contains(x, y));
          x0 = std::min(x0, x), y0 = std::min(y0, y), x1 = std::max(x1, x + 1), y1 = std::max(y1, y + 1);
        }
    CHECK(b == execution::PixelBox{x0, y0, x1, y1});
    CHECK(d->detection.mask == mask_of(frame, id));
  }
  CHECK(people >= 1u);
  // Every detection is a true instance of a detectable class with >= 40 pixels.
  for (const auto& d : ds) {
    CHECK(d.instance != 0);
    CHECK(d.pixels >= 40u);
  }
  // The Detector interface returns the same detections; an image the simulation did not just
  // capture (the same pose, rendered again at another stamp) gives the same ones as well.
  const auto plain = detector.detect(image);
  REQUIRE(plain.size() == ds.size());
  for (std::size_t k = 0; k < ds.size(); ++k) CHECK(plain[k] == ds[k].detection);
  const auto again = camera.render(image.pose, 5.0);
  const auto re = detector.detect(again.camera);
  CHECK(re == plain);
  // An image of another size is not this camera's.
  execution::CameraImage small = image;
  small.image = render::Image(64, 48);
  CHECK_THROWS_AS(detector.detect(small), InvalidArgument);
}
