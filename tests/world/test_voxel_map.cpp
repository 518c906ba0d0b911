// VoxelMap (M3D): file round trips, bad files, state queries, point-cloud updates and the
// changed-region box, iteration of occupied voxels with pruned leaves expanded.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <memory>
#include <set>
#include <tuple>
#include <vector>

#include <octomap/ColorOcTree.h>

#include "qaview/core/error.hpp"
#include "qaview/world/voxel_map.hpp"
#include "test_support.hpp"

using Catch::Matchers::Contains;
using qaview::world::Box3;
using qaview::world::VoxelMap;
using qaview::world::VoxelState;
using qaview::world::VoxelUpdate;
using V = Eigen::Vector3d;

namespace {

/// (key x, key y, key z, depth, log-odds) of every stored leaf, sorted.
using Leaf = std::tuple<unsigned, unsigned, unsigned, unsigned, float>;
std::vector<Leaf> leaves(const VoxelMap& m) {
  std::vector<Leaf> out;
  const auto& t = m.octree();
  for (auto it = t.begin_leafs(), end = t.end_leafs(); it != end; ++it)
    out.emplace_back(it.getKey()[0], it.getKey()[1], it.getKey()[2], it.getDepth(), it->getLogOdds());
  std::sort(out.begin(), out.end());
  return out;
}

/// A small map: a few occupied and free voxels plus a fully occupied 2×2×2 block that prunes.
VoxelMap sample_map() {
  VoxelMap m(0.1);
  m.set_occupied(V(0.05, 0.05, 0.05));
  m.set_occupied(V(1.25, -0.35, 0.75));
  m.set_occupied(V(-2.05, 3.15, 1.95), false);
  for (double x : {0.45, 0.55})
    for (double y : {0.45, 0.55})
      for (double z : {0.45, 0.55}) m.set_occupied(V(x + 0.4, y, z));
  m.octree().prune();
  return m;
}

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}
void spit(const std::filesystem::path& p, const std::string& s) {
  std::ofstream out(p, std::ios::binary);
  out << s;
}

std::set<std::tuple<unsigned, unsigned, unsigned>> occupied_keys(const VoxelMap& m) {
  std::set<std::tuple<unsigned, unsigned, unsigned>> keys;
  m.for_each_occupied([&](const octomap::OcTreeKey& k, const V& c) {
    CHECK(m.key(c).has_value());
    CHECK(*m.key(c) == k);  // the centre lies in the voxel of the key
    keys.emplace(k[0], k[1], k[2]);
  });
  return keys;
}

}  // namespace

TEST_CASE("Box3 extend and intersects", "[voxel_map]") {
  Box3 b;
  CHECK(b.empty());
  b.extend(V(1, 2, 3));
  CHECK_FALSE(b.empty());
  b.extend(V(-1, 5, 3));
  CHECK(b.min == V(-1, 2, 3));
  CHECK(b.max == V(1, 5, 3));
  Box3 c;
  b.extend(c);  // empty: no change
  CHECK(b.min == V(-1, 2, 3));
  c.extend(V(1, 5, 3));
  CHECK(b.intersects(c));  // touching corner: closed intervals
  Box3 d;
  d.extend(V(1.01, 5, 3));
  CHECK_FALSE(b.intersects(d));
  CHECK_FALSE(b.intersects(Box3{}));
}

