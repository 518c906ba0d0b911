// The judge of Experiment I on hand-made scenes: a person in full view behind an open doorway is
// a decisive "yes", behind a closed door not; an empty room seen through the doorway is a
// decisive "no" (the prior's person block shown, and the floor where the person would stand),
// behind the door not; a screen hiding half of
// the block shows half its mass and half the person's pixels; the true mass on the pixels is the
// front face's share of the person's voxels.
#include <catch2/catch.hpp>

#include <vector>

#include "qaview/core/error.hpp"
#include "qaview/experiment/judge.hpp"
#include "qaview/sim/rgb_camera.hpp"
#include "sim_scenes.hpp"

using namespace qaview;

namespace {

/// A wall at x = 3 with a 1 m doorway (y 1.5 .. 2.5), optionally a person 1.3 m behind it
/// (box x 4.4 .. 4.8, y 1.8 .. 2.2, z 0 .. 1.7), the door closed, or a screen at x = 3.5 hiding
/// y < 2.0 of the room from the camera at (0.5, 2.0) facing +x.
struct Options {
  bool person = true, closed = false, screen = false;
};

std::shared_ptr<sim::TrueWorld> scene(const Options& o) {
  test::SimScene s(8, 4);
  s.floor();
  s.wall(3.0, 0.0, 3.1, 1.5);
  s.wall(3.0, 2.5, 3.1, 4.0);
  s.wall(7.0, 0.0, 7.1, 4.0);
  if (o.person) s.add({4.4, 1.8, 0.0}, {4.8, 2.2, 1.7}, "Michael Chung", "person", false);
  if (o.closed) s.add({3.05, 1.5, 0.0}, {3.1, 2.5, 2.0}, "door_room", "door", false);
  if (o.screen) s.add({3.5, 1.0, 0.0}, {3.55, 2.0, 2.0}, "screen", "wall", false);
  return s.truth();
}

constexpr double kRes = 0.05;
const execution::Pose2D kPose{0.5, 2.0, 0.0};

/// A uniform field over the voxels of the box where the person would be (the prior's block).
world::InformationField person_block(const sim::TrueWorld& truth) {
  world::InformationField f;
  for (double x = 4.4 + kRes / 2; x < 4.8; x += kRes)
    for (double y = 1.8 + kRes / 2; y < 2.2; y += kRes)
      for (double z = kRes / 2; z < 1.7; z += kRes) {
        f.voxels.push_back({truth.voxels().octree().coordToKey(octomap::point3d(x, y, z)), 1.0});
        f.total_weight += 1.0;
      }
  return f;
}

/// A field on the floor voxels of the patch x 4.4 .. 4.8, y 1.8 .. 2.2 (where the person would
/// stand), one voxel per column: seen from the camera at a grazing angle.
world::InformationField floor_patch(const sim::TrueWorld& truth) {
  world::InformationField f;
  for (double x = 4.4 + kRes / 2; x < 4.8; x += kRes)
    for (double y = 1.8 + kRes / 2; y < 2.2; y += kRes) {
      f.voxels.push_back({truth.voxels().octree().coordToKey(octomap::point3d(x, y, -kRes / 2)), 1.0});
      f.total_weight += 1.0;
    }
  return f;
}

sim::RgbFrame shot(const sim::TrueWorld& truth) {
  return sim::RgbCamera(truth).render(kPose);
}

}  // namespace

TEST_CASE("judge: a person in full view is a decisive yes, behind a closed door not", "[experiment]") {
  const auto open = scene({}), closed = scene({.closed = true});
  const auto person = *open->labels().find_instance("Michael Chung");
  const std::vector<sim::InstanceId> targets{person};
  const auto field = person_block(*open);
  const auto seen = experiment::judge(shot(*open), true, targets, field, field, kRes);
  CHECK(seen.truth_yes);
  CHECK(seen.decisive);
  // By hand: the front face (0.4 m × 1.7 m) at 3.9 m: about fx · 0.4 / 3.9 by fy · 1.7 / 3.9 pixels.
  const auto frame = shot(*open);
  const double expected = (frame.intrinsics.fx * 0.4 / 3.9) * (frame.intrinsics.fy * 1.7 / 3.9);
  CHECK(static_cast<double>(seen.target_pixels) == Approx(expected).epsilon(0.08));
  // The field lies inside the person: only its front layer (1 of 8 along x) is on the pixels.
  CHECK(seen.true_mass_shown == Approx(1.0 / 8.0).margin(0.01));

  const auto behind = experiment::judge(shot(*closed), true, targets, field, field, kRes);
  CHECK_FALSE(behind.decisive);
  CHECK(behind.target_pixels == 0);
  CHECK(behind.true_mass_shown == 0);
  CHECK(behind.prior_mass_shown == 0);
}

