#include "qaview/world/voxel_map.hpp"

#include <algorithm>
#include <bitset>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <sstream>
#include <string>
#include <string_view>
#include <utility>

#include "core/detail/text_input.hpp"
#include "qaview/core/atomic_file.hpp"
#include "qaview/core/error.hpp"
#include "qaview/core/strings.hpp"
#include "qaview/world/occupancy_map.hpp"
#include "world/detail/batch_insert.hpp"
#include "world/detail/checked_key.hpp"

// OctoMap's file functions (readBinary, AbstractOcTree::read/write, writeBinary, and the node
// writers writeBinaryData) print to stderr from inside liboctomap. The library never prints, so
// headers and node streams are written here in octomap's exact format, and files are read by
// validating header and node stream here and then calling octomap's silent node readers
// (readBinaryData / readData).

namespace qaview::world {

// ---- Box3 -------------------------------------------------------------------------------------

void Box3::extend(const Eigen::Vector3d& p) noexcept {
  if (empty()) {
    min = max = p;
  } else {
    min = min.cwiseMin(p);
    max = max.cwiseMax(p);
  }
}

void Box3::extend(const Box3& other) noexcept {
  if (other.empty()) return;
  if (empty()) {
    *this = other;
    return;
  }
  min = min.cwiseMin(other.min);
  max = max.cwiseMax(other.max);
}

std::optional<KeyRange> keys_with_centres_in(const Box3& box, double res) noexcept {
  if (box.empty() || !box.min.allFinite() || !box.max.allFinite()) return std::nullopt;
  // centre(k) = (k - 2^15 + 0.5)·res.
  KeyRange r;
  for (unsigned a = 0; a < 3; ++a) {
    const double kmin = std::ceil(box.min[a] / res - 0.5) + 32768.0;
    const double kmax = std::floor(box.max[a] / res - 0.5) + 32768.0;
    if (kmax < 0.0 || kmin > 65535.0 || kmin > kmax) return std::nullopt;
    r.lo[a] = static_cast<octomap::key_type>(std::max(kmin, 0.0));
    r.hi[a] = static_cast<octomap::key_type>(std::min(kmax, 65535.0));
  }
  return r;
}

bool Box3::intersects(const Box3& other) const noexcept {
  if (empty() || other.empty()) return false;
  return (min.array() <= other.max.array()).all() && (other.min.array() <= max.array()).all();
}

namespace {

constexpr unsigned kTreeDepth = 16;
constexpr const char* kBinaryFirstLine = "# Octomap OcTree binary file";
constexpr const char* kFullFirstLine = "# Octomap OcTree file";

/// The textual header of a .bt / .ot file.
struct Header {
  bool binary = true;
  std::string id;
  std::size_t size = 0;
  double resolution = 0.0;
  std::size_t data_offset = 0;  ///< byte offset of the node stream
};

/// Parses the header the way octomap writes it: first line, then `id`, `size`, `res` and `data`
/// lines (comment lines start with '#'). Unknown keys and malformed values are errors.
Header parse_header(std::string_view bytes, const std::string& file) {
  if (bytes.empty()) throw FormatError(file, "line 1", "empty file");
  Header h;
  std::size_t pos = 0;
  int line_no = 0;
  auto next_line = [&](std::string& line) {
    if (pos >= bytes.size()) return false;
    const auto nl = bytes.find('\n', pos);
    const auto end = nl == std::string::npos ? bytes.size() : nl;
    line.assign(bytes.substr(pos, end - pos));
    if (!line.empty() && line.back() == '\r') line.pop_back();
    pos = nl == std::string::npos ? bytes.size() : nl + 1;
    ++line_no;
    return true;
  };
  std::string line;
  next_line(line);
  if (line == kBinaryFirstLine) {
    h.binary = true;
  } else if (line == kFullFirstLine) {
    h.binary = false;
  } else {
    throw FormatError(
        file, "line 1",
        std::string("not an OctoMap file (expected '") + kBinaryFirstLine + "' or '" + kFullFirstLine + "')");
  }
  bool have_size = false, have_res = false;
  while (true) {
    if (!next_line(line)) throw FormatError(file, "header", "no 'data' line");
    const std::string where = "line " + std::to_string(line_no);
    if (line.empty() || line[0] == '#') continue;
    std::istringstream in(line);
    std::string key;
    in >> key;
    if (key == "data") {
      if (h.binary && h.id.empty()) h.id = "OcTree";  // files older than 1.0 have no id
      if (h.id.empty()) throw FormatError(file, "header", "no 'id' line");
      if (!have_size) throw FormatError(file, "header", "no 'size' line");
      if (!have_res) throw FormatError(file, "header", "no 'res' line");
      h.data_offset = pos;
      return h;
    }
    std::string value, extra;
    in >> value;
    if (value.empty() || (in >> extra)) throw FormatError(file, where, "expected '" + key + " <value>'");
    if (key == "id") {
      h.id = value;
    } else if (key == "size") {
      const auto r = std::from_chars(value.data(), value.data() + value.size(), h.size);
      if (r.ec != std::errc() || r.ptr != value.data() + value.size())
        throw FormatError(file, where, "size must be a non-negative integer (got '" + value + "')");
      have_size = true;
    } else if (key == "res") {
      const auto r = std::from_chars(value.data(), value.data() + value.size(), h.resolution);
      if (r.ec != std::errc() || r.ptr != value.data() + value.size() || !(h.resolution >= kMinResolution) ||
          !(h.resolution <= kMaxResolution))
        throw FormatError(file, where, "res must be in [0.001, 10] m (got '" + value + "')");
      have_res = true;
    } else {
      throw FormatError(file, where, "unknown header key '" + key + "'");
    }
  }
}

/// What a walk over a node stream found.
struct StreamStats {
  std::size_t nodes = 0;              ///< nodes, root included
  std::uint64_t occupied_voxels = 0;  ///< finest voxels covered by occupied leaves (< 2^49)
};

/// Finest voxels covered by a leaf at `depth`.
std::uint64_t voxels_at(unsigned depth) {
  return std::uint64_t{1} << (3 * (kTreeDepth - depth));
}

/// Walks a .bt node stream (2 bytes of child codes per inner node, depth first) without building
/// anything. An inner node (code 11) must have children.
void walk_binary(std::string_view bytes, std::size_t& pos, unsigned depth, const std::string& file, StreamStats& s) {
  if (pos + 2 > bytes.size()) throw FormatError(file, "data", "truncated node stream at byte " + std::to_string(pos));
  const std::bitset<8> low(static_cast<unsigned char>(bytes[pos]));
  const std::bitset<8> high(static_cast<unsigned char>(bytes[pos + 1]));
  if (depth > 0 && low.none() && high.none())
    throw FormatError(file, "data", "inner node without children at byte " + std::to_string(pos));
  pos += 2;
  ++s.nodes;
  for (unsigned i = 0; i < 8; ++i) {
    const auto& bits = i < 4 ? low : high;
    const unsigned j = i % 4;
    const bool a = bits[j * 2], b = bits[j * 2 + 1];
    if (a && b) {  // 11: inner child, described next
      if (depth + 1 >= kTreeDepth) throw FormatError(file, "data", "node deeper than 16 levels");
    } else if (b) {  // 01: occupied leaf
      ++s.nodes;
      s.occupied_voxels += voxels_at(depth + 1);
    } else if (a) {  // 10: free leaf
      ++s.nodes;
    }
  }
  for (unsigned i = 0; i < 8; ++i) {
    const auto& bits = i < 4 ? low : high;
    const unsigned j = i % 4;
    if (bits[j * 2] && bits[j * 2 + 1]) walk_binary(bytes, pos, depth + 1, file, s);
  }
}

/// Walks a .ot node stream of an OcTree (float log-odds + 1 byte child mask per node).
void walk_full(std::string_view bytes, std::size_t& pos, unsigned depth, const std::string& file, StreamStats& s) {
  if (pos + sizeof(float) + 1 > bytes.size())
    throw FormatError(file, "data", "truncated node stream at byte " + std::to_string(pos));
  float value = 0.0f;
  std::memcpy(&value, bytes.data() + pos, sizeof(float));
  if (!std::isfinite(value)) throw FormatError(file, "data", "non-finite log-odds at byte " + std::to_string(pos));
  const std::bitset<8> children(static_cast<unsigned char>(bytes[pos + sizeof(float)]));
  pos += sizeof(float) + 1;
  ++s.nodes;
  if (children.none()) {
    if (value >= 0.0f) s.occupied_voxels += voxels_at(depth);  // octomap's default threshold, p = 0.5
    return;
  }
  if (depth >= kTreeDepth) throw FormatError(file, "data", "node deeper than 16 levels");
  for (unsigned i = 0; i < 8; ++i)
    if (children[i]) walk_full(bytes, pos, depth + 1, file, s);
}

/// octomap's .bt node stream: per inner node 2 bytes of 2-bit child codes (00 none, 10 free leaf,
/// 01 occupied leaf, 11 inner), children 0..3 in the first byte, then the inner children.
void write_binary_node(std::ostream& out, const octomap::OcTree& tree, const octomap::OcTreeNode* node) {
  std::bitset<8> bits[2];
  for (unsigned i = 0; i < 8; ++i) {
    if (!tree.nodeChildExists(node, i)) continue;
    const octomap::OcTreeNode* child = tree.getNodeChild(node, i);
    auto& b = bits[i / 4];
    const unsigned j = i % 4;
    if (tree.nodeHasChildren(child)) {
      b[j * 2] = true;
      b[j * 2 + 1] = true;
    } else if (tree.isNodeOccupied(child)) {
      b[j * 2 + 1] = true;
    } else {
      b[j * 2] = true;
    }
  }
  out.put(static_cast<char>(bits[0].to_ulong()));
  out.put(static_cast<char>(bits[1].to_ulong()));
  for (unsigned i = 0; i < 8; ++i)
    if (tree.nodeChildExists(node, i) && tree.nodeHasChildren(tree.getNodeChild(node, i)))
      write_binary_node(out, tree, tree.getNodeChild(node, i));
}

/// octomap's .ot node stream: per node its float log-odds and a child-existence byte, depth first.
void write_full_node(std::ostream& out, const octomap::OcTree& tree, const octomap::OcTreeNode* node) {
  const float value = node->getLogOdds();
  out.write(reinterpret_cast<const char*>(&value), sizeof(value));
  std::bitset<8> children;
  for (unsigned i = 0; i < 8; ++i) children[i] = tree.nodeChildExists(node, i);
  out.put(static_cast<char>(children.to_ulong()));
  for (unsigned i = 0; i < 8; ++i)
    if (children[i]) write_full_node(out, tree, tree.getNodeChild(node, i));
}

std::string format_resolution(double r) {
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof(buf), r);  // shortest round-trip form
  return std::string(buf, res.ptr);
}

}  // namespace

