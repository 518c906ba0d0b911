#pragma once
/// @file
/// M2D: the 2D occupancy grid, in the ROS map_server / nav2 map_server format.
///
/// Frames and conventions (REP-103, nav_msgs/OccupancyGrid):
/// - cell (cx, cy) covers [ox + cx·res, ox + (cx+1)·res) × [oy + cy·res, oy + (cy+1)·res),
///   where (ox, oy) is `origin` — the lower-left corner of the lower-left cell;
/// - cy = 0 is the bottom row of the map, which is the LAST row of the image
///   (the image's top row is the maximum y);
/// - cells are stored row-major from cy = 0 upwards, like OccupancyGrid::data.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace qaview::world {

/// What is known about one cell, after thresholding.
enum class CellState : std::uint8_t { Free, Occupied, Unknown };

/// How pixel shades become occupancy values (nav2 map_server `mode`).
enum class MapMode : std::uint8_t { Trinary, Scale, Raw };

/// Occupancy value of an unknown cell (as in nav_msgs/OccupancyGrid).
inline constexpr std::int8_t kUnknownValue = -1;
/// Occupancy value of a free cell.
inline constexpr std::int8_t kFreeValue = 0;
/// Occupancy value of an occupied cell.
inline constexpr std::int8_t kOccupiedValue = 100;

/// Metadata of the grid: size, resolution and pose of cell (0, 0).
struct MapGeometry {
  int width = 0;                     ///< cells along x
  int height = 0;                    ///< cells along y
  double resolution = 0.05;          ///< metres per cell
  Eigen::Vector2d origin{0.0, 0.0};  ///< map-frame metres of the lower-left corner of cell (0, 0)

  /// Number of cells.
  std::size_t size() const noexcept { return static_cast<std::size_t>(width) * static_cast<std::size_t>(height); }
  /// True when the cell lies in the grid.
  bool contains(int cx, int cy) const noexcept { return cx >= 0 && cy >= 0 && cx < width && cy < height; }
  /// Row-major index of a cell, cy = 0 first. Precondition: contains(cx, cy).
  std::size_t index(int cx, int cy) const noexcept {
    return static_cast<std::size_t>(cy) * static_cast<std::size_t>(width) + static_cast<std::size_t>(cx);
  }
  /// Map-frame metres of the centre of cell (cx, cy).
  Eigen::Vector2d cell_center(int cx, int cy) const noexcept {
    return origin + resolution * Eigen::Vector2d(cx + 0.5, cy + 0.5);
  }
  /// The cell that contains map-frame point `p` (may lie outside the grid; check contains()).
  Eigen::Vector2i world_to_cell(const Eigen::Vector2d& p) const noexcept;
};

/// The parameters of a map YAML file other than the image (nav2 names).
struct MapMetadata {
  std::string image;               ///< image path as written in the YAML (relative to it)
  MapMode mode = MapMode::Trinary; ///< `mode`, default trinary
  bool negate = false;             ///< `negate`
  double occupied_thresh = 0.65;   ///< `occupied_thresh`, in [0, 1]
  double free_thresh = 0.25;       ///< `free_thresh`, in [0, 1]
  double origin_yaw = 0.0;         ///< `origin[2]`, radians; only 0 is supported
};

/// Which map_server's pixel interpretation to use where the two differ.
enum class MapServerFlavor : std::uint8_t {
  Nav2,  ///< nav2_map_server (ROS 2): the default
  Ros1,  ///< ROS 1 map_server (see the loader's documentation for the differences)
};

/// Options of load_occupancy_map().
struct MapLoadOptions {
  /// Refuse images with more cells than this before allocating (default 100 M cells).
  std::size_t max_cells = 100'000'000;
  /// Pixel interpretation (default nav2).
  MapServerFlavor flavor = MapServerFlavor::Nav2;
};

/// M2D: an occupancy grid with nav_msgs/OccupancyGrid values
/// (-1 unknown, 0 free, 100 occupied, 1..99 in `scale` mode, 0..255 raw in `raw` mode).
class OccupancyMap {
public:
  OccupancyMap() = default;
  /// A map of the given geometry with every cell set to `fill`.
  explicit OccupancyMap(MapGeometry geometry, std::int8_t fill = kUnknownValue);
  /// A map with the given values (row-major, cy = 0 first); throws InvalidArgument on a size mismatch.
  OccupancyMap(MapGeometry geometry, std::vector<std::int8_t> values);

  const MapGeometry& geometry() const noexcept { return geometry_; }
  int width() const noexcept { return geometry_.width; }
  int height() const noexcept { return geometry_.height; }
  double resolution() const noexcept { return geometry_.resolution; }

  /// Raw occupancy value of a cell (see class doc). Precondition: contains(cx, cy).
  std::int8_t value(int cx, int cy) const noexcept { return values_[geometry_.index(cx, cy)]; }
  /// Sets the raw occupancy value of a cell. Precondition: contains(cx, cy).
  void set_value(int cx, int cy, std::int8_t v) noexcept { values_[geometry_.index(cx, cy)] = v; }
  /// Classified state: Unknown for v < 0, Occupied for v >= 50 (so 100 and the upper half of
  /// `scale` values), Free otherwise. Cells outside the grid are Unknown.
  CellState state(int cx, int cy) const noexcept;
  /// All values, row-major, cy = 0 first.
  const std::vector<std::int8_t>& values() const noexcept { return values_; }

  /// Metadata read from (or to be written to) the YAML.
  const MapMetadata& metadata() const noexcept { return metadata_; }
  void set_metadata(MapMetadata m) { metadata_ = std::move(m); }

private:
  MapGeometry geometry_;
  MapMetadata metadata_;
  std::vector<std::int8_t> values_;
};

/// Loads a map_server YAML file and its image (PGM P5/P2 or PNG, 8 or 16 bit, grey, RGB or with
/// alpha), exactly as nav2 map_server interprets it:
/// - shade = mean of the colour channels (alpha excluded) / 255; occ = 1 - shade, or shade if `negate`;
/// - trinary: occ > occupied_thresh → 100, occ < free_thresh → 0, else -1;
/// - scale: as trinary at the thresholds; in between -1 if the pixel is not fully opaque
///   (alpha < 255), else round(99 · (occ - free) / (occupied - free)) clamped to 1..99;
/// - raw: the pixel value itself (0..255 stored wrapped into int8).
/// With MapServerFlavor::Ros1 the ROS 1 differences apply (documented in occupancy_map.cpp).
/// Throws FormatError naming the YAML or image file and the key or pixel row at fault, and
/// IoError for unreadable files. Nothing is returned half-loaded.
OccupancyMap load_occupancy_map(const std::filesystem::path& yaml_path, const MapLoadOptions& options = {});

/// Writes `yaml_path` and a PGM next to it (same stem, `.pgm`) in trinary mode so that
/// map_server loads it back to identical values: 0 → 254, 100 → 0, -1 → 205; other values are
/// written in `scale` mode. Both files are written atomically.
void save_occupancy_map(const OccupancyMap& map, const std::filesystem::path& yaml_path);

}  // namespace qaview::world
