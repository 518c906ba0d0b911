// M2D: loading and saving map_server occupancy maps: the YAML, reading the image, writing both.
// How pixels become values (nav2 and ROS 1 rules) lives in world/detail/map_pixels.hpp.

#include "qaview/world/occupancy_map.hpp"

#include <yaml-cpp/yaml.h>

#include <array>
#include <charconv>
#include <climits>
#include <cmath>
#include <fstream>
#include <limits>
#include <optional>
#include <system_error>

#include "core/detail/text_input.hpp"
#include "core/detail/yaml_fields.hpp"
#include "qaview/core/atomic_file.hpp"
#include "qaview/core/error.hpp"
#include "world/detail/image_io.hpp"
#include "world/detail/map_pixels.hpp"

namespace qaview::world {
namespace {

constexpr std::size_t kHeaderPrefixBytes = 64 * 1024;

int saturate_to_int(double v) noexcept {
  if (!(v >= static_cast<double>(INT_MIN))) return INT_MIN;  // also NaN
  if (v >= static_cast<double>(INT_MAX)) return INT_MAX;
  return static_cast<int>(v);
}

using qaview::detail::describe;
using qaview::detail::key_where;

/// Everything the YAML says, validated.
struct ParsedYaml {
  MapMetadata metadata;
  double resolution = 0.0;
  Eigen::Vector2d origin{0.0, 0.0};
  double yaw = 0.0;  ///< origin[2], radians
};

ParsedYaml parse_yaml(std::string_view text, const std::string& file) {
  const YAML::Node doc = qaview::detail::parse_yaml(std::string(text), file);
  const qaview::detail::YamlFields r(file);
  if (!doc.IsMap()) r.fail("document", "must be a YAML mapping of map_server keys");

  ParsedYaml out;
  try {
    (void)r.entries(doc, "document");  // a key given twice is an error, not "the first wins"
    // image
    {
      const auto node = r.required(doc, "image", key_where("image"));
      if (!node.IsScalar() || node.Scalar().empty())
        r.fail(key_where("image"), "must be a non-empty path (got " + describe(node) + ")");
      out.metadata.image = node.Scalar();
    }
    // resolution
    out.resolution = r.number(r.required(doc, "resolution", key_where("resolution")), key_where("resolution"));
    if (!(out.resolution >= kMinResolution && out.resolution <= kMaxResolution))
      r.fail(key_where("resolution"),
             "must be in [0.001, 10] metres per cell (got " + describe(doc["resolution"]) + ")");
    // origin: [x, y, yaw]
    {
      const auto node = r.required(doc, "origin", key_where("origin"));
      if (!node.IsSequence() || node.size() != 3)
        r.fail(key_where("origin"), "must be [x, y, yaw] (got " + describe(node) + " of " +
                                        std::to_string(node.IsSequence() ? node.size() : 0) + " elements)");
      std::array<double, 3> o{};
      for (std::size_t i = 0; i < 3; ++i)
        o[i] = r.number(node[i], key_where("origin") + " element " + std::to_string(i));
      for (std::size_t i = 0; i < 2; ++i)
        if (std::abs(o[i]) > kMaxCoordinate)
          r.fail(key_where("origin"), "element " + std::to_string(i) + " " + describe(node[i]) +
                                          " m is outside [-1e6, 1e6] m (the range qaview's map coordinates hold)");
      out.origin = {o[0], o[1]};
      out.yaw = o[2];
    }
    // negate: 0 or 1 (as map_server writes it) or a YAML bool; nothing else (nav2 would take 2 as 1)
    {
      const auto node = r.required(doc, "negate", key_where("negate"));
      const std::string v = node.IsScalar() ? node.Scalar() : "";
      bool b = false;
      if (v == "0" || v == "1")
        out.metadata.negate = v == "1";
      else if (node.IsScalar() && YAML::convert<bool>::decode(node, b))
        out.metadata.negate = b;
      else
        r.fail(key_where("negate"), "must be 0, 1, true or false (got " + describe(node) + ")");
    }
    // thresholds
    for (const char* key : {"occupied_thresh", "free_thresh"}) {
      const double v = r.number(r.required(doc, key, key_where(key)), key_where(key));
      if (v < 0.0 || v > 1.0) r.fail(key_where(key), "must be in [0, 1] (got " + describe(doc[key]) + ")");
      (std::string_view(key) == "free_thresh" ? out.metadata.free_thresh : out.metadata.occupied_thresh) = v;
    }
    if (!(out.metadata.free_thresh < out.metadata.occupied_thresh))
      r.fail(key_where("free_thresh"), "must be < occupied_thresh (got " + describe(doc["free_thresh"]) +
                                           " >= " + describe(doc["occupied_thresh"]) + ")");
    // mode (optional)
    {
      const auto node = doc["mode"];
      if (!node.IsDefined()) {
        out.metadata.mode = MapMode::Trinary;
      } else {
        const std::string m = node.IsScalar() ? node.Scalar() : "";
        if (m == "trinary")
          out.metadata.mode = MapMode::Trinary;
        else if (m == "scale")
          out.metadata.mode = MapMode::Scale;
        else if (m == "raw")
          out.metadata.mode = MapMode::Raw;
        else
          r.fail(key_where("mode"), "unknown mode " + describe(node) + " (expected trinary, scale or raw)");
      }
    }
  } catch (const YAML::Exception& e) {  // yaml-cpp may throw on odd nodes; keep it typed
    r.fail("line " + std::to_string(e.mark.line + 1), "invalid map YAML: " + e.msg);
  }
  return out;
}

OccupancyMap build_map(const ParsedYaml& parsed, const detail::DecodedImage& img, MapServerFlavor flavor,
                       const std::string& yaml_name) {
  for (int axis = 0; axis < 2; ++axis) {
    const double far = parsed.origin[axis] + parsed.resolution * (axis == 0 ? img.width : img.height);
    if (std::abs(far) > kMaxCoordinate)
      throw FormatError(yaml_name, key_where("origin"),
                        std::string("the map's far ") + (axis == 0 ? "x" : "y") + " edge " + std::to_string(far) +
                            " m is outside [-1e6, 1e6] m (the range qaview's map coordinates hold)");
  }
  MapGeometry g;
  g.width = img.width;
  g.height = img.height;
  g.resolution = parsed.resolution;
  g.origin = parsed.origin;
  g.yaw = parsed.yaw;
  OccupancyMap map(g, detail::interpret(img, parsed.metadata, flavor));
  map.set_metadata(parsed.metadata);
  return map;
}

void validate_options(const MapLoadOptions& options) {
  throw_if_invalid(options.validate(), "MapLoadOptions");
}

std::vector<std::uint8_t> read_bytes(const std::filesystem::path& path, std::size_t max_bytes) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(path.string(), "cannot open for reading");
  std::vector<std::uint8_t> bytes;
  std::array<char, 64 * 1024> buffer{};
  while (bytes.size() < max_bytes && in) {
    in.read(buffer.data(), static_cast<std::streamsize>(std::min(buffer.size(), max_bytes - bytes.size())));
    bytes.insert(bytes.end(), buffer.data(), buffer.data() + in.gcount());
  }
  if (in.bad()) throw IoError(path.string(), "read failed");
  return bytes;
}

// ---------------------------------------------------------------- saving

/// Writes `contents` to `tmp`, reporting failures against `path`.
void write_file(const std::filesystem::path& path, const std::filesystem::path& tmp, std::string_view contents) {
  std::ofstream out;
  out.exceptions(std::ios::failbit | std::ios::badbit);
  try {
    out.open(tmp, std::ios::binary | std::ios::trunc);
    out.write(contents.data(), static_cast<std::streamsize>(contents.size()));
    out.close();
  } catch (const std::ios_base::failure& e) {
    throw IoError(path.string(), std::string("cannot write: ") + e.code().message());
  }
}

std::string number_text(double v) {
  std::array<char, 64> buf{};
  const auto r = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  std::string s(buf.data(), r.ptr);
  // Keep it a YAML float even when integral (e.g. "1" → "1.0").
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  return s;
}

std::string yaml_quoted(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (u < 0x20 || u == 0x7f) {
      static constexpr char hex[] = "0123456789abcdef";
      out += "\\x";
      out += hex[u >> 4];
      out += hex[u & 15];
    } else {
      out += c;
    }
  }
  return out + "\"";
}