// ---- VoxelMap ---------------------------------------------------------------------------------

VoxelMap::VoxelMap(double resolution) {
  if (!(resolution >= kMinResolution && resolution <= kMaxResolution))
    throw InvalidArgument("VoxelMap::resolution",
                          "must be in [0.001, 10] m (got " + format_resolution(resolution) + ")");
  tree_ = std::make_unique<octomap::OcTree>(resolution);
}

VoxelMap::VoxelMap(std::unique_ptr<octomap::OcTree> tree) : tree_(std::move(tree)) {
  if (!tree_) throw InvalidArgument("VoxelMap::tree", "must not be null");
}

VoxelMap::VoxelMap(VoxelMap&&) noexcept = default;
VoxelMap& VoxelMap::operator=(VoxelMap&&) noexcept = default;
VoxelMap::~VoxelMap() = default;

VoxelMap VoxelMap::load(const std::filesystem::path& path, std::uint64_t max_occupied_voxels) {
  return parse(qaview::detail::read_text_file(path), path.string(), max_occupied_voxels);
}

VoxelMap VoxelMap::parse(std::string_view bytes, const std::string& file, std::uint64_t max_occupied_voxels) {
  const Header h = parse_header(bytes, file);
  if (h.id != "OcTree") throw FormatError(file, "id", "not an OcTree: " + h.id);

  std::size_t pos = h.data_offset;
  StreamStats stats;
  bool empty_root = false;  // a .bt root without children (octomap can write one): an empty map
  if (h.size > 0) {
    if (h.binary && pos + 2 <= bytes.size() && bytes[pos] == 0 && bytes[pos + 1] == 0 && h.size == 1) {
      empty_root = true;
      pos += 2;
      stats.nodes = 1;
    } else if (h.binary) {
      walk_binary(bytes, pos, 0, file, stats);
    } else {
      walk_full(bytes, pos, 0, file, stats);
    }
  }
  if (stats.nodes != h.size)
    throw FormatError(file, "size",
                      "header says " + std::to_string(h.size) + " nodes, data has " + std::to_string(stats.nodes));
  if (pos != bytes.size())
    throw FormatError(file, "data", std::to_string(bytes.size() - pos) + " trailing bytes after the node stream");
  if (stats.occupied_voxels > max_occupied_voxels)
    throw FormatError(file, "data",
                      "describes " + std::to_string(stats.occupied_voxels) + " occupied voxels, more than the limit " +
                          std::to_string(max_occupied_voxels));
  if (empty_root) return VoxelMap(h.resolution);

  auto tree = std::make_unique<octomap::OcTree>(h.resolution);
  if (h.size > 0) {
    std::istringstream in{std::string(bytes.substr(h.data_offset))};
    if (h.binary)
      tree->readBinaryData(in);
    else
      tree->readData(in);
    if (!in) throw FormatError(file, "data", "octomap could not read the node stream");
  }
  return VoxelMap(std::move(tree));
}