TEST_CASE("VoxelMap .bt and .ot round trips", "[voxel_map]") {
  const qaview::test::TempDir dir;
  const VoxelMap m = sample_map();
  REQUIRE(m.occupied_count() == 2 + 8);

  SECTION(".ot keeps every leaf and its log-odds") {
    m.save(dir / "m.ot");
    const VoxelMap r = VoxelMap::load(dir / "m.ot");
    CHECK(r.resolution() == 0.1);
    CHECK(leaves(r) == leaves(m));
    // octomap's own reader accepts the file.
    std::unique_ptr<octomap::AbstractOcTree> t(octomap::AbstractOcTree::read((dir / "m.ot").string()));
    REQUIRE(dynamic_cast<octomap::OcTree*>(t.get()) != nullptr);
    CHECK(t->size() == m.octree().size());
  }
  SECTION(".bt keeps every leaf's classified state") {
    m.save(dir / "m.BT");  // extension is case-insensitive
    const VoxelMap r = VoxelMap::load(dir / "m.BT");
    CHECK(r.resolution() == 0.1);
    const auto a = leaves(m), b = leaves(r);
    REQUIRE(a.size() == b.size());
    for (std::size_t i = 0; i < a.size(); ++i) {
      CHECK(std::get<0>(a[i]) == std::get<0>(b[i]));
      CHECK(std::get<3>(a[i]) == std::get<3>(b[i]));
      CHECK((std::get<4>(a[i]) > 0) == (std::get<4>(b[i]) > 0));
    }
    CHECK(r.state(V(-2.05, 3.15, 1.95)) == VoxelState::Free);
    CHECK(r.state(V(1.25, -0.35, 0.75)) == VoxelState::Occupied);
    CHECK(r.occupied_count() == 10);
    octomap::OcTree t(0.2);
    REQUIRE(t.readBinary((dir / "m.BT").string()));  // octomap's own reader accepts the file
    CHECK(t.size() == m.octree().size());
    CHECK(t.getResolution() == 0.1);
  }
  SECTION("an empty map round-trips") {
    VoxelMap(0.05).save(dir / "e.bt");
    const VoxelMap r = VoxelMap::load(dir / "e.bt");
    CHECK(r.resolution() == 0.05);
    CHECK(r.occupied_count() == 0);
    CHECK(r.bounds().empty());
  }
  SECTION("a bad extension is refused and writes nothing") {
    CHECK_THROWS_AS(m.save(dir / "m.txt"), qaview::InvalidArgument);
    CHECK_FALSE(std::filesystem::exists(dir / "m.txt"));
  }
  SECTION("an unwritable folder is an IoError") {
    CHECK_THROWS_AS(m.save(dir / "no-such-dir" / "m.bt"), qaview::IoError);
  }
}

TEST_CASE("VoxelMap refuses files that are not OcTrees", "[voxel_map]") {
  const qaview::test::TempDir dir;
  octomap::ColorOcTree color(0.05);
  color.updateNode(octomap::point3d(0.01f, 0.01f, 0.01f), true);
  REQUIRE(color.write((dir / "color.ot").string()));
  REQUIRE(color.writeBinary((dir / "color.bt").string()));
  CHECK_THROWS_WITH(VoxelMap::load(dir / "color.ot"), Contains("not an OcTree: ColorOcTree") && Contains("color.ot"));
  CHECK_THROWS_WITH(VoxelMap::load(dir / "color.bt"), Contains("not an OcTree: ColorOcTree"));
  CHECK_THROWS_AS(VoxelMap::load(dir / "color.ot"), qaview::FormatError);
}

TEST_CASE("VoxelMap refuses garbage, empty, truncated and missing files", "[voxel_map]") {
  const qaview::test::TempDir dir;
  const VoxelMap m = sample_map();
  m.save(dir / "good.bt");
  m.save(dir / "good.ot");
  const std::string bt = slurp(dir / "good.bt"), ot = slurp(dir / "good.ot");

  auto format_error = [&](const std::string& name, const std::string& contents, const std::string& what) {
    INFO(name);
    spit(dir / name, contents);
    CHECK_THROWS_AS(VoxelMap::load(dir / name), qaview::FormatError);
    CHECK_THROWS_WITH(VoxelMap::load(dir / name), Contains(name) && Contains(what));
  };
  format_error("empty.bt", "", "empty file");
  format_error("garbage.bt", "hello world\n\x01\x02\x03", "not an OctoMap file");
  format_error("truncated.bt", bt.substr(0, bt.size() - 3), "truncated");
  format_error("truncated.ot", ot.substr(0, ot.size() - 7), "truncated");
  format_error("header-only.bt", bt.substr(0, bt.find("data\n")), "no 'data' line");
  format_error("trailing.ot", ot + "xyz", "trailing bytes");
  std::string wrong_size = bt;
  wrong_size.replace(wrong_size.find("size "), 6, "size 9");
  format_error("wrong-size.bt", wrong_size, "nodes");
  std::string bad_res = ot;
  bad_res.replace(bad_res.find("res 0.1"), 7, "res -1 ");
  format_error("bad-res.ot", bad_res, "res must be");
  std::string nan_value = ot;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  nan_value.replace(nan_value.find("data\n") + 5, sizeof(float), reinterpret_cast<const char*>(&nan), sizeof(float));
  format_error("nan.ot", nan_value, "non-finite");

  const std::string header = "# Octomap OcTree binary file\nid OcTree\nsize 2\nres 0.05\ndata\n";
  format_error("childless.bt", header + std::string("\x03\x00\x00\x00", 4), "inner node without children");
  // Child 0 of the root an occupied leaf (code 01): one block of 2^45 voxels, over the limit.
  format_error("universe.bt", header + std::string("\x02\x00", 2), "more than the limit");
  CHECK_THROWS_WITH(VoxelMap::load(dir / "good.bt", 9), Contains("describes 10 occupied voxels"));
  CHECK(VoxelMap::load(dir / "good.bt", 10).occupied_count() == 10);
  CHECK(VoxelMap::load(dir / "good.ot", 10).occupied_count() == 10);
  CHECK_THROWS_WITH(VoxelMap::load(dir / "good.ot", 9), Contains("more than the limit 9"));
  // A root without children (octomap writes one for a tree emptied by deletions) is an empty map.
  spit(dir / "root-only.bt",
       "# Octomap OcTree binary file\nid OcTree\nsize 1\nres 0.05\ndata\n" + std::string(2, '\0'));
  CHECK(VoxelMap::load(dir / "root-only.bt").bounds().empty());
  // parse() reads the same bytes from memory.
  CHECK(VoxelMap::parse(bt, "mem.bt").occupied_count() == 10);
  CHECK_THROWS_WITH(VoxelMap::parse("junk", "mem.bt"), Contains("mem.bt"));

  CHECK_THROWS_AS(VoxelMap::load(dir / "missing.bt"), qaview::IoError);
  CHECK_THROWS_WITH(VoxelMap::load(dir / "missing.bt"), Contains("missing.bt"));
}