const char* mode_name(MapMode m) {
  switch (m) {
    case MapMode::Trinary:
      return "trinary";
    case MapMode::Scale:
      return "scale";
    case MapMode::Raw:
      return "raw";
  }
  return "trinary";
}

/// Reads and validates the map YAML file (IoError naming it when it is missing or not a regular
/// file).
ParsedYaml read_yaml_file(const std::filesystem::path& yaml_path) {
  qaview::detail::require_regular_file(yaml_path);
  const auto yaml_bytes = read_bytes(yaml_path, std::numeric_limits<std::size_t>::max());
  return parse_yaml(std::string_view(reinterpret_cast<const char*>(yaml_bytes.data()), yaml_bytes.size()),
                    yaml_path.string());
}

/// The image the YAML names, resolved against the YAML's folder; a FormatError naming the YAML's
/// `image` key when it is missing or not a regular file.
std::filesystem::path image_path_of(const ParsedYaml& parsed, const std::filesystem::path& yaml_path) {
  std::filesystem::path image_path(parsed.metadata.image);
  if (image_path.is_relative()) image_path = yaml_path.parent_path() / image_path;
  std::error_code ec;
  const auto st = std::filesystem::status(image_path, ec);
  if (!std::filesystem::exists(st))
    throw FormatError(yaml_path.string(), key_where("image"),
                      "image file '" + image_path.string() + "' does not exist");
  if (!std::filesystem::is_regular_file(st))
    throw FormatError(yaml_path.string(), key_where("image"),
                      "image file '" + image_path.string() + "' is not a regular file");
  return image_path;
}

}  // namespace