void VoxelMap::save(const std::filesystem::path& path) const {
  const auto ext = ascii_lower(path.extension().string());
  if (ext != ".bt" && ext != ".ot")
    throw InvalidArgument("path", "extension must be .bt or .ot (got '" + path.string() + "')");
  const bool binary = ext == ".bt";
  write_atomically(path, [&](const std::filesystem::path& tmp) {
    std::ofstream out(tmp, std::ios::binary);
    if (!out) throw IoError(path.string(), "cannot open for writing");
    out << (binary ? kBinaryFirstLine : kFullFirstLine) << '\n'
        << "# (feel free to add / change comments, but leave the first line as it is!)\n#\n"
        << "id " << tree_->getTreeType() << '\n'
        << "size " << tree_->calcNumNodes() << '\n'
        << "res " << format_resolution(tree_->getResolution()) << '\n'
        << "data\n";
    if (const octomap::OcTreeNode* root = tree_->getRoot()) {
      if (binary)
        write_binary_node(out, *tree_, root);
      else
        write_full_node(out, *tree_, root);
    }
    out.close();
    if (!out) throw IoError(path.string(), "write failed");
  });
}

double VoxelMap::resolution() const noexcept {
  return tree_->getResolution();
}

Eigen::Vector3d VoxelMap::center(const octomap::OcTreeKey& key) const noexcept {
  return {tree_->keyToCoord(key[0]), tree_->keyToCoord(key[1]), tree_->keyToCoord(key[2])};
}

