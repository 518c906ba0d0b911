#include "qaview/world/information_field.hpp"

#include <algorithm>
#include <cstdint>
#include <map>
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

FieldInputs field_inputs(const MapGeometry& grid, const Location& location, std::vector<double> target_cells) {
  if (target_cells.size() != grid.size())
    throw InvalidArgument("target_cells", "has " + std::to_string(target_cells.size()) + " values for a grid of " +
                                              std::to_string(grid.size()) + " cells");
  FieldInputs in;
  in.mask = location_mask(grid, location);
  in.target_cells = std::move(target_cells);
  // Only the voxels above l's bounding box can have P(I|x,l) = 1.
  for (const Polygon& polygon : location.area) {
    const BoundingBox b = bounding_box(polygon);
    if (b.empty()) continue;
    in.box.extend(Eigen::Vector3d(b.min.x() - grid.resolution, b.min.y() - grid.resolution, -1e9));
    in.box.extend(Eigen::Vector3d(b.max.x() + grid.resolution, b.max.y() + grid.resolution, 1e9));
  }
  return in;
}

InformationField compute_information_field(const VoxelMap& voxels, const MapGeometry& grid, const Location& location,
                                           const std::vector<double>& target_cells) {
  return compute_information_field(voxels, grid, field_inputs(grid, location, target_cells));
}

namespace {

/// The cell (row-major index) of the field's column under `centre`, or -1 when the voxel carries no
/// weight (outside the grid, the location's cells, or the target's mass).
std::int64_t field_cell(const MapGeometry& grid, const FieldInputs& in, const Eigen::Vector3d& centre) {
  const Eigen::Vector2i c = grid.world_to_cell(centre.head<2>());
  if (!grid.contains(c.x(), c.y())) return -1;
  const std::size_t index = grid.index(c.x(), c.y());
  return in.mask[index] != 0 && in.target_cells[index] > 0.0 ? static_cast<std::int64_t>(index) : -1;
}

bool by_key(const WeightedVoxel& a, const WeightedVoxel& b) noexcept {
  return key_less(a.key, b.key);
}

/// Spreads each cell's target mass over the voxels of its column (`cells[i]`: voxel i's cell) and
/// sorts the voxels by key.
void weigh_by_column(std::vector<WeightedVoxel>& voxels, const std::vector<std::int64_t>& cells,
                     const std::vector<double>& target_cells) {
  std::unordered_map<std::int64_t, std::uint32_t> column_voxels;
  for (const std::int64_t c : cells) ++column_voxels[c];
  for (std::size_t i = 0; i < voxels.size(); ++i)
    voxels[i].weight = target_cells[static_cast<std::size_t>(cells[i])] / column_voxels[cells[i]];
  std::sort(voxels.begin(), voxels.end(), by_key);
}

double total_weight(const std::vector<WeightedVoxel>& voxels) {
  double total = 0.0;
  for (const WeightedVoxel& v : voxels) total += v.weight;
  return total;
}

}  // namespace

InformationField compute_information_field(const VoxelMap& voxels, const MapGeometry& grid, const FieldInputs& in) {
  // One pass over the occupied voxels: keep those over cells of l with t's mass.
  InformationField field;
  std::vector<std::int64_t> cells;  // parallel to field.voxels
  voxels.for_each_occupied_in(in.box, [&](const octomap::OcTreeKey& key, const Eigen::Vector3d& centre) {
    const std::int64_t cell = field_cell(grid, in, centre);
    if (cell < 0) return;
    field.voxels.push_back({key, 0.0});
    cells.push_back(cell);
  });
  weigh_by_column(field.voxels, cells, in.target_cells);
  field.total_weight = total_weight(field.voxels);
  return field;
}

bool update_information_field(InformationField& field, const VoxelMap& voxels, const MapGeometry& grid,
                              const FieldInputs& in, const std::vector<octomap::OcTreeKey>& flipped) {
  const auto cell_of = [&](const octomap::OcTreeKey& key) { return field_cell(grid, in, voxels.center(key)); };
  std::vector<std::int64_t> touched;
  for (const auto& key : flipped)
    if (const std::int64_t c = cell_of(key); c >= 0) touched.push_back(c);
  if (touched.empty()) return false;
  std::sort(touched.begin(), touched.end());
  touched.erase(std::unique(touched.begin(), touched.end()), touched.end());
  const auto is_touched = [&](std::int64_t c) { return std::binary_search(touched.begin(), touched.end(), c); };
  // The touched columns' occupied voxels now, with their weights: one octree query per tile of
  // 8 x 8 cells holding touched ones (a query per column costs more than the voxels it finds).
  constexpr int kTile = 8;
  std::map<std::pair<int, int>, Box3> tiles;
  for (const std::int64_t index : touched) {
    const int cx = static_cast<int>(index % grid.width), cy = static_cast<int>(index / grid.width);
    Box3& b = tiles[{cx / kTile, cy / kTile}];
    for (int k = 0; k < 4; ++k) {
      const Eigen::Vector2d p = grid.from_grid(Eigen::Vector2d(cx + (k & 1), cy + (k >> 1)));
      b.extend(Eigen::Vector3d(p.x() - 1e-6, p.y() - 1e-6, in.box.min.z()));
      b.extend(Eigen::Vector3d(p.x() + 1e-6, p.y() + 1e-6, in.box.max.z()));
    }
  }
  std::vector<WeightedVoxel> fresh;
  std::vector<std::int64_t> fresh_cells;
  for (const auto& [tile, box] : tiles)
    voxels.for_each_occupied_in(box, [&](const octomap::OcTreeKey& key, const Eigen::Vector3d& centre) {
      const std::int64_t cell = field_cell(grid, in, centre);
      if (cell < 0 || !is_touched(cell)) return;
      fresh.push_back({key, 0.0});
      fresh_cells.push_back(cell);
    });
  weigh_by_column(fresh, fresh_cells, in.target_cells);
  // The other columns' voxels as they were, merged with the touched ones in key order. The voxels
  // of one key column (sorted by x, y, then z: consecutive) share their cell.
  std::vector<WeightedVoxel> kept;
  kept.reserve(field.voxels.size());
  bool drop = false;
  for (std::size_t i = 0; i < field.voxels.size(); ++i) {
    const octomap::OcTreeKey& k = field.voxels[i].key;
    if (i == 0 || k[0] != field.voxels[i - 1].key[0] || k[1] != field.voxels[i - 1].key[1])
      drop = is_touched(cell_of(k));
    if (!drop) kept.push_back(field.voxels[i]);
  }
  std::vector<WeightedVoxel> merged;
  merged.reserve(kept.size() + fresh.size());
  std::merge(kept.begin(), kept.end(), fresh.begin(), fresh.end(), std::back_inserter(merged), by_key);
  field.voxels = std::move(merged);
  field.total_weight = total_weight(field.voxels);
  return true;
}

}  // namespace qaview::world
