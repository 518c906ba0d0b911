#pragma once
// The example building's scene (its world.yaml loaded by base::load_scene), loaded once per
// test process. Link with qaview_link_example_building() in CMake.

#include "example_world.hpp"
#include "qaview/base/scene.hpp"

namespace qaview::test {

/// The scene of example_world_dir()'s world.yaml (prior M3D, built topological map).
inline const base::Scene& example_scene() {
  static const auto s = [] {
    base::SceneSources in;
    in.world = example_world_dir() / "world.yaml";
    return base::load_scene(in);
  }();
  return s;
}

}  // namespace qaview::test