// ---------------------------------------------------------------- public API

std::vector<std::filesystem::path> occupancy_map_files(const std::filesystem::path& yaml_path) {
  return {yaml_path, image_path_of(read_yaml_file(yaml_path), yaml_path)};
}

Eigen::Vector2d MapGeometry::to_aligned(const Eigen::Vector2d& p) const noexcept {
  if (yaw == 0.0) return p;
  const double c = std::cos(yaw), s = std::sin(yaw);
  const Eigen::Vector2d d = p - origin;
  return origin + Eigen::Vector2d(c * d.x() + s * d.y(), -s * d.x() + c * d.y());
}

std::vector<Eigen::Vector2d> MapGeometry::to_aligned(const std::vector<Eigen::Vector2d>& points) const {
  std::vector<Eigen::Vector2d> out;
  out.reserve(points.size());
  for (const Eigen::Vector2d& p : points) out.push_back(to_aligned(p));
  return out;
}

Polygon MapGeometry::to_aligned(const Polygon& polygon) const {
  Polygon out{to_aligned(polygon.outer), {}};
  for (const Ring& hole : polygon.holes) out.holes.push_back(to_aligned(hole));
  return out;
}

Eigen::Vector2d MapGeometry::from_aligned(const Eigen::Vector2d& q) const noexcept {
  if (yaw == 0.0) return q;
  const double c = std::cos(yaw), s = std::sin(yaw);
  const Eigen::Vector2d d = q - origin;
  return origin + Eigen::Vector2d(c * d.x() - s * d.y(), s * d.x() + c * d.y());
}

