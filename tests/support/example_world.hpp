#pragma once
// The example building written once per test process into a temporary folder (world.yaml,
// floor.*, knowledge.sqlite, truth.*), for tests that load a world from files. Link with
// qaview_link_example_building() in CMake.

#include <filesystem>

#include "building_generator.hpp"
#include "qaview/world/knowledge_base.hpp"
#include "test_support.hpp"

namespace qaview::test {

/// The knowledge tables of examples/building/data.
inline const world::KnowledgeBaseContents& example_tables() {
  static const auto t = [] {
    const std::filesystem::path d = QAVIEW_EXAMPLE_DATA_DIR;
    return world::read_knowledge_base_csv(d / "people.csv", d / "locations.csv", d / "targets.csv");
  }();
  return t;
}

/// The example building of seed 1, generated once.
inline const examples::Building& example_building() {
  static const auto b = examples::generate_building(example_tables());
  return b;
}

/// The folder the example building of seed 1 was written to (once per process; removed at exit).
inline const std::filesystem::path& example_world_dir() {
  static const TempDir dir;
  static const bool written = [] {
    examples::write_building(example_building(), dir.path());
    return true;
  }();
  (void)written;
  return dir.path();
}

}  // namespace qaview::test
