#pragma once
// The example building's scene (its world.yaml loaded by pipeline::load_scene), loaded once per
// test process. Link with qaview_link_example_building() in CMake.

#include "example_world.hpp"
#include "qaview/pipeline/scene.hpp"

namespace qaview::test {

/// The scene of example_world_dir()'s world.yaml (prior M3D, built topological map).
inline const pipeline::Scene& example_scene() {
  static const auto s = [] {
    pipeline::SceneSources in;
    in.world = example_world_dir() / "world.yaml";
    return pipeline::load_scene(in);
  }();
  return s;
}

}  // namespace qaview::test
