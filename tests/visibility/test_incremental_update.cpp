// detail:: incremental update geometry: azimuth spans, which viewpoints may see a changed box
// and which of their rays pass through it (supersets of the analytic answers), the update
// plan, and the net deltas of re-cast rays.
#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <numbers>
#include <random>
#include <set>
#include <vector>

#include "scenes.hpp"
#include "visibility/detail/incremental_update.hpp"

using namespace qaview;
using visibility::detail::CastUnit;
using visibility::detail::pack;
using visibility::detail::RayDelta;
using visibility::detail::UnitCaster;
using visibility::detail::ViewDelta;

namespace {

constexpr double kPi = std::numbers::pi;

world::Box3 box(Eigen::Vector3d lo, Eigen::Vector3d hi) {
  world::Box3 b;
  b.min = lo;
  b.max = hi;
  return b;
}

/// One box as the list the update functions take.
std::vector<world::Box3> one(const world::Box3& b) {
  return {b};
}

/// The ray meets the box within `range` (slab test).
bool meets(const visibility::Ray& r, const world::Box3& b, double range) {
  test::Scene s;
  s.boxes.push_back({b.min, b.max});
  const auto t = s.first_t(r, range);  // (it looks up to range + 1)
  return t && *t <= range;
}

visibility::RayHit hit_at(unsigned x) {
  visibility::RayHit h;
  h.hit = true;
  h.key = octomap::OcTreeKey(static_cast<octomap::key_type>(x), 100, 100);
  return h;
}

}  // namespace

TEST_CASE("azimuth_span: the box's centre azimuth and its corners' relative to it") {
  // A 2 m wide box 2 m ahead along +y.
  const auto a = visibility::detail::azimuth_span({0, 0, 0}, box({-1, 2, 0}, {1, 3, 1}));
  CHECK(a.centre == Approx(kPi / 2));
  CHECK(a.lo == Approx(-std::atan(0.5)));  // corner (1, 2)
  CHECK(a.hi == Approx(std::atan(0.5)));   // corner (-1, 2)
  // Behind the camera across the ±π seam: the span stays small.
  const auto b = visibility::detail::azimuth_span({0, 0, 0}, box({-3, -0.5, 0}, {-2, 0.5, 1}));
  CHECK(std::abs(b.centre) == Approx(kPi));
  CHECK(b.lo == Approx(-std::atan(0.25)));
  CHECK(b.hi == Approx(std::atan(0.25)));
}

TEST_CASE("may_see: every viewpoint with a ray into the box, never one facing away or out of range") {
  const auto cam = test::small_camera();
  const visibility::CameraRayGrid grid(cam);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> pos(-6, 6), yaw(-kPi, kPi), size(0.1, 1.5);
  std::size_t seen = 0, refused = 0;
  std::vector<visibility::Ray> rays;
  for (int trial = 0; trial < 400; ++trial) {
    const Eigen::Vector3d lo(pos(rng), pos(rng), 0.0);
    const auto b = box(lo, lo + Eigen::Vector3d(size(rng), size(rng), size(rng) + 1.0));
    const topology::Viewpoint v{1, 1, pos(rng), pos(rng), yaw(rng)};
    grid.rays(v.x, v.y, v.theta, rays);
    bool any = false;
    for (const auto& r : rays) any = any || meets(r, b, cam.max_range_m);
    const bool may = visibility::detail::may_see(v, cam, b);
    INFO("trial " << trial);
    if (any) REQUIRE(may);  // a superset of the analytic answer
    seen += any;
    refused += !may;
  }
  CHECK(seen > 20);
  CHECK(refused > 100);  // and a useful one
  // Hand cases: ahead, behind, out of range, above the box, across the ±π seam.
  const auto ahead = box({2, -0.5, 0}, {3, 0.5, 2});
  CHECK(visibility::detail::may_see({1, 1, 0, 0, 0.0}, cam, ahead));
  CHECK_FALSE(visibility::detail::may_see({1, 1, 0, 0, kPi}, cam, ahead));
  CHECK_FALSE(visibility::detail::may_see({1, 1, -7, 0, 0.0}, cam, ahead));  // 9 m > 8 m range
  CHECK(visibility::detail::may_see({1, 1, 2.5, 0, kPi / 2}, cam, ahead));   // over its footprint
  CHECK(visibility::detail::may_see({1, 1, 0, 0, 0.0}, cam, ahead));
  CHECK(visibility::detail::may_see({1, 1, 5, 0.1, -kPi + 0.1}, cam, ahead));
}