std::optional<octomap::OcTreeKey> VoxelMap::key(const Eigen::Vector3d& p) const noexcept {
  if (!p.allFinite()) return std::nullopt;
  octomap::OcTreeKey k;
  for (int i = 0; i < 3; ++i)
    if (!detail::checked_key(*tree_, p[i], k[static_cast<unsigned>(i)])) return std::nullopt;
  return k;
}

VoxelState VoxelMap::key_state(const octomap::OcTreeKey& key) const {
  const octomap::OcTreeNode* node = tree_->search(key);
  if (node == nullptr) return VoxelState::Unknown;
  return tree_->isNodeOccupied(node) ? VoxelState::Occupied : VoxelState::Free;
}

VoxelState VoxelMap::state(const Eigen::Vector3d& p) const {
  const auto k = key(p);
  return k ? key_state(*k) : VoxelState::Unknown;
}

void VoxelMap::set_occupied(const Eigen::Vector3d& p, bool occupied) {
  const auto k = key(p);
  if (!k) throw InvalidArgument("p", "outside the octree's range");
  tree_->setNodeValue(*k, occupied ? tree_->getClampingThresMaxLog() : tree_->getClampingThresMinLog());
}

VoxelUpdate VoxelMap::insert_point_cloud(std::span<const Eigen::Vector3f> points, const Eigen::Vector3d& sensor_origin,
                                         double max_range, std::span<const Eigen::Vector3f> ground,
                                         RayTracing tracing) {
  if (std::isnan(max_range)) throw InvalidArgument("max_range", "must not be NaN");
  if (!key(sensor_origin)) throw InvalidArgument("sensor_origin", "not finite or outside the octree's range");
  for (std::size_t i = 0; i < points.size(); ++i)
    if (!points[i].allFinite()) throw InvalidArgument("points[" + std::to_string(i) + "]", "not finite");
  for (std::size_t i = 0; i < ground.size(); ++i)
    if (!ground[i].allFinite()) throw InvalidArgument("ground[" + std::to_string(i) + "]", "not finite");
  return detail::batch_insert(*tree_, points, ground, sensor_origin, max_range, tracing == RayTracing::PerEndVoxel);
}

