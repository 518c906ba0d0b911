// The depth camera: a wall, a closed (and an open) door and a window in front of it give the
// depths worked out by hand, pixel by pixel (the middle of each ray's chord through the first
// voxel it enters); the noise has the documented spread and is
// determined by its seed; frames back-project onto the surfaces; and on the example building's
// truth the Embree caster gives the same depths as OctoMap's castRay, and the labels of the same
// cast are those the colour camera sees.
#include <catch2/catch.hpp>

#include <cmath>
#include <functional>
#include <numbers>
#include <optional>

#include "example_truth.hpp"
#include "qaview/core/error.hpp"
#include "qaview/sim/depth_camera.hpp"
#include "qaview/sim/rgb_camera.hpp"
#include "sim_scenes.hpp"

using namespace qaview;
using Eigen::Vector3d;

namespace {

/// The optical-axis depth a pixel should see, or 0 for no return; nullopt to skip (a grazing or
/// edge ray whose answer depends on the last bit).
using Expected = std::function<std::optional<double>(double y_at, double z_at, double a, double b)>;

/// Checks every pixel of a noise-free image from (0.5, 2.0) facing +x against `expected`, where
/// the pixel's ray is (1, -a, -b) in the map frame (a = (u - cx)/fx, b = (v - cy)/fy); y_at(d)
/// and z_at(d) give its position at depth d (metres ahead of the camera). Returns pixels checked.
int check_pixels(const sim::DepthImage& img, const sim::DepthCameraOptions& o,
                 const std::function<std::optional<double>(double a, double b)>& expected) {
  const auto& k = img.intrinsics;
  int checked = 0;
  for (int v = 0; v < k.height; ++v)
    for (int u = 0; u < k.width; ++u) {
      const double a = (u - k.cx) / k.fx, b = (v - k.cy) / k.fy;
      auto e = expected(a, b);
      if (!e) continue;
      // The range rule: a return needs depth >= min and ray length <= max.
      if (*e > 0 && (*e < o.min_range_m || *e * std::sqrt(1 + a * a + b * b) > o.max_range_m)) {
        if (std::abs(*e * std::sqrt(1 + a * a + b * b) - o.max_range_m) < 1e-3) continue;
        e = 0.0;
      }
      INFO("pixel (" << u << ", " << v << ")");
      CHECK(img.depth_m[static_cast<std::size_t>(v * k.width + u)] == Approx(*e).margin(1e-5));
      ++checked;
    }
  return checked;
}

/// The depth of the middle of the chord through the 0.05 m voxel that pixel ray (1, -a, -b) from
/// the camera at (0.5, 2.0, 1.25) enters at depth `entry` (the camera measures a voxel's
/// surface inside it).
double mid_chord(double entry, double a, double b) {
  const Vector3d o(0.5, 2.0, 1.25), d(1.0, -a, -b);
  const double res = test::SimScene::kRes;
  const Vector3d inside = o + (entry + 1e-7) * d;
  double exit = 1e9;
  for (int k = 0; k < 3; ++k) {
    if (std::abs(d[k]) < 1e-15) continue;
    const double cell = std::floor(inside[k] / res);
    exit = std::min(exit, ((d[k] > 0 ? cell + 1 : cell) * res - o[k]) / d[k]);
  }
  return 0.5 * (entry + exit);
}

bool near(double v, double edge) {
  return std::abs(v - edge) < 0.01;
}

const execution::Pose2D kPose{0.5, 2.0, 0.0};  // camera at x = 0.5, 1.25 m up, facing +x

}  // namespace

TEST_CASE("depth camera: a wall 2.5 m ahead is 2.5 m deep where the rays meet it", "[sim]") {
  test::SimScene s(6, 4);
  s.wall(3.0, 0.0, 3.1, 4.0);
  const auto truth = s.truth();
  const sim::DepthCamera cam(*truth);
  const auto img = cam.render(kPose, 1.5, std::nullopt);
  CHECK(img.stamp == 1.5);
  CHECK(img.pose.translation().isApprox(Vector3d(0.5, 2.0, 1.25)));
  const int n = check_pixels(img, cam.options(), [](double a, double b) -> std::optional<double> {
    const double z = 1.25 - 2.5 * b;  // height where the ray reaches the wall's face
    if (std::abs(z - 2.0) < 1e-6) return std::nullopt;
    return z < 2.0 ? mid_chord(2.5, a, b) : 0.0;  // over the 2 m wall: nothing behind it
  });
  CHECK(n == 160 * 120);
  CHECK(img.returns() > 150u * 100u);
  CHECK(img.returns() < 160u * 120u);  // the top rows see over the wall

  // The point cloud: one point per return, inside the wall's first voxel layer.
  const auto frame = cam.to_frame(img);
  CHECK(frame.points.size() == img.returns());
  CHECK(frame.origin.isApprox(Vector3d(0.5, 2.0, 1.25)));
  for (const auto& p : frame.points) {
    CHECK(p.x() > 3.0f);
    CHECK(p.x() < 3.05f);
  }
  const auto mm = img.millimetres();
  const float deepest = *std::max_element(img.depth_m.begin(), img.depth_m.end());
  CHECK(deepest <= 2.55f);
  CHECK(*std::max_element(mm.begin(), mm.end()) == std::lround(1000.0 * deepest));
}

