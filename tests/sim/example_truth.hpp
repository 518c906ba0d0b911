#pragma once
// The example building (seed 1) and its labelled ground truth, for the sim tests that use it.

#include <filesystem>

#include "building_generator.hpp"

namespace qaview::test {

/// The example building generated with the default options (seed 1).
inline examples::Building example_building() {
  const std::filesystem::path data = QAVIEW_EXAMPLE_DATA_DIR;
  const auto tables = world::read_knowledge_base_csv(data / "people.csv", data / "locations.csv", data / "targets.csv");
  return examples::generate_building(tables);
}

/// Its ground truth with labels, with the prior seed the generator tool uses for seed 1.
inline examples::LabelledTruth example_truth(const examples::Building& building) {
  world::PriorOptions prior;
  prior.seed = 1;
  return examples::build_labelled_truth(building, prior);
}

}  // namespace qaview::test