TEST_CASE("grown_for_rounding: 1 % of a voxel and 1e-6 m on every side") {
  const auto g = visibility::detail::grown_for_rounding(box({1, 2, 3}, {2, 3, 4}), 0.05);
  CHECK(g.min.x() == Approx(1 - 0.0005 - 1e-6).epsilon(1e-12));
  CHECK(g.min.z() == Approx(3 - 0.0005 - 1e-6).epsilon(1e-12));
  CHECK(g.max.y() == Approx(3 + 0.0005 + 1e-6).epsilon(1e-12));
}

TEST_CASE("plan_update: units that moved in or out go whole, units that may see the box per ray") {
  const auto cam = test::small_camera();
  const std::vector<topology::Viewpoint> views = {{1, 1, 0, 0, 0.0},    // sees the box
                                                  {2, 2, 0, 0, kPi},    // faces away
                                                  {3, 3, 9, 9, 0.0},    // was outside, now inside: moved
                                                  {4, 4, -1, 0, 0.0}};  // sees the box but lies outside the map
  const auto units = visibility::detail::make_cast_units(views, nullptr);
  const auto b = box({2, -0.5, 0}, {3, 0.5, 2});
  const std::vector<std::uint8_t> was = {1, 1, 0, 0}, now = {1, 1, 1, 0};
  const auto plan = visibility::detail::plan_update(units, views, cam, was, now, one(b), true);
  CHECK(plan.whole == std::vector<std::size_t>{2});
  CHECK(plan.per_ray == std::vector<std::size_t>{0});
  // A caster that cannot cast "before" (it reads the live map): everything that sees goes whole.
  const auto live = visibility::detail::plan_update(units, views, cam, was, now, one(b), false);
  CHECK(live.whole == std::vector<std::size_t>{0, 2});
  CHECK(live.per_ray.empty());
}

TEST_CASE("rays_through: every ray that meets the box, and few others") {
  const auto cam = test::small_camera();
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> pos(-4, 4), yaw(-kPi, kPi), size(0.1, 1.0), z(0.0, 2.0);
  for (bool panoramic : {false, true}) {
    INFO((panoramic ? "panoramic" : "default grid"));
    const UnitCaster uc(cam, panoramic);
    std::size_t checked = 0, selected = 0, total = 0;
    std::vector<visibility::Ray> rays;
    std::vector<std::uint32_t> out;
    for (int trial = 0; trial < 200; ++trial) {
      CastUnit u;
      u.panoramic = panoramic;
      u.x = pos(rng);
      u.y = pos(rng);
      u.yaw = yaw(rng);
      u.views = {0};
      u.columns = {0};
      const Eigen::Vector3d lo(pos(rng), pos(rng), z(rng));
      const auto b = box(lo, lo + Eigen::Vector3d(size(rng), size(rng), size(rng)));
      if (panoramic)
        uc.panorama()->rays(u.x, u.y, u.yaw, rays);
      else
        uc.grid().rays(u.x, u.y, u.yaw, rays);
      visibility::detail::rays_through(uc, u, one(b), out);
      REQUIRE(std::is_sorted(out.begin(), out.end()));
      const std::set<std::uint32_t> chosen(out.begin(), out.end());
      for (std::uint32_t n = 0; n < rays.size(); ++n)
        if (meets(rays[n], b, cam.max_range_m)) {
          INFO("trial " << trial << " ray " << n);
          REQUIRE(chosen.count(n) == 1);
          ++checked;
        }
      selected += out.size();
      total += rays.size();
    }
    CHECK(checked > 100);
    CHECK(selected < total / 4);  // small boxes: a small part of the rays
  }
}