Eigen::Vector2i MapGeometry::world_to_cell(const Eigen::Vector2d& p) const noexcept {
  const Eigen::Vector2d uv = to_grid(p);
  return {saturate_to_int(std::floor(uv.x())), saturate_to_int(std::floor(uv.y()))};
}

Ring MapGeometry::corners() const {
  return {from_grid({0.0, 0.0}), from_grid({static_cast<double>(width), 0.0}),
          from_grid({static_cast<double>(width), static_cast<double>(height)}),
          from_grid({0.0, static_cast<double>(height)})};
}

BoundingBox MapGeometry::bounds() const {
  return bounding_box(corners());
}

Validation MapLoadOptions::validate() const {
  if (max_cells == 0) return invalid("max_cells", "must be > 0");
  if (flavor != MapServerFlavor::Nav2 && flavor != MapServerFlavor::Ros1) return invalid("flavor", "unknown value");
  return std::nullopt;
}

OccupancyMap::OccupancyMap(MapGeometry geometry, std::int8_t fill) : geometry_(std::move(geometry)) {
  if (geometry_.width < 0 || geometry_.height < 0)
    throw InvalidArgument("geometry", "width and height must be >= 0 (got " + std::to_string(geometry_.width) + " x " +
                                          std::to_string(geometry_.height) + ")");
  values_.assign(geometry_.size(), fill);
}

OccupancyMap::OccupancyMap(MapGeometry geometry, std::vector<std::int8_t> values) : geometry_(std::move(geometry)) {
  if (geometry_.width < 0 || geometry_.height < 0)
    throw InvalidArgument("geometry", "width and height must be >= 0 (got " + std::to_string(geometry_.width) + " x " +
                                          std::to_string(geometry_.height) + ")");
  if (values.size() != geometry_.size())
    throw InvalidArgument("values", "expected " + std::to_string(geometry_.size()) + " values for a " +
                                        std::to_string(geometry_.width) + " x " + std::to_string(geometry_.height) +
                                        " map, got " + std::to_string(values.size()));
  values_ = std::move(values);
}

CellState OccupancyMap::state(int cx, int cy) const noexcept {
  if (!geometry_.contains(cx, cy)) return CellState::Unknown;
  const auto v = value(cx, cy);
  if (v < 0) return CellState::Unknown;
  if (v >= 50) return CellState::Occupied;
  return CellState::Free;
}

OccupancyMap parse_occupancy_map(std::string_view yaml, std::span<const std::uint8_t> image,
                                 const MapLoadOptions& options, const std::string& yaml_name,
                                 const std::string& image_name) {
  validate_options(options);
  const auto parsed = parse_yaml(yaml, yaml_name);
  const auto img = detail::decode_image(image, image_name, options.max_cells);
  return build_map(parsed, img, options.flavor, yaml_name);
}

OccupancyMap load_occupancy_map(const std::filesystem::path& yaml_path, const MapLoadOptions& options) {
  validate_options(options);
  const std::string yaml_name = yaml_path.string();
  const ParsedYaml parsed = read_yaml_file(yaml_path);
  const std::filesystem::path image_path = image_path_of(parsed, yaml_path);
  const std::string image_name = image_path.string();
  std::error_code ec;
  const auto file_size = std::filesystem::file_size(image_path, ec);
  if (ec) throw IoError(image_name, "cannot read the file size: " + ec.message());

  // The header first: refuse an oversized image before reading or allocating its pixels.
  auto bytes = read_bytes(image_path, kHeaderPrefixBytes);
  if (bytes.size() < file_size) {
    std::optional<detail::ImageHeader> header;
    try {
      header = detail::read_image_header(bytes, image_name);
    } catch (const FormatError&) {
      // A header longer than the prefix (huge comments or chunks): decode_image checks it.
    }
    if (header) detail::check_cells(*header, options.max_cells, image_name);
    bytes = read_bytes(image_path, std::numeric_limits<std::size_t>::max());
  }
  const auto img = detail::decode_image(bytes, image_name, options.max_cells);
  return build_map(parsed, img, options.flavor, yaml_name);
}

