#include "qaview/world/information_field.hpp"

#include <algorithm>
#include <cstdint>
#include <string>
#include <unordered_map>

#include "qaview/core/error.hpp"
#include "qaview/world/rasterize.hpp"

namespace qaview::world {

InformationField compute_information_field(const VoxelMap& voxels, const MapGeometry& grid,
                                           const SemanticMap& semantics, const Descriptor& z) {
  const Location* location = semantics.find_location(z.location);
  if (location == nullptr) throw InvalidArgument("Descriptor::location", "unknown location '" + z.location + "'");
  return compute_information_field(voxels, grid, *location, target_distribution(grid, semantics, z.target));
}

InformationField compute_information_field(const VoxelMap& voxels, const MapGeometry& grid, const Location& location,
                                           const std::vector<double>& target_cells) {
  if (target_cells.size() != grid.size())
    throw InvalidArgument("target_cells", "has " + std::to_string(target_cells.size()) + " values for a grid of " +
                                              std::to_string(grid.size()) + " cells");
  const std::vector<std::uint8_t> mask = location_mask(grid, location);

  // Only the voxels above l's bounding box can have P(I|x,l) = 1.
  Box3 box;
  for (const Polygon& polygon : location.area) {
    const BoundingBox b = bounding_box(polygon);
    if (b.empty()) continue;
    box.extend(Eigen::Vector3d(b.min.x() - grid.resolution, b.min.y() - grid.resolution, -1e9));
    box.extend(Eigen::Vector3d(b.max.x() + grid.resolution, b.max.y() + grid.resolution, 1e9));
  }

  // One pass over the occupied voxels: keep those over cells of l with t's mass, and count the
  // occupied voxels of each such column.
  InformationField field;
  std::vector<std::size_t> cell_of;  // parallel to field.voxels
  std::unordered_map<std::size_t, std::uint32_t> column_voxels;
  voxels.for_each_occupied_in(box, [&](const octomap::OcTreeKey& key, const Eigen::Vector3d& centre) {
    const Eigen::Vector2i c = grid.world_to_cell(centre.head<2>());
    if (!grid.contains(c.x(), c.y())) return;
    const std::size_t index = grid.index(c.x(), c.y());
    if (mask[index] == 0 || !(target_cells[index] > 0.0)) return;
    field.voxels.push_back({key, 0.0});
    cell_of.push_back(index);
    ++column_voxels[index];
  });
  for (std::size_t i = 0; i < field.voxels.size(); ++i) {
    const std::size_t index = cell_of[i];
    field.voxels[i].weight = target_cells[index] / column_voxels[index];
  }
  std::sort(field.voxels.begin(), field.voxels.end(),
            [](const WeightedVoxel& a, const WeightedVoxel& b) { return key_less(a.key, b.key); });
  for (const WeightedVoxel& v : field.voxels) field.total_weight += v.weight;
  return field;
}

}  // namespace qaview::world