TEST_CASE("rays_through several boxes: the union of the rays through each, sorted, each once") {
  const auto cam = test::small_camera();
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> pos(-4, 4), yaw(-kPi, kPi), size(0.05, 0.6), z(0.0, 2.0);
  for (bool panoramic : {false, true}) {
    INFO((panoramic ? "panoramic" : "default grid"));
    const UnitCaster uc(cam, panoramic);
    std::size_t nonempty = 0;
    for (int trial = 0; trial < 100; ++trial) {
      CastUnit u;
      u.panoramic = panoramic;
      u.x = pos(rng);
      u.y = pos(rng);
      u.yaw = yaw(rng);
      u.views = {0};
      u.columns = {0};
      std::vector<world::Box3> boxes;
      std::set<std::uint32_t> expected;
      std::vector<std::uint32_t> out;
      for (int k = 0; k < 5; ++k) {
        const Eigen::Vector3d lo(pos(rng), pos(rng), z(rng));
        boxes.push_back(box(lo, lo + Eigen::Vector3d(size(rng), size(rng), size(rng))));
        visibility::detail::rays_through(uc, u, one(boxes.back()), out);
        expected.insert(out.begin(), out.end());
      }
      boxes.push_back(world::Box3{});  // an empty box adds nothing
      visibility::detail::rays_through(uc, u, boxes, out);
      REQUIRE(std::vector<std::uint32_t>(expected.begin(), expected.end()) == out);
      nonempty += !out.empty();
    }
    CHECK(nonempty > 20);
  }
}

TEST_CASE("plan_update over several boxes: a view that sees any of them, none that sees only their hull") {
  const auto cam = test::small_camera();
  // Two small boxes 59° to the left and right of +x; view 1 looks along +x between them (at
  // their hull only: its field of view is ±48.5°), view 2 at the left one.
  const std::vector<topology::Viewpoint> views = {{1, 1, 0, 0, 0.0}, {2, 2, 0, 0, std::atan2(5.1, 3.1)}};
  const auto units = visibility::detail::make_cast_units(views, nullptr);
  const std::vector<world::Box3> boxes = {box({3, -5.2, 0}, {3.2, -5, 2}), box({3, 5, 0}, {3.2, 5.2, 2})};
  const std::vector<std::uint8_t> inside = {1, 1};
  for (const auto& b : boxes) CHECK_FALSE(visibility::detail::may_see(views[0], cam, b));
  CHECK(visibility::detail::may_see(views[0], cam, visibility::detail::bounding_box(boxes)));
  const auto plan = visibility::detail::plan_update(units, views, cam, inside, inside, boxes, true);
  REQUIRE(plan.per_ray.size() == 1);
  CHECK(views[units[plan.per_ray[0]].views[0]].id == 2);
  CHECK(plan.whole.empty());
}

TEST_CASE("rays_through over the box: every column, only the rows that look down far enough") {
  const auto cam = test::small_camera();
  const UnitCaster uc(cam, false);
  CastUnit u;
  u.x = 0.5;
  u.y = 0.5;
  u.views = {0};
  std::vector<std::uint32_t> out;
  // From 1.31 m over a 1 m box 1 m high: the top's far corner is 23.7° down.
  visibility::detail::rays_through(uc, u, one(box({0, 0, 0}, {1, 1, 1})), out);
  std::set<int> columns, rows;
  for (auto n : out) {
    columns.insert(uc.grid().cells()[n].x());
    rows.insert(uc.grid().cells()[n].y());
    CHECK(uc.grid().offsets()[n].y() < -std::atan2(0.31, std::sqrt(0.5)) + 1e-3);
  }
  CHECK(columns.size() == static_cast<std::size_t>(cam.rays_h));
  CHECK(rows.size() < static_cast<std::size_t>(cam.rays_v));
  CHECK(out.size() == columns.size() * rows.size());
  // A box entirely below the field of view (39.5° down at most): no ray.
  visibility::detail::rays_through(uc, u, one(box({0, 0, 0}, {1, 1, 0.2})), out);
  CHECK(out.empty());
}