TEST_CASE("depth camera: a closed door is seen at its panel, an open one shows the room behind", "[sim]") {
  for (const bool closed : {true, false}) {
    INFO((closed ? "closed" : "open"));
    test::SimScene s(6, 4);
    s.wall(3.0, 0.0, 3.1, 1.55);
    s.wall(3.0, 2.45, 3.1, 4.0);
    s.wall(4.0, 0.0, 4.1, 4.0);  // the room's back wall
    if (closed) s.add({3.05, 1.55, 0.0}, {3.1, 2.45, 2.0}, "door_room", "door", /*in_map=*/false);
    const auto truth = s.truth();
    const sim::DepthCamera cam(*truth);
    const auto img = cam.render(kPose, 0, std::nullopt);
    int through = 0;
    const int n = check_pixels(img, cam.options(), [&](double a, double b) -> std::optional<double> {
      auto y = [&](double d) { return 2.0 - d * a; };
      auto z = [&](double d) { return 1.25 - d * b; };
      for (const double d : {2.5, 2.55, 2.6, 3.5})
        if (near(y(d), 1.55) || near(y(d), 2.45) || near(z(d), 2.0) || near(z(d), 0.0)) return std::nullopt;
      const bool in_opening = y(2.5) > 1.55 && y(2.5) < 2.45;
      if (!in_opening) return z(2.5) < 2.0 ? mid_chord(2.5, a, b) : 0.0;
      if (y(2.6) <= 1.55 || y(2.6) >= 2.45) return std::nullopt;  // meets the jamb's side
      ++through;
      if (closed) return z(2.55) < 2.0 ? mid_chord(2.55, a, b) : 0.0;    // the panel, set back 5 cm in the wall
      return z(3.5) < 2.0 && z(3.5) > 0.0 ? mid_chord(3.5, a, b) : 0.0;  // the back wall (no floor in this scene)
    });
    CHECK(n > 15000);
    CHECK(through > 1500);  // the opening covers a good part of the image
  }
}

TEST_CASE("depth camera: through a window the room behind, below the sill the wall", "[sim]") {
  test::SimScene s(6, 4);
  s.wall(3.0, 0.0, 3.1, 1.0);
  s.wall(3.0, 3.0, 3.1, 4.0);
  s.add({3.0, 1.0, 0.0}, {3.1, 3.0, 0.85}, "window_1", "window_frame");  // the wall under the window
  s.wall(4.0, 0.0, 4.1, 4.0);
  const auto truth = s.truth();
  const sim::DepthCamera cam(*truth);
  const auto img = cam.render(kPose, 0, std::nullopt);
  int sill = 0, through = 0;
  const int n = check_pixels(img, cam.options(), [&](double a, double b) -> std::optional<double> {
    auto y = [&](double d) { return 2.0 - d * a; };
    auto z = [&](double d) { return 1.25 - d * b; };
    for (const double d : {2.5, 2.6, 3.5})
      if (near(y(d), 1.0) || near(y(d), 3.0) || near(z(d), 2.0) || near(z(d), 0.85)) return std::nullopt;
    if (!(y(2.5) > 1.0 && y(2.5) < 3.0)) return z(2.5) < 2.0 ? mid_chord(2.5, a, b) : 0.0;
    if (y(2.6) <= 1.0 || y(2.6) >= 3.0) return std::nullopt;
    // The sill box [3.0, 3.1] × [0, 0.85]: entered at its face, or at its top for rays going down.
    const double entry = b > 0 ? std::max(2.5, (1.25 - 0.85) / b) : 2.5;
    if (z(2.5) < 0.85 || (b > 0 && entry <= 2.6)) {
      ++sill;
      return mid_chord(entry, a, b);
    }
    ++through;
    return z(3.5) < 2.0 && z(3.5) >= 0 ? mid_chord(3.5, a, b) : 0.0;
  });
  CHECK(n > 15000);
  CHECK(sill > 1000);
  CHECK(through > 3000);
}

