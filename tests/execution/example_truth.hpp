#pragma once
// The example building's true world and the reception start, for the loop's tests on the robot
// double (fake_robot.hpp).

#include "example_scene.hpp"
#include "qaview/execution/robot.hpp"
#include "qaview/world/voxel_map.hpp"

namespace qaview::test {

/// truth.bt of example_world_dir(), loaded once.
inline const world::VoxelMap& example_truth() {
  static const auto t = world::VoxelMap::load(example_world_dir() / "truth.bt");
  return t;
}

/// The reception, in the south corridor's east end: a public start.
inline constexpr execution::Pose2D kReceptionStart{21.0, 5.5, 0.0};

}  // namespace qaview::test
