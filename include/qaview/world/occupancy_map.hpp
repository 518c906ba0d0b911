#pragma once
/// @file
/// M2D: the 2D occupancy grid, in the ROS map_server / nav2 map_server format.
///
/// Frames and conventions (REP-103, nav_msgs/OccupancyGrid):
/// - the grid's frame has its origin at `origin` (the lower-left corner of cell (0, 0)) and is
///   rotated by `yaw` (map_server's origin[2], radians, counter-clockwise) in the map frame;
///   cell (cx, cy) covers [cx·res, (cx+1)·res) × [cy·res, (cy+1)·res) of it. With yaw = 0 the
///   cell is [ox + cx·res, ox + (cx+1)·res) × [oy + cy·res, oy + (cy+1)·res) of the map frame;
/// - cy = 0 is the bottom row of the map, which is the LAST row of the image
///   (the image's top row is the maximum cy);
/// - cells are stored row-major from cy = 0 upwards, like OccupancyGrid::data.
/// Every conversion between cells and map-frame metres goes through MapGeometry.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "qaview/core/validation.hpp"
#include "qaview/world/geometry.hpp"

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

/// Metadata of the grid: size, resolution and pose of cell (0, 0), and the one place that
/// converts between cells and map-frame metres.
struct MapGeometry {
  int width = 0;                     ///< cells along x
  int height = 0;                    ///< cells along y
  double resolution = 0.05;          ///< metres per cell
  Eigen::Vector2d origin{0.0, 0.0};  ///< map-frame metres of the lower-left corner of cell (0, 0)
  /// Rotation of the grid about `origin`, radians counter-clockwise (map_server's origin[2]);
  /// finite. 0: the grid's rows run along the map frame's x axis.
  double yaw = 0.0;

  /// Number of cells.
  std::size_t size() const noexcept { return static_cast<std::size_t>(width) * static_cast<std::size_t>(height); }
  /// True when the cell lies in the grid.
  bool contains(int cx, int cy) const noexcept { return cx >= 0 && cy >= 0 && cx < width && cy < height; }
  /// Row-major index of a cell, cy = 0 first. Precondition: contains(cx, cy).
  std::size_t index(int cx, int cy) const noexcept {
    return static_cast<std::size_t>(cy) * static_cast<std::size_t>(width) + static_cast<std::size_t>(cx);
  }
  /// True when the grid is rotated in the map frame (yaw != 0).
  bool rotated() const noexcept { return yaw != 0.0; }

  /// A map-frame point in the grid's axis-aligned frame: the map frame turned by −yaw about
  /// `origin` (metres; the identity, bit for bit, when yaw = 0). Cell (cx, cy) covers
  /// origin + res·[cx, cx+1) × res·[cy, cy+1) of that frame.
  Eigen::Vector2d to_aligned(const Eigen::Vector2d& p) const noexcept;
  /// to_aligned() of every point of a ring or polyline.
  std::vector<Eigen::Vector2d> to_aligned(const std::vector<Eigen::Vector2d>& points) const;
  /// to_aligned() of a polygon's rings.
  Polygon to_aligned(const Polygon& polygon) const;
  /// Inverse of to_aligned(): a point of the grid's axis-aligned frame in the map frame.
  Eigen::Vector2d from_aligned(const Eigen::Vector2d& q) const noexcept;
  /// The same grid with yaw 0: the frame of to_aligned(), for axis-aligned scans.
  MapGeometry aligned() const noexcept {
    MapGeometry g = *this;
    g.yaw = 0.0;
    return g;
  }
  /// Continuous cell coordinates (u, v) of map-frame point `p`: cell (cx, cy) is
  /// [cx, cx+1) × [cy, cy+1); with yaw = 0, ((x − ox) / res, (y − oy) / res).
  Eigen::Vector2d to_grid(const Eigen::Vector2d& p) const noexcept { return (to_aligned(p) - origin) / resolution; }
  /// Map-frame metres of continuous cell coordinates (inverse of to_grid()).
  Eigen::Vector2d from_grid(const Eigen::Vector2d& uv) const noexcept { return from_aligned(origin + resolution * uv); }
  /// Map-frame metres of the centre of cell (cx, cy).
  Eigen::Vector2d cell_center(int cx, int cy) const noexcept { return from_grid(Eigen::Vector2d(cx + 0.5, cy + 0.5)); }
  /// The cell that contains map-frame point `p` (metres): floor(to_grid(p)). The result may lie
  /// outside the grid (check contains()); coordinates beyond the int range (and NaN) saturate to
  /// INT_MIN / INT_MAX, which are never inside.
  Eigen::Vector2i world_to_cell(const Eigen::Vector2d& p) const noexcept;
  /// A map-frame heading (radians) in the grid's frame (theta − yaw), e.g. for pictures.
  double to_grid_angle(double theta) const noexcept { return theta - yaw; }
  /// A heading in the grid's frame as a map-frame heading (a + yaw).
  double from_grid_angle(double a) const noexcept { return a + yaw; }
  /// The map-frame corners of the grid: cell (0, 0)'s lower-left corner first, counter-clockwise.
  Ring corners() const;
  /// The axis-aligned map-frame box around the grid (its four corners).
  BoundingBox bounds() const;
};