TEST_CASE("VoxelMap state queries", "[voxel_map]") {
  const VoxelMap m = sample_map();
  CHECK(m.state(V(0.05, 0.05, 0.05)) == VoxelState::Occupied);
  CHECK(m.state(V(0.01, 0.09, 0.0)) == VoxelState::Occupied);  // same voxel [0, 0.1)³
  CHECK(m.state(V(0.10, 0.05, 0.05)) == VoxelState::Unknown);  // next voxel
  CHECK(m.state(V(-2.05, 3.15, 1.95)) == VoxelState::Free);
  CHECK(m.state(V(0.85, 0.45, 0.55)) == VoxelState::Occupied);  // inside the pruned block
  CHECK(m.state(V(1e9, 0, 0)) == VoxelState::Unknown);          // outside the octree's range
  CHECK(m.state(V(std::nan(""), 0, 0)) == VoxelState::Unknown);
  VoxelMap w(0.1);
  CHECK_THROWS_AS(w.set_occupied(V(1e9, 0, 0)), qaview::InvalidArgument);
  CHECK_THROWS_AS(VoxelMap(0.0), qaview::InvalidArgument);
}

TEST_CASE("VoxelMap insert_point_cloud reports the changed voxels", "[voxel_map]") {
  // Resolution 0.1 m; the sensor sits in voxel [0, 0.1)³ and looks along +x through voxel centres.
  VoxelMap m(0.1);
  const V origin(0.05, 0.05, 0.05);

  // Point in voxel x ∈ [0.5, 0.6): voxels 0..4 become free, voxel 5 occupied.
  const VoxelUpdate first = m.insert_point_cloud({V(0.55, 0.05, 0.05)}, origin);
  CHECK(first.voxels_changed == 6);
  CHECK(first.changed.min.isApprox(V(0.0, 0.0, 0.0)));
  CHECK(first.changed.max.isApprox(V(0.6, 0.1, 0.1)));
  for (int i = 0; i < 5; ++i) CHECK(m.state(V(0.05 + 0.1 * i, 0.05, 0.05)) == VoxelState::Free);
  CHECK(m.state(V(0.55, 0.05, 0.05)) == VoxelState::Occupied);
  CHECK(m.state(V(0.65, 0.05, 0.05)) == VoxelState::Unknown);

  // The same scan again confirms every state: nothing changes.
  const VoxelUpdate again = m.insert_point_cloud({V(0.55, 0.05, 0.05)}, origin);
  CHECK(again.voxels_changed == 0);
  CHECK(again.changed.empty());

  // A point in voxel 2: after two misses its log-odds is 2·logit(0.4) = -0.811; a hit adds
  // logit(0.7) = 0.847, so it turns occupied (+0.036); voxels 0 and 1 stay free.
  const VoxelUpdate third = m.insert_point_cloud({V(0.25, 0.05, 0.05)}, origin);
  CHECK(third.voxels_changed == 1);
  CHECK(third.changed.min.isApprox(V(0.2, 0.0, 0.0)));
  CHECK(third.changed.max.isApprox(V(0.3, 0.1, 0.1)));
  CHECK(m.state(V(0.25, 0.05, 0.05)) == VoxelState::Occupied);

  // Two points along -y, one beyond the 0.5 m max range: only free space up to the range.
  const VoxelUpdate ranged = m.insert_point_cloud({V(0.05, -0.25, 0.05), V(0.05, -1.05, 0.05)}, origin, 0.5);
  // Near ray: voxels y ∈ [-0.1,0), [-0.2,-0.1) free, [-0.3,-0.2) occupied (the origin voxel is
  // already free). Far ray, cut at y = -0.45: voxels down to [-0.4,-0.3) free; [-0.3,-0.2) stays
  // occupied because end points win over free cells.
  CHECK(ranged.voxels_changed == 4);
  CHECK(ranged.changed.min.isApprox(V(0.0, -0.4, 0.0)));
  CHECK(ranged.changed.max.isApprox(V(0.1, 0.0, 0.1)));
  CHECK(m.state(V(0.05, -0.25, 0.05)) == VoxelState::Occupied);
  CHECK(m.state(V(0.05, -0.35, 0.05)) == VoxelState::Free);
  CHECK(m.state(V(0.05, -0.45, 0.05)) == VoxelState::Unknown);

  CHECK_THROWS_AS(m.insert_point_cloud({V(0, std::nan(""), 0)}, origin), qaview::InvalidArgument);
  CHECK_THROWS_AS(m.insert_point_cloud(std::vector<Eigen::Vector3d>{}, V(1e9, 0, 0)), qaview::InvalidArgument);
  CHECK(m.insert_point_cloud(std::vector<Eigen::Vector3d>{}, origin).changed.empty());
}