TEST_CASE("judge: an empty room seen through the doorway is a decisive no, behind the door not", "[experiment]") {
  const auto empty = scene({.person = false}), closed = scene({.person = false, .closed = true});
  const auto field = person_block(*empty);
  const auto seen = experiment::judge(shot(*empty), false, {}, field, field, kRes);
  CHECK_FALSE(seen.truth_yes);
  CHECK(seen.decisive);
  CHECK(seen.prior_mass_shown == Approx(1.0));
  CHECK(seen.target_pixels == 0);
  const auto behind = experiment::judge(shot(*closed), false, {}, field, field, kRes);
  CHECK_FALSE(behind.decisive);
  CHECK(behind.prior_mass_shown == 0);
  // The cells where the person would stand, seen as floor about 18 degrees below the camera.
  const auto floor = floor_patch(*empty);
  CHECK(experiment::shown_mass_fraction(shot(*empty), floor, kRes) == Approx(1.0));
  CHECK(experiment::shown_mass_fraction(shot(*closed), floor, kRes) == 0);
  // Too far: the same image with a range below the block's distance shows nothing of it.
  experiment::JudgeOptions near;
  near.max_distance_m = 3.0;
  CHECK(experiment::shown_mass_fraction(shot(*empty), field, kRes, near) == 0);
}

TEST_CASE("judge: a screen hiding half of the block shows half its mass and half the person", "[experiment]") {
  const auto empty = scene({.person = false, .screen = true});
  const auto field = person_block(*empty);
  // The rays to the voxel centres at y < 2.0 cross x = 3.5 at y < 2.0: hidden; the others shown.
  const auto half = experiment::judge(shot(*empty), false, {}, field, field, kRes);
  CHECK(half.prior_mass_shown == Approx(0.5).margin(0.02));
  experiment::JudgeOptions strict;
  strict.min_prior_mass_fraction = 0.6;
  CHECK_FALSE(experiment::judge(shot(*empty), false, {}, field, field, kRes, strict).decisive);
  strict.min_prior_mass_fraction = 0.45;
  CHECK(experiment::judge(shot(*empty), false, {}, field, field, kRes, strict).decisive);

  const auto full = scene({}), hidden = scene({.screen = true});
  const std::vector<sim::InstanceId> targets{*full->labels().find_instance("Michael Chung")};
  const auto all = experiment::judge(shot(*full), true, targets, field, field, kRes);
  const auto part = experiment::judge(shot(*hidden), true, targets, field, field, kRes);
  CHECK(static_cast<double>(part.target_pixels) == Approx(0.5 * static_cast<double>(all.target_pixels)).epsilon(0.1));
  experiment::JudgeOptions many;
  many.min_target_pixels = all.target_pixels;
  CHECK_FALSE(experiment::judge(shot(*hidden), true, targets, field, field, kRes, many).decisive);
}

TEST_CASE("judge: invalid options and frames are refused", "[experiment]") {
  const auto empty = scene({.person = false});
  const auto field = person_block(*empty);
  auto frame = shot(*empty);
  experiment::JudgeOptions bad;
  bad.min_prior_mass_fraction = 0;
  CHECK(bad.validate()->field == "min_prior_mass_fraction");
  CHECK_THROWS_AS(experiment::judge(frame, false, {}, field, field, kRes, bad), InvalidArgument);
  bad = {};
  bad.min_target_pixels = 0;
  CHECK(bad.validate()->field == "min_target_pixels");
  CHECK_FALSE(experiment::JudgeOptions{}.validate());
  frame.depth_m.pop_back();
  CHECK_THROWS_AS(experiment::judge(frame, false, {}, field, field, kRes), InvalidArgument);
  // An empty field shows nothing.
  CHECK(experiment::pixel_mass_fraction(shot(*empty), world::InformationField{}) == 0);
}

TEST_CASE("judge: a person in the middle of the image is inside the frame, at its edge not", "[experiment]") {
  const auto open = scene({});
  const auto person = *open->labels().find_instance("Michael Chung");
  const std::vector<sim::InstanceId> targets{person};
  const auto centred = experiment::target_in_view(shot(*open), targets);
  CHECK(centred.pixels > 1000);
  CHECK(centred.inside);
  // Turned so that the person sits at the image's left border (the camera's hfov is 97 degrees:
  // about 45 degrees to the right puts them at the left edge).
  const auto edge =
      experiment::target_in_view(sim::RgbCamera(*open).render(execution::Pose2D{0.5, 2.0, -0.80}), targets);
  CHECK(edge.pixels > 0);  // (more than centred: a 97-degree pinhole stretches the image's edges)
  CHECK_FALSE(edge.inside);
  CHECK(experiment::target_in_view(shot(*open), std::vector<sim::InstanceId>{}).pixels == 0);
}

TEST_CASE("judge: shown columns add up over images as the union of what each shows", "[experiment]") {
  const auto screened = scene({.person = false, .screen = true});
  const auto field = floor_patch(*screened);
  const auto frame = shot(*screened);
  const auto columns = experiment::shown_columns(frame, field, kRes);
  CHECK(std::is_sorted(columns.begin(), columns.end()));
  CHECK(experiment::column_mass_fraction(field, columns) ==
        Approx(experiment::shown_mass_fraction(frame, field, kRes)));
  // The screen hides y < 2.0 from (0.5, 2.0); from (0.5, 1.0) looking across it is not in the way.
  const auto other =
      experiment::shown_columns(sim::RgbCamera(*screened).render(execution::Pose2D{3.3, 0.6, 0.9}), field, kRes);
  std::vector<std::uint32_t> both = columns;
  both.insert(both.end(), other.begin(), other.end());
  std::sort(both.begin(), both.end());
  both.erase(std::unique(both.begin(), both.end()), both.end());
  const double alone = experiment::column_mass_fraction(field, columns);
  const double together = experiment::column_mass_fraction(field, both);
  CHECK(alone < 0.75);
  CHECK(together > alone);
  CHECK(together <= 1.0);
}
