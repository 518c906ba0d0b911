#pragma once
// Private to the example building: the ground-truth draw that generate_building() calls
// (ground_truth.cpp), so that the layout and the truth live in separate files.

#include <map>
#include <string>

#include <Eigen/Core>

#include "building_generator.hpp"

namespace qaview::examples::detail {

/// Draws the ground truth of `b` (doors, people, objects, blinds, a doorway visitor) from
/// options.seed; `seats` maps each location to where a person sits in it.
void draw_ground_truth(Building& b, const std::map<std::string, Eigen::Vector2d>& seats,
                       const BuildingOptions& options);

}  // namespace qaview::examples::detail