TEST_CASE("depth camera: noise grows with the square of the depth and is fixed by its seed", "[sim]") {
  test::SimScene s(6, 4);
  s.wall(3.0, 0.0, 3.1, 4.0);
  const auto truth = s.truth();
  const sim::DepthCamera cam(*truth);
  const auto a = cam.render(kPose, 0, 7u), b = cam.render(kPose, 0, 7u), c = cam.render(kPose, 0, 8u);
  CHECK(a.depth_m == b.depth_m);
  CHECK(a.depth_m != c.depth_m);
  const auto exact = cam.render(kPose, 0, std::nullopt);
  double sum = 0, sum2 = 0;
  int n = 0;
  for (std::size_t i = 0; i < a.depth_m.size(); ++i) {
    const double d = a.depth_m[i], e = exact.depth_m[i];
    if (!(d > 0) || !(e > 0)) continue;
    sum += d - e;
    sum2 += (d - e) * (d - e);
    ++n;
  }
  REQUIRE(n > 15000);
  const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
  const double sigma = cam.options().noise_sigma_per_m2 * 2.525 * 2.525;  // 9.1 mm at 2.525 m (mid-voxel)
  CHECK(std::abs(mean) < 4 * sigma / std::sqrt(n));
  CHECK(sd == Approx(sigma).epsilon(0.05));
  sim::DepthCameraOptions bad;
  bad.max_range_m = 0.2;
  CHECK_THROWS_AS(sim::DepthCamera(*truth, bad), InvalidArgument);
  CHECK(bad.validate()->field == "max_range_m");
}

TEST_CASE("depth camera: on the example building Embree and OctoMap castRay give the same depths", "[sim]") {
  auto truth = test::example_truth(test::example_building());
  world::VoxelMap copy = world::VoxelMap::parse([&] {
    std::ostringstream s;
    truth.voxels.octree().writeBinaryConst(s);
    return s.str();
  }());
  const sim::TrueWorld embree(std::move(truth.voxels), truth.labels, visibility::RayCasterBackend::Embree);
  const sim::TrueWorld castray(std::move(copy), truth.labels, visibility::RayCasterBackend::Octomap);
  CHECK(embree.caster().name() == "embree");
  CHECK(castray.caster().name() == "octomap");
  const sim::DepthCamera a(embree), b(castray);
  sim::RgbCameraOptions same;
  same.width = a.options().width;
  same.height = a.options().height;
  same.hfov_deg = a.options().hfov_deg;
  same.vfov_deg = a.options().vfov_deg;
  same.height_m = a.options().height_m;
  same.pitch_deg = a.options().pitch_deg;
  const sim::RgbCamera rgb_like_depth(embree, same);
  std::size_t returns = 0, pixels = 0;
  for (const execution::Pose2D& pose :
       {execution::Pose2D{10.0, 5.5, 0.0}, execution::Pose2D{2.0, 5.5, std::numbers::pi / 2},
        execution::Pose2D{2.2, 5.5, -std::numbers::pi / 2}, execution::Pose2D{19.1, 12.0, std::numbers::pi},
        execution::Pose2D{23.0, 5.5, -2.0}}) {
    const auto da = a.render(pose, 0, std::nullopt), db = b.render(pose, 0, std::nullopt);
    REQUIRE(da.depth_m.size() == db.depth_m.size());
    int differ = 0;
    for (std::size_t i = 0; i < da.depth_m.size(); ++i) differ += std::abs(da.depth_m[i] - db.depth_m[i]) > 1e-4f;
    INFO("pose (" << pose.x << ", " << pose.y << ", " << pose.theta << ")");
    CHECK(differ == 0);
    returns += da.returns();
    pixels += da.depth_m.size();
    // The labels of the same cast: the depths unchanged, and per return the instance the colour
    // camera with the depth camera's intrinsics and mount sees there (0 without a return).
    sim::LabelImage labels;
    const auto dl = a.render(pose, 0, 7, &labels);
    CHECK(dl.depth_m == a.render(pose, 0, 7).depth_m);
    REQUIRE(labels.instance.size() == dl.depth_m.size());
    CHECK(labels.width == dl.intrinsics.width);
    const sim::RgbFrame rgb = rgb_like_depth.render(pose);
    std::size_t labelled = 0, wrong = 0;
    for (std::size_t i = 0; i < dl.depth_m.size(); ++i) {
      const sim::InstanceId want = dl.depth_m[i] > 0 ? rgb.labels.instance[i] : 0;
      wrong += labels.instance[i] != want || labels.class_id[i] != embree.labels().instances()[want].class_id;
      labelled += labels.instance[i] != 0;
    }
    CHECK(wrong == 0);
    CHECK(labelled > 0);
  }
  CHECK(returns > pixels / 2);  // the poses look at walls, doors and rooms, not into the void
}
