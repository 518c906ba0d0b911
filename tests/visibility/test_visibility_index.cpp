// detail::VisibilityIndex: ray counts from hits, ids in key order, lists sorted by id, merging
// net deltas (exact, refusing a negative count), sparse sums over a field's id window.
#include <catch2/catch.hpp>

#include <cstdint>
#include <map>
#include <random>
#include <vector>

#include "visibility/detail/visibility_index.hpp"

using namespace qaview;
using visibility::detail::count_keys;
using visibility::detail::FieldTable;
using visibility::detail::KeyCounts;
using visibility::detail::KeyDelta;
using visibility::detail::KeyTable;
using visibility::detail::pack;
using visibility::detail::PackedKey;
using visibility::detail::ViewDelta;
using visibility::detail::ViewKeyCounts;
using visibility::detail::VisibilityIndex;

namespace {

KeyCounts counts_of(std::vector<PackedKey> keys, std::vector<std::uint32_t> counts) {
  return {std::move(keys), std::move(counts)};
}

FieldTable field_of(const std::vector<std::pair<PackedKey, double>>& weights) {
  world::InformationField f;
  for (const auto& [p, w] : weights) f.voxels.push_back({visibility::detail::unpack(p), w});
  return visibility::detail::make_field_table(f);
}

}  // namespace

TEST_CASE("count_keys: sorted distinct keys with the number of repetitions of each") {
  for (std::size_t n : {std::size_t{10}, std::size_t{5000}}) {  // below and above the radix sort's cut-off
    INFO(n << " hits");
    std::mt19937 rng(7);
    std::uniform_int_distribution<unsigned> d(0, 40);
    std::vector<PackedKey> hits;
    std::vector<std::uint32_t> expected(41 * 41, 0);
    for (std::size_t i = 0; i < n; ++i) {
      const unsigned x = d(rng), z = d(rng);
      hits.push_back(pack(30000 + x, 30000, 30000 + z));
      ++expected[x * 41 + z];
    }
    std::vector<PackedKey> tmp;
    KeyCounts out;
    out.keys = {1, 2, 3};  // replaced, not appended to
    count_keys(hits, tmp, out);
    REQUIRE(out.keys.size() == out.counts.size());
    std::size_t total = 0;
    for (std::size_t i = 0; i < out.keys.size(); ++i) {
      if (i > 0) REQUIRE(out.keys[i - 1] < out.keys[i]);
      const auto k = visibility::detail::unpack(out.keys[i]);
      CHECK(out.counts[i] == expected[(k[0] - 30000u) * 41 + (k[2] - 30000u)]);
      total += out.counts[i];
    }
    CHECK(total == n);
  }
}

TEST_CASE("ids follow key order, new ones after the existing") {
  VisibilityIndex index;
  index.reset(2, 4);
  std::vector<PackedKey> first = {pack(5, 0, 0), pack(1, 0, 0), pack(5, 0, 0), pack(3, 0, 0)};
  index.add_ids(first);
  CHECK(first == std::vector<PackedKey>{pack(1, 0, 0), pack(3, 0, 0), pack(5, 0, 0)});  // sorted, de-duplicated
  CHECK(index.voxels() == 3);
  CHECK(index.id(pack(1, 0, 0)) == 0);
  CHECK(index.id(pack(3, 0, 0)) == 1);
  CHECK(index.id(pack(5, 0, 0)) == 2);
  CHECK(index.id(pack(2, 0, 0)) == KeyTable::kNone);
  std::vector<PackedKey> second = {pack(4, 0, 0), pack(2, 0, 0)};
  index.add_ids(second);
  CHECK(index.id(pack(2, 0, 0)) == 3);
  CHECK(index.id(pack(4, 0, 0)) == 4);
  CHECK(index.voxels() == 5);
  // add_missing_ids skips the keys that have one.
  index.add_missing_ids(
      std::vector<ViewKeyCounts>{{0, counts_of({pack(0, 0, 0), pack(3, 0, 0), pack(9, 0, 0)}, {1, 1, 1})},
                                 {1, counts_of({pack(2, 0, 0), pack(8, 0, 0)}, {1, 1})}});
  CHECK(index.voxels() == 8);
  CHECK(index.id(pack(3, 0, 0)) == 1);
  CHECK(index.id(pack(0, 0, 0)) == 5);
  CHECK(index.id(pack(8, 0, 0)) == 6);
  CHECK(index.id(pack(9, 0, 0)) == 7);
  // From net deltas only the voxels a view gains get one.
  std::vector<std::vector<ViewDelta>> nets(1);
  nets[0].push_back({0, {{pack(20, 0, 0), -1}, {pack(21, 0, 0), 2}, {pack(1, 0, 0), 1}}});
  index.add_missing_ids(nets);
  CHECK(index.voxels() == 9);
  CHECK(index.id(pack(20, 0, 0)) == KeyTable::kNone);
  CHECK(index.id(pack(21, 0, 0)) == 8);
  // reset forgets everything.
  index.reset(3, 0);
  CHECK(index.voxels() == 0);
  CHECK(index.viewpoints() == 3);
  CHECK(index.entries() == 0);
  CHECK(index.id(pack(1, 0, 0)) == KeyTable::kNone);
}