TEST_CASE("net_deltas: −1 for a voxel a ray left, +1 for one it reached, summed per voxel") {
  CastUnit u;
  u.views = {4};
  RayDelta d;
  d.rays = {0, 1, 2, 3, 4, 5};
  // ray 0: 10 → 11; ray 1: 10 → 11; ray 2: unchanged 12; ray 3: none → 13; ray 4: 13 → none;
  // ray 5: 14 → 10.
  d.before = {hit_at(10), hit_at(10), hit_at(12), {}, hit_at(13), hit_at(14)};
  d.after = {hit_at(11), hit_at(11), hit_at(12), hit_at(13), {}, hit_at(10)};
  const auto nets = visibility::detail::net_deltas(u, d, nullptr);
  REQUIRE(nets.size() == 1);
  CHECK(nets[0].view == 4);
  REQUIRE(nets[0].net.size() == 3);  // 13 nets to 0 and is left out
  CHECK(nets[0].net[0].key == pack(hit_at(10).key));
  CHECK(nets[0].net[0].change == -1);
  CHECK(nets[0].net[1].key == pack(hit_at(11).key));
  CHECK(nets[0].net[1].change == 2);
  CHECK(nets[0].net[2].key == pack(hit_at(14).key));
  CHECK(nets[0].net[2].change == -1);
  // Nothing changed: no entry for the view.
  d.after = d.before;
  CHECK(visibility::detail::net_deltas(u, d, nullptr).empty());
}

TEST_CASE("net_deltas of a panorama: each view counts only the rays of its window") {
  const UnitCaster uc(test::small_camera(), true);
  const auto& pano = *uc.panorama();
  CastUnit u;
  u.panoramic = true;
  u.views = {0, 1};
  u.columns = {0, pano.columns() / 2};
  // One ray in column 0 (view 0's window only) and one in the opposite column (view 1's only).
  RayDelta d;
  for (std::uint32_t n = 0; n < pano.size(); ++n) {
    const int c = pano.cells()[n].x();
    if (c == 0 && d.rays.empty()) d.rays.push_back(n);
  }
  for (std::uint32_t n = 0; n < pano.size(); ++n)
    if (pano.cells()[n].x() == pano.columns() / 2) {
      d.rays.push_back(n);
      break;
    }
  REQUIRE(d.rays.size() == 2);
  d.before = {hit_at(1), hit_at(2)};
  d.after = {hit_at(3), hit_at(2)};  // only the column-0 ray changed
  auto nets = visibility::detail::net_deltas(u, d, &pano);
  REQUIRE(nets.size() == 1);
  CHECK(nets[0].view == 0);
  REQUIRE(nets[0].net.size() == 2);
  CHECK(nets[0].net[0].change == -1);
  CHECK(nets[0].net[1].change == 1);
  d.after = {hit_at(1), hit_at(5)};  // only the opposite ray changed
  nets = visibility::detail::net_deltas(u, d, &pano);
  REQUIRE(nets.size() == 1);
  CHECK(nets[0].view == 1);
}

TEST_CASE("HitRecord: a hit relative to the origin voxel decodes exactly, with its reach, and no hit is unbounded") {
  octomap::OcTree tree(0.1);
  const Eigen::Vector3d o(0.07, -0.02, 1.05);
  const visibility::detail::HitRecord record(tree, o);
  const octomap::OcTreeKey ko = tree.coordToKey(o.x(), o.y(), o.z());
  const int m = visibility::detail::HitRecord::kMaxOffset;
  for (const auto& d : std::vector<std::array<int, 3>>{{0, 0, 0}, {30, -4, 2}, {-m, m, -m}, {m, -m, m}, {1, 1, -1}}) {
    visibility::RayHit h;
    h.hit = true;
    h.key =
        octomap::OcTreeKey(static_cast<octomap::key_type>(ko[0] + d[0]), static_cast<octomap::key_type>(ko[1] + d[1]),
                           static_cast<octomap::key_type>(ko[2] + d[2]));
    INFO("offset " << d[0] << " " << d[1] << " " << d[2]);
    const std::uint32_t c = record.encode(h);
    CHECK(c != visibility::detail::HitRecord::kNoHit);
    const visibility::RayHit back = record.decode(c);
    CHECK(back.hit);
    CHECK(back.key == h.key);
    Eigen::Vector3d centre;  // in double (octomap's keyToCoord rounds to float)
    for (int a = 0; a < 3; ++a) centre[a] = (int(h.key[a]) - 32768 + 0.5) * 0.1;
    CHECK(record.reach_m(c) == Approx((centre - o).norm()).epsilon(1e-12));
  }
  const visibility::RayHit none;
  CHECK(record.encode(none) == visibility::detail::HitRecord::kNoHit);
  CHECK_FALSE(record.decode(visibility::detail::HitRecord::kNoHit).hit);
  CHECK(std::isinf(record.reach_m(visibility::detail::HitRecord::kNoHit)));
  // A camera's range fits when its hits lie within the offsets.
  CHECK(visibility::detail::HitRecord::fits(4.5, 0.05));
  CHECK(visibility::detail::HitRecord::fits(50.0, 0.1));
  CHECK_FALSE(visibility::detail::HitRecord::fits(50.0, 0.05));
}