/// The parameters of a map YAML file other than the image (nav2 names).
struct MapMetadata {
  std::string image;                ///< image path as written in the YAML (relative to it)
  MapMode mode = MapMode::Trinary;  ///< `mode`, default trinary
  bool negate = false;              ///< `negate`
  double occupied_thresh = 0.65;    ///< `occupied_thresh`, in [0, 1]
  /// `free_thresh`, in [0, 1]. Default 0.196, as ROS map_saver writes it, so that the saved
  /// unknown shade 205 (occ = 50/255 = 0.196078) reloads as unknown (nav2's 0.25 would make it free).
  double free_thresh = 0.196;
};

/// Which map_server's pixel interpretation to use where the two differ.
enum class MapServerFlavor : std::uint8_t {
  Nav2,  ///< nav2_map_server (ROS 2): the default
  Ros1,  ///< ROS 1 map_server (the differences: docs/formats/occupancy-map.md)
};

/// Valid map resolutions, metres per cell (also the voxel sizes qaview reads and builds).
inline constexpr double kMinResolution = 0.001;
inline constexpr double kMaxResolution = 10.0;
/// Largest |coordinate| of a map's origin and far edge, metres (1000 km): cell indices and
/// squared distances of every position inside stay exact in int and double arithmetic.
inline constexpr double kMaxCoordinate = 1e6;

/// Options of load_occupancy_map().
struct MapLoadOptions {
  /// Refuse images with more cells than this before allocating (default 100 M cells).
  std::size_t max_cells = 100'000'000;
  /// Pixel interpretation (default nav2).
  MapServerFlavor flavor = MapServerFlavor::Nav2;

  /// std::nullopt when valid, else the field at fault and why (max_cells must be > 0).
  Validation validate() const;
};

/// M2D: an occupancy grid with nav_msgs/OccupancyGrid values: -1 unknown, 0 free, 100 occupied,
/// 0..100 in `scale` and `raw` mode (with MapServerFlavor::Ros1, `raw` gives the byte 0..255
/// wrapped into int8, so 128..255 read as negative, i.e. unknown).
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

/// Loads a map_server YAML file and its image, decoded by GraphicsMagick as nav2_map_server
/// decodes it (PNM, PNG, BMP, JPEG, TIFF, GIF; any bit depth; grey, RGB, palette, with or without
/// alpha), and interprets the pixels exactly as nav2_map_server (Humble..Jazzy, GraphicsMagick
/// Q16) does in the YAML's `mode` (trinary, scale, raw), or as ROS 1 map_server with
/// MapServerFlavor::Ros1. `origin: [x, y, yaw]` sets MapGeometry::origin and ::yaw (a rotated
/// grid). The rules, mode by mode and flavour by flavour: docs/formats/occupancy-map.md.
///
/// The YAML keys image, resolution, origin, negate, occupied_thresh and free_thresh are required
/// and `mode` optional. Throws FormatError naming the YAML (or image) file and the key (or
/// "header" / "pixel row N" / "pixel data") at fault for: a missing or mistyped key,
/// resolution <= 0, origin not [x, y, yaw] of finite numbers (key 'origin'), thresholds outside
/// [0, 1] or free_thresh >= occupied_thresh, an unknown mode, a missing image, one that is not
/// of a format above or that GraphicsMagick cannot decode (truncated, corrupt), or an image with
/// more than options.max_cells pixels (refused from its header, before the pixels are decoded).
/// Throws IoError for a YAML or image file that cannot be read, and InvalidArgument for invalid
/// options. Nothing is returned half-loaded.
OccupancyMap load_occupancy_map(const std::filesystem::path& yaml_path, const MapLoadOptions& options = {});

/// The files load_occupancy_map() reads: the YAML and the image it names (resolved against the
/// YAML's folder). Validates the YAML as load_occupancy_map() does and throws the same errors;
/// the image is not opened. For a tool's output policy (qaview::OutputSet::add_inputs).
std::vector<std::filesystem::path> occupancy_map_files(const std::filesystem::path& yaml_path);

/// As load_occupancy_map(), from memory: `yaml` is the YAML text and `image` the bytes of the
/// image it refers to (its `image` key is validated but not opened). `yaml_name` and
/// `image_name` name the two inputs in error messages. Used by the fuzz target and by callers
/// that hold the files in memory.
OccupancyMap parse_occupancy_map(std::string_view yaml, std::span<const std::uint8_t> image,
                                 const MapLoadOptions& options = {}, const std::string& yaml_name = "<yaml>",
                                 const std::string& image_name = "<image>");

/// Writes `yaml_path` and a binary PGM (P5, 8 bit) next to it (same stem, `.pgm`) so that
/// load_occupancy_map() — and nav2 map_server — load back identical values, geometry and
/// thresholds: the mode is `trinary` when the values are only -1, 0, 100, else `scale` or `raw`,
/// whichever can express them under the metadata's thresholds (the rule:
/// docs/formats/occupancy-map.md, "Saving"). negate is written as 0, the thresholds as they
/// are and `origin` as [x, y, yaw] of the geometry. Both files are first written to temporaries, then renamed (image
/// first). Throws InvalidArgument for an empty map, a non-finite origin or yaw, invalid thresholds or a value outside
/// -1..100; IoError when a file cannot be written.
void save_occupancy_map(const OccupancyMap& map, const std::filesystem::path& yaml_path);

}  // namespace qaview::world