TEST_CASE("store: a view's list is sorted by id with its ray counts alongside") {
  VisibilityIndex index;
  index.reset(2, 0);
  std::vector<PackedKey> a = {pack(5, 0, 0), pack(10, 0, 0)};
  index.add_ids(a);  // 5 → 0, 10 → 1
  std::vector<PackedKey> b = {pack(7, 0, 0)};
  index.add_ids(b);  // 7 → 2: key order is no longer id order
  index.store(0, counts_of({pack(5, 0, 0), pack(7, 0, 0), pack(10, 0, 0)}, {3, 1, 2}));
  CHECK(index.ids(0) == std::vector<std::uint32_t>{0, 1, 2});
  CHECK(index.counts(0) == std::vector<std::uint32_t>{3, 2, 1});
  CHECK(index.keys(0) == std::vector<PackedKey>{pack(5, 0, 0), pack(7, 0, 0), pack(10, 0, 0)});
  CHECK(index.ids(1).empty());
  CHECK(index.entries() == 3);
  index.store(1, counts_of({pack(7, 0, 0)}, {4}));
  CHECK(index.entries() == 4);
  // store replaces.
  index.store(0, counts_of({pack(10, 0, 0)}, {9}));
  CHECK(index.ids(0) == std::vector<std::uint32_t>{1});
  CHECK(index.counts(0) == std::vector<std::uint32_t>{9});
  CHECK(index.entries() == 2);
  index.clear(1);
  CHECK(index.ids(1).empty());
  CHECK(index.counts(1).empty());
  CHECK(index.entries() == 1);
}

TEST_CASE("merge: net deltas change ray counts, a voxel at 0 leaves, a new one enters in id order") {
  VisibilityIndex index;
  index.reset(1, 0);
  std::vector<PackedKey> keys = {pack(1, 0, 0), pack(2, 0, 0), pack(3, 0, 0), pack(4, 0, 0)};
  index.add_ids(keys);
  index.store(0, counts_of({pack(1, 0, 0), pack(3, 0, 0), pack(4, 0, 0)}, {2, 5, 1}));
  // 1: −2 (leaves), 2: +3 (enters), 3: −1, 4 untouched.
  REQUIRE(index.merge(0, {{pack(3, 0, 0), -1}, {pack(1, 0, 0), -2}, {pack(2, 0, 0), 3}}));
  CHECK(index.ids(0) == std::vector<std::uint32_t>{1, 2, 3});
  CHECK(index.counts(0) == std::vector<std::uint32_t>{3, 4, 1});
  // A delta that would make a count negative is refused and changes nothing.
  CHECK_FALSE(index.merge(0, {{pack(2, 0, 0), 1}, {pack(4, 0, 0), -2}}));
  CHECK(index.ids(0) == std::vector<std::uint32_t>{1, 2, 3});
  CHECK(index.counts(0) == std::vector<std::uint32_t>{3, 4, 1});
  // Removing a voxel the view does not list is refused too.
  CHECK_FALSE(index.merge(0, {{pack(1, 0, 0), -1}}));
  CHECK(index.entries() == 3);
}

