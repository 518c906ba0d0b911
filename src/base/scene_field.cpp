#include "qaview/base/scene_field.hpp"

#include "qaview/core/error.hpp"
#include "qaview/world/rasterize.hpp"

namespace qaview::base {

namespace {

/// The target whose prior weighs `target`: a state of a place ("occupied", "empty") shows in
/// whoever is there, so a state target without a prior of its own is weighed by `person`'s.
std::string field_target(const world::World& w, const std::string& target) {
  const auto* t = w.knowledge.find_target(target);
  if (!t || t->kind != world::TargetKind::State) return target;
  for (const auto& p : w.semantics.targets)
    if (p.target == target) return target;
  return "person";
}

}  // namespace

world::Descriptor field_descriptor(const Scene& scene, const world::Descriptor& z) {
  if (!scene.world) return z;
  return {z.location, field_target(*scene.world, z.target)};
}

world::FieldInputs scene_field_inputs(const Scene& scene, const world::Descriptor& z) {
  const world::MapGeometry& grid = scene.map.geometry();
  if (scene.region && (z.location.empty() || z.location == scene.region->id)) {
    std::vector<double> cells;
    if (z.target == "any")
      cells.assign(grid.size(), 1.0 / static_cast<double>(grid.size()));
    else if (scene.world)
      cells = world::target_distribution(grid, scene.world->semantics, field_target(*scene.world, z.target));
    else
      throw InvalidArgument("target", "a target other than 'any' needs a world (its target priors)");
    return world::field_inputs(grid, *scene.region, std::move(cells));
  }
  if (!scene.world) throw InvalidArgument("location", "no location '" + z.location + "' in the scene's region");
  const world::Location* l = scene.world->semantics.find_location(z.location);
  if (!l) throw InvalidArgument("location", "no location '" + z.location + "' in the world's semantic map");
  return world::field_inputs(
      grid, *l, world::target_distribution(grid, scene.world->semantics, field_target(*scene.world, z.target)));
}

world::InformationField scene_field(const Scene& scene, const world::VoxelMap& voxels, const world::Descriptor& z) {
  return world::compute_information_field(voxels, scene.map.geometry(), scene_field_inputs(scene, z));
}

}  // namespace qaview::base