TEST_CASE("rays_through with recorded hits: a ray blocked before the box is skipped, one that hits it is kept") {
  const auto cam = test::small_camera();
  const UnitCaster uc(cam, false);
  CastUnit u;
  u.views = {0};
  octomap::OcTree tree(0.1);
  const double slack = std::sqrt(3.0) * 0.1;
  // The flipped voxel 3.0..3.1 m ahead at the camera's height, grown by a voxel.
  const Eigen::Vector3d o = uc.origin(u).cast<double>();
  const double h = o.z();
  const auto flipped = box({2.9, -0.15, h - 0.15}, {3.2, 0.15, h + 0.15});
  std::vector<std::uint32_t> geometric, out;
  visibility::detail::rays_through(uc, u, one(flipped), geometric);
  REQUIRE_FALSE(geometric.empty());
  const std::size_t n = uc.grid().cells().size();
  const visibility::detail::HitRecord record(tree, o);
  // The code of a hit on the voxel containing the point x metres straight ahead.
  const auto hit_ahead = [&](double x) {
    visibility::RayHit hit;
    hit.hit = true;
    hit.key = tree.coordToKey(o.x() + x, o.y(), o.z());
    return record.encode(hit);
  };
  const auto with_hits = [&](std::uint32_t code) {
    const std::vector<std::uint32_t> hits(n, code);
    visibility::detail::rays_through(uc, u, one(flipped), out, {hits, &record, slack, {}});
    return out;
  };
  // A wall 1 m ahead stops every ray: none reaches the box.
  CHECK(with_hits(hit_ahead(1.0)).empty());
  // Short of the box's near face (2.9 m) by more than the slack: still none.
  CHECK(with_hits(hit_ahead(2.9 - slack - 0.15)).empty());
  // Their hit is the flipped voxel itself (3.0..3.1 m ahead): every ray through the box.
  CHECK(with_hits(hit_ahead(3.05)) == geometric);
  // No hit: every ray through the box.
  CHECK(with_hits(visibility::detail::HitRecord::kNoHit) == geometric);
  // Mixed: only the rays whose hit lies beyond the box's near side.
  std::vector<std::uint32_t> hits(n, hit_ahead(1.0));
  for (std::size_t k = 0; k < geometric.size(); k += 2) hits[geometric[k]] = hit_ahead(5.0);
  visibility::detail::rays_through(uc, u, one(flipped), out, {hits, &record, slack, {}});
  REQUIRE(out.size() == (geometric.size() + 1) / 2);
  for (std::size_t k = 0; k < out.size(); ++k) CHECK(out[k] == geometric[2 * k]);
  // A sparse record of every third ray of the set (its entries in ray order, the same mixed
  // hits): only those rays can be kept, each with its entry.
  std::vector<std::uint32_t> recorded_rays, sparse_hits, slots;
  for (std::uint32_t r = 0; r < n; r += 3) {
    recorded_rays.push_back(r);
    sparse_hits.push_back(hits[r]);
  }
  visibility::detail::ThroughScratch scratch;
  visibility::detail::rays_through(uc, u, one(flipped), out, {sparse_hits, &record, slack, recorded_rays}, &scratch,
                                   &slots);
  std::vector<std::uint32_t> expected;
  for (std::size_t k = 0; k < geometric.size(); k += 2)
    if (geometric[k] % 3 == 0) expected.push_back(geometric[k]);
  REQUIRE_FALSE(expected.empty());
  CHECK(out == expected);
  REQUIRE(slots.size() == out.size());
  for (std::size_t k = 0; k < out.size(); ++k) CHECK(recorded_rays[slots[k]] == out[k]);
}