TEST_CASE("VoxelMap for_each_occupied expands pruned leaves", "[voxel_map]") {
  VoxelMap m(0.1);
  // A 4×4×4 block aligned with the octree (keys 32768..32771 on each axis) prunes to one leaf at
  // depth 14; two separate voxels stay at depth 16.
  std::set<std::tuple<unsigned, unsigned, unsigned>> expected;
  for (int x = 0; x < 4; ++x)
    for (int y = 0; y < 4; ++y)
      for (int z = 0; z < 4; ++z) {
        const V p(0.05 + 0.1 * x, 0.05 + 0.1 * y, 0.05 + 0.1 * z);
        m.set_occupied(p);
        const auto k = *m.key(p);
        expected.emplace(k[0], k[1], k[2]);
      }
  for (const V& p : {V(-0.05, -0.05, -0.05), V(2.35, 0.15, 0.65)}) {
    m.set_occupied(p);
    const auto k = *m.key(p);
    expected.emplace(k[0], k[1], k[2]);
  }
  m.set_occupied(V(3.05, 0.05, 0.05), false);  // free voxels are not visited
  m.octree().prune();
  unsigned min_depth = 16;
  for (auto it = m.octree().begin_leafs(); it != m.octree().end_leafs(); ++it)
    min_depth = std::min(min_depth, it.getDepth());
  REQUIRE(min_depth == 14);

  CHECK(occupied_keys(m) == expected);
  CHECK(m.occupied_count() == 66);

  // Restricted to a box: centres x ∈ {0.15, 0.25} of the block, every y and z (the box ends
  // exactly on the centre 0.25, closed), so 2 × 4 × 4 voxels, and the lone voxel at x = 2.35
  // only when the box reaches it.
  Box3 box;
  box.extend(V(0.1, -1.0, -1.0));
  box.extend(V(0.25, 1.0, 1.0));
  std::set<std::tuple<unsigned, unsigned, unsigned>> in_box;
  m.for_each_occupied_in(box, [&](const octomap::OcTreeKey& k, const V& c) {
    CHECK(c.x() >= 0.1);
    CHECK(c.x() <= 0.25 + 1e-9);
    in_box.emplace(k[0], k[1], k[2]);
  });
  CHECK(in_box.size() == 32);
  box.extend(V(2.4, 1.0, 1.0));
  std::size_t n = 0;
  m.for_each_occupied_in(box, [&](const octomap::OcTreeKey&, const V&) { ++n; });
  CHECK(n == 48 + 1);
  n = 0;
  m.for_each_occupied_in(Box3{}, [&](const octomap::OcTreeKey&, const V&) { ++n; });
  CHECK(n == 0);
  const Box3 b = m.bounds();  // includes the free voxel
  CHECK(b.min.isApprox(V(-0.1, -0.1, -0.1)));
  CHECK(b.max.isApprox(V(3.1, 0.4, 0.7)));
}

TEST_CASE("key_less orders by x, then y, then z", "[voxel_map]") {
  using K = octomap::OcTreeKey;
  CHECK(qaview::world::key_less(K(1, 9, 9), K(2, 0, 0)));
  CHECK(qaview::world::key_less(K(1, 1, 9), K(1, 2, 0)));
  CHECK(qaview::world::key_less(K(1, 1, 1), K(1, 1, 2)));
  CHECK_FALSE(qaview::world::key_less(K(1, 1, 1), K(1, 1, 1)));
}