VoxelUpdate VoxelMap::insert_point_cloud(const std::vector<Eigen::Vector3d>& points,
                                         const Eigen::Vector3d& sensor_origin, double max_range) {
  std::vector<Eigen::Vector3f> as_float;
  as_float.reserve(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!points[i].allFinite()) throw InvalidArgument("points[" + std::to_string(i) + "]", "not finite");
    as_float.push_back(points[i].cast<float>());
  }
  return insert_point_cloud(std::span<const Eigen::Vector3f>(as_float), sensor_origin, max_range);
}

namespace {

/// Calls f for every finest voxel of the occupied leaves in [it, end) whose key lies in [lo, hi].
template <class Iterator>
void visit_occupied(const octomap::OcTree& tree, Iterator it, const Iterator& end, const octomap::OcTreeKey& lo,
                    const octomap::OcTreeKey& hi,
                    const std::function<void(const octomap::OcTreeKey&, const Eigen::Vector3d&)>& f) {
  auto centre = [&](const octomap::OcTreeKey& k) {
    return Eigen::Vector3d(tree.keyToCoord(k[0]), tree.keyToCoord(k[1]), tree.keyToCoord(k[2]));
  };
  for (; it != end; ++it) {
    if (!tree.isNodeOccupied(*it)) continue;
    const unsigned depth = it.getDepth();
    const octomap::OcTreeKey k = it.getKey();
    // A leaf at depth d with key k covers keys [k - n/2, k + n/2) on each axis, n = 2^(16-d)
    // (for d = 16: just k).
    const unsigned n = 1u << (kTreeDepth - depth);
    unsigned from[3], to[3];
    for (unsigned a = 0; a < 3; ++a) {
      from[a] = std::max<unsigned>(k[a] - n / 2u, lo[a]);
      to[a] = std::min<unsigned>(k[a] - n / 2u + n - 1u, hi[a]);
    }
    for (unsigned x = from[0]; x <= to[0] && from[0] <= to[0]; ++x)
      for (unsigned y = from[1]; y <= to[1] && from[1] <= to[1]; ++y)
        for (unsigned z = from[2]; z <= to[2] && from[2] <= to[2]; ++z) {
          const octomap::OcTreeKey v(static_cast<octomap::key_type>(x), static_cast<octomap::key_type>(y),
                                     static_cast<octomap::key_type>(z));
          f(v, centre(v));
        }
  }
}

}  // namespace

void VoxelMap::for_each_occupied(
    const std::function<void(const octomap::OcTreeKey&, const Eigen::Vector3d&)>& f) const {
  visit_occupied(*tree_, tree_->begin_leafs(), tree_->end_leafs(), octomap::OcTreeKey(0, 0, 0),
                 octomap::OcTreeKey(0xFFFF, 0xFFFF, 0xFFFF), f);
}

void VoxelMap::for_each_occupied_in(
    const Box3& box, const std::function<void(const octomap::OcTreeKey&, const Eigen::Vector3d&)>& f) const {
  const auto keys = keys_with_centres_in(box, resolution());
  if (!keys) return;
  visit_occupied(*tree_, tree_->begin_leafs_bbx(keys->lo, keys->hi), tree_->end_leafs_bbx(), keys->lo, keys->hi, f);
}

std::size_t VoxelMap::occupied_count() const {
  std::size_t count = 0;
  for (auto it = tree_->begin_leafs(), end = tree_->end_leafs(); it != end; ++it) {
    if (!tree_->isNodeOccupied(*it)) continue;
    const std::size_t n = std::size_t{1} << (kTreeDepth - it.getDepth());
    count += n * n * n;
  }
  return count;
}

Box3 VoxelMap::bounds() const {
  Box3 box;
  for (auto it = tree_->begin_leafs(), end = tree_->end_leafs(); it != end; ++it) {
    const double half = 0.5 * it.getSize();
    const Eigen::Vector3d c(it.getX(), it.getY(), it.getZ());
    box.extend(c - Eigen::Vector3d::Constant(half));
    box.extend(c + Eigen::Vector3d::Constant(half));
  }
  return box;
}

}  // namespace qaview::world