void save_occupancy_map(const OccupancyMap& map, const std::filesystem::path& yaml_path) {
  const auto& g = map.geometry();
  if (g.width <= 0 || g.height <= 0)
    throw InvalidArgument("map", "is empty (" + std::to_string(g.width) + " x " + std::to_string(g.height) + " cells)");
  if (!(g.resolution > 0.0) || !std::isfinite(g.resolution))
    throw InvalidArgument("map.geometry().resolution", "must be finite and > 0");
  if (!std::isfinite(g.origin.x()) || !std::isfinite(g.origin.y()))
    throw InvalidArgument("map.geometry().origin", "must be finite");
  if (!std::isfinite(g.yaw)) throw InvalidArgument("map.geometry().yaw", "must be finite");
  MapMetadata meta = map.metadata();
  if (!(meta.free_thresh >= 0.0 && meta.occupied_thresh <= 1.0 && meta.free_thresh < meta.occupied_thresh))
    throw InvalidArgument("map.metadata()", "thresholds must satisfy 0 <= free_thresh < occupied_thresh <= 1");

  std::array<bool, 102> needed{};
  bool has_unknown = false;
  bool has_between = false;
  for (int cy = 0; cy < g.height; ++cy)
    for (int cx = 0; cx < g.width; ++cx) {
      const int v = map.value(cx, cy);
      if (v < -1 || v > 100)
        throw InvalidArgument("map", "value " + std::to_string(v) + " of cell (" + std::to_string(cx) + ", " +
                                         std::to_string(cy) + ") is outside -1..100 and cannot be saved");
      needed[static_cast<std::size_t>(v + 1)] = true;
      has_unknown = has_unknown || v == -1;
      has_between = has_between || (v > 0 && v < 100);
    }

  meta.negate = false;
  std::optional<std::array<int, 102>> table;
  if (!has_between) {
    meta.mode = MapMode::Trinary;
    table = detail::grey_table(meta, needed);
  } else if (!has_unknown) {
    meta.mode = MapMode::Scale;
    table = detail::grey_table(meta, needed);
  }
  if (!table) {
    meta.mode = MapMode::Raw;
    table = detail::grey_table(meta, needed);
  }

  const auto w = static_cast<std::size_t>(g.width);
  const auto h = static_cast<std::size_t>(g.height);
  std::vector<std::uint8_t> grey(w * h);
  for (std::size_t y = 0; y < h; ++y)
    for (std::size_t x = 0; x < w; ++x) {
      const int v = map.values()[(h - 1 - y) * w + x];
      grey[y * w + x] = static_cast<std::uint8_t>((*table)[static_cast<std::size_t>(v + 1)]);
    }
  const auto pgm = detail::encode_pgm(g.width, g.height, grey);

  auto image_path = yaml_path;
  image_path.replace_extension(".pgm");
  meta.image = image_path.filename().string();
  std::string yaml;
  yaml += "image: " + yaml_quoted(meta.image) + "\n";
  yaml += std::string("mode: ") + mode_name(meta.mode) + "\n";
  yaml += "resolution: " + number_text(g.resolution) + "\n";
  yaml +=
      "origin: [" + number_text(g.origin.x()) + ", " + number_text(g.origin.y()) + ", " + number_text(g.yaw) + "]\n";
  yaml += "negate: 0\n";
  yaml += "occupied_thresh: " + number_text(meta.occupied_thresh) + "\n";
  yaml += "free_thresh: " + number_text(meta.free_thresh) + "\n";

  // Both temporaries are written before either is renamed; the image is renamed first.
  write_atomically(yaml_path, [&](const std::filesystem::path& yaml_tmp) {
    write_file(yaml_path, yaml_tmp, yaml);
    write_text_atomically(image_path, std::string_view(reinterpret_cast<const char*>(pgm.data()), pgm.size()));
  });
}

}  // namespace qaview::world
