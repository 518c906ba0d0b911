// detail::FieldTable: fixed-point weights (2^40 of the largest), which voxels enter the table,
// the key box and the distance to the voxel centres' box.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <limits>

#include "visibility/detail/field_table.hpp"

using namespace qaview;
using visibility::detail::FieldTable;
using visibility::detail::kFixedScale;
using visibility::detail::make_field_table;
using visibility::detail::pack;

namespace {

world::WeightedVoxel voxel(unsigned x, unsigned y, unsigned z, double w) {
  return {octomap::OcTreeKey(static_cast<octomap::key_type>(x), static_cast<octomap::key_type>(y),
                             static_cast<octomap::key_type>(z)),
          w};
}

std::int64_t fixed_of(const FieldTable& f, unsigned x, unsigned y, unsigned z) {
  const std::uint32_t slot = f.table.find(pack(x, y, z));
  REQUIRE(slot != visibility::detail::KeyTable::kNone);
  return f.fixed[slot];
}

}  // namespace

TEST_CASE("the largest weight is 2^40, the others scale and round to it") {
  world::InformationField field;
  field.voxels = {voxel(10, 10, 10, 0.5), voxel(10, 10, 11, 0.25), voxel(11, 10, 10, 0.1), voxel(12, 10, 10, 0.5)};
  const FieldTable f = make_field_table(field);
  REQUIRE_FALSE(f.empty());
  CHECK(f.fixed.size() == 4);
  CHECK(f.keys.size() == 4);
  CHECK(f.scale == 0.5 / kFixedScale);
  CHECK(fixed_of(f, 10, 10, 10) == (std::int64_t{1} << 40));
  CHECK(fixed_of(f, 12, 10, 10) == (std::int64_t{1} << 40));
  CHECK(fixed_of(f, 10, 10, 11) == (std::int64_t{1} << 39));
  // 0.1 / 0.5 · 2^40 = 219902325555.2 → 219902325555.
  CHECK(fixed_of(f, 11, 10, 10) == 219902325555);
  // A score is Σ fixed · scale: the weights back within 2^-40 of the largest.
  std::int64_t sum = 0;
  for (auto x : f.fixed) sum += x;
  CHECK(std::abs(static_cast<double>(sum) * f.scale - 1.35) < 1e-12);
}

TEST_CASE("a voxel's fixed-point weight does not depend on the order of the voxels") {
  world::InformationField forward, backward;
  const double w[] = {1e-3, 0.1, 0.2, 0.3, 1.0 / 3, 0.7, 1e-9};
  for (unsigned i = 0; i < 7; ++i) forward.voxels.push_back(voxel(100 + i, 5, 5, w[i]));
  for (unsigned i = 7; i-- > 0;) backward.voxels.push_back(voxel(100 + i, 5, 5, w[i]));
  const FieldTable a = make_field_table(forward), b = make_field_table(backward);
  for (unsigned i = 0; i < 7; ++i) CHECK(fixed_of(a, 100 + i, 5, 5) == fixed_of(b, 100 + i, 5, 5));
  CHECK(a.scale == b.scale);
  CHECK(a.keys.front() == pack(100, 5, 5));
  CHECK(b.keys.front() == pack(106, 5, 5));  // keys keep the field's order
}

TEST_CASE("only positive finite weights enter the table, a repeated key keeps its first weight") {
  world::InformationField field;
  field.voxels = {voxel(1, 2, 3, 1.0),
                  voxel(4, 5, 6, 0.0),
                  voxel(7, 8, 9, -1.0),
                  voxel(9, 9, 9, std::numeric_limits<double>::quiet_NaN()),
                  voxel(8, 8, 8, std::numeric_limits<double>::infinity()),
                  voxel(2, 2, 2, 0.5),
                  voxel(2, 2, 2, 1.0)};
  const FieldTable f = make_field_table(field);
  REQUIRE(f.fixed.size() == 2);
  CHECK(f.table.find(pack(4, 5, 6)) == visibility::detail::KeyTable::kNone);
  CHECK(f.table.find(pack(7, 8, 9)) == visibility::detail::KeyTable::kNone);
  CHECK(f.table.find(pack(9, 9, 9)) == visibility::detail::KeyTable::kNone);
  CHECK(f.table.find(pack(8, 8, 8)) == visibility::detail::KeyTable::kNone);
  CHECK(fixed_of(f, 1, 2, 3) == (std::int64_t{1} << 40));
  CHECK(fixed_of(f, 2, 2, 2) == (std::int64_t{1} << 39));  // the first 0.5, not the later 1.0
  // The box spans only the voxels that entered.
  CHECK(f.lo[0] == 1);
  CHECK(f.hi[0] == 2);
  CHECK(f.lo[2] == 2);
  CHECK(f.hi[2] == 3);
}

TEST_CASE("a field without a positive weight gives an empty table") {
  world::InformationField none;
  CHECK(make_field_table(none).empty());
  CHECK(make_field_table(none).scale == 0);
  world::InformationField zeros;
  zeros.voxels = {voxel(1, 1, 1, 0.0), voxel(2, 2, 2, -3.0)};
  const FieldTable f = make_field_table(zeros);
  CHECK(f.empty());
  CHECK(f.keys.empty());
  CHECK(f.scale == 0);
}

TEST_CASE("in_box: inclusive key bounds on every axis") {
  world::InformationField field;
  field.voxels = {voxel(100, 200, 300, 1.0), voxel(102, 205, 301, 1.0)};
  const FieldTable f = make_field_table(field);
  CHECK(f.in_box(pack(100, 200, 300)));
  CHECK(f.in_box(pack(102, 205, 301)));
  CHECK(f.in_box(pack(101, 203, 300)));  // inside the box, not a field voxel
  CHECK_FALSE(f.in_box(pack(99, 200, 300)));
  CHECK_FALSE(f.in_box(pack(103, 200, 300)));
  CHECK_FALSE(f.in_box(pack(100, 206, 300)));
  CHECK_FALSE(f.in_box(pack(100, 200, 302)));
  CHECK_FALSE(f.in_box(pack(100, 199, 300)));
}

TEST_CASE("distance_to: metres to the box of the voxel centres") {
  // Keys 32768 + k at 0.1 m: voxel k's centre is at (k + 0.5) · 0.1 m.
  world::InformationField field;
  field.voxels = {voxel(32768 + 10, 32768, 32768, 1.0), voxel(32768 + 19, 32768 + 4, 32768 + 2, 1.0)};
  const FieldTable f = make_field_table(field);
  // Centres span x 1.05..1.95, y 0.05..0.45, z 0.05..0.25.
  CHECK(f.distance_to({1.5, 0.2, 0.1}, 0.1) == 0.0);
  CHECK(f.distance_to({1.05, 0.05, 0.05}, 0.1) == 0.0);
  CHECK(f.distance_to({0.05, 0.2, 0.1}, 0.1) == Approx(1.0));
  CHECK(f.distance_to({1.5, 3.45, 0.1}, 0.1) == Approx(3.0));
  CHECK(f.distance_to({2.95, 1.45, 0.25}, 0.1) == Approx(std::sqrt(2.0)));
  CHECK(f.distance_to({1.5, 0.2, 1.25}, 0.1) == Approx(1.0));
  // Another resolution scales the box.
  CHECK(f.distance_to({0.0, 0.3, 0.2}, 0.2) == Approx(2.1));  // centres x 2.1..3.9, y 0.1..0.9, z 0.1..0.5
}