TEST_CASE("merge equals storing the re-counted hits") {
  // Random lists and random single-ray changes: merging the net deltas gives the counts of the
  // changed hits, as a fresh store would.
  std::mt19937 rng(11);
  std::uniform_int_distribution<unsigned> key(0, 60), ray(0, 199);
  std::vector<PackedKey> hits(200);
  for (auto& h : hits) h = pack(key(rng), 1, 1);
  VisibilityIndex merged, fresh;
  merged.reset(1, 0);
  fresh.reset(1, 0);
  std::vector<PackedKey> all;
  for (unsigned k = 0; k <= 60; ++k) all.push_back(pack(k, 1, 1));
  auto all2 = all;
  merged.add_ids(all);
  fresh.add_ids(all2);
  std::vector<PackedKey> tmp, work = hits;
  KeyCounts kc;
  count_keys(work, tmp, kc);
  merged.store(0, kc);
  for (int round = 0; round < 20; ++round) {
    std::map<PackedKey, long> net;
    for (int c = 0; c < 15; ++c) {
      const unsigned r = ray(rng);
      const PackedKey now = pack(key(rng), 1, 1);
      --net[hits[r]];
      ++net[now];
      hits[r] = now;
    }
    std::vector<KeyDelta> deltas;
    for (const auto& [p, n] : net)
      if (n != 0) deltas.push_back({p, n});
    REQUIRE(merged.merge(0, deltas));
    work = hits;
    count_keys(work, tmp, kc);
    fresh.store(0, kc);
    REQUIRE(merged.ids(0) == fresh.ids(0));
    REQUIRE(merged.counts(0) == fresh.counts(0));
  }
}

TEST_CASE("weights and sums: the field's weights over its id window, summed per view") {
  VisibilityIndex index;
  index.reset(4, 0);
  std::vector<PackedKey> keys;
  for (unsigned k = 0; k < 10; ++k) keys.push_back(pack(100 + k, 0, 0));
  index.add_ids(keys);  // key 100 + k → id k
  // Field: ids 3 (weight 1), 5 (0.5), 7 (a tiny weight that rounds to 0), and a voxel the
  // index does not know.
  const FieldTable f =
      field_of({{pack(105, 0, 0), 0.5}, {pack(103, 0, 0), 1.0}, {pack(107, 0, 0), 1e-15}, {pack(500, 0, 0), 1.0}});
  const auto w = index.weights(f);
  REQUIRE_FALSE(w.empty());
  CHECK(w.lo == 3);
  CHECK(w.hi == 7);
  CHECK(w.w == std::vector<std::int64_t>{std::int64_t{1} << 40, -1, std::int64_t{1} << 39, -1, 0});
  // View 0 sees ids 0, 3, 4, 5, 9: the weights of 3 and 5 (4 is a gap of the window).
  index.store(0, counts_of({pack(100, 0, 0), pack(103, 0, 0), pack(104, 0, 0), pack(105, 0, 0), pack(109, 0, 0)},
                           {1, 1, 1, 1, 1}));
  const auto s0 = index.sum(0, w);
  CHECK(s0.sum == (std::int64_t{1} << 40) + (std::int64_t{1} << 39));
  CHECK(s0.voxels == 2);
  // View 1 sees only voxels outside the window.
  index.store(1, counts_of({pack(100, 0, 0), pack(102, 0, 0), pack(108, 0, 0)}, {7, 7, 7}));
  CHECK(index.sum(1, w).sum == 0);
  CHECK(index.sum(1, w).voxels == 0);
  // View 2 sees the zero weight: a visible voxel with P > 0 that adds nothing.
  index.store(2, counts_of({pack(106, 0, 0), pack(107, 0, 0)}, {1, 1}));
  CHECK(index.sum(2, w).sum == 0);
  CHECK(index.sum(2, w).voxels == 1);
  // View 3 sees nothing.
  CHECK(index.sum(3, w).voxels == 0);
  // A field the index knows nothing of.
  CHECK(index.weights(field_of({{pack(900, 0, 0), 1.0}})).empty());
}

TEST_CASE("memory_bytes counts the lists by capacity") {
  VisibilityIndex index;
  index.reset(2, 0);
  const std::size_t empty = index.memory_bytes();
  CHECK(empty > 0);
  std::vector<PackedKey> keys = {pack(1, 0, 0), pack(2, 0, 0)};
  index.add_ids(keys);
  const std::size_t with_ids = index.memory_bytes();
  CHECK(with_ids > empty);
  index.store(0, counts_of({pack(1, 0, 0), pack(2, 0, 0)}, {1, 1}));
  CHECK(index.memory_bytes() >= with_ids + 4 * sizeof(std::uint32_t));
}
