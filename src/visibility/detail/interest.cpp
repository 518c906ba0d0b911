#include "visibility/detail/interest.hpp"

#include <algorithm>
#include <cmath>

namespace qaview::visibility::detail {

Interest::Interest(std::span<const world::Box3> boxes, const octomap::OcTree& tree) {
  const double res = tree.getResolution();
  for (const world::Box3& b : boxes) {
    world::Box3 g = b;
    g.min.array() -= res;
    g.max.array() += res;
    grown_.push_back(g);
    KeyBox k;  // empty unless some voxel centre lies in the box
    if (const auto keys = world::keys_with_centres_in(b, res))
      for (int a = 0; a < 3; ++a) k.lo[a] = keys->lo[a], k.hi[a] = keys->hi[a];
    keys_.push_back(k);
  }
}

double Interest::exit_distance(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double range) const noexcept {
  double exit = -1;
  for (const world::Box3& b : grown_) {
    double t0 = 0, t1 = range;
    bool miss = false;
    for (int a = 0; a < 3 && !miss; ++a) {
      if (d[a] == 0) {
        miss = o[a] < b.min[a] || o[a] > b.max[a];
        continue;
      }
      double ta = (b.min[a] - o[a]) / d[a], tb = (b.max[a] - o[a]) / d[a];
      if (ta > tb) std::swap(ta, tb);
      t0 = std::max(t0, ta);
      t1 = std::min(t1, tb);
      miss = t0 > t1;
    }
    if (!miss) exit = std::max(exit, t1);
  }
  return exit;
}

UnitInterest unit_interest(const UnitCaster& caster, const CastUnit& u, const Interest& interest, double resolution,
                           InterestScratch& s) {
  UnitInterest out;
  rays_through(caster, u, interest.grown(), s.candidates, {}, &s.through);
  caster.directions(u, s.candidates, s.dirs);
  const Eigen::Vector3d o = caster.origin(u).cast<double>();
  const double range = caster.max_range_m();
  for (std::size_t i = 0; i < s.candidates.size(); ++i) {
    const Eigen::Vector3d d = s.dirs[i].cast<double>().normalized();
    const double exit = interest.exit_distance(o, d, range);
    if (exit < 0) continue;
    out.rays.push_back(s.candidates[i]);
    out.bounds.extend(o);
    out.bounds.extend(Eigen::Vector3d(o + exit * d));
  }
  if (!out.bounds.empty()) {
    out.bounds.min.array() -= resolution;
    out.bounds.max.array() += resolution;
  }
  return out;
}

void keep_interest_hits(std::span<RayHit> hits, const Interest& interest) noexcept {
  if (!interest.restricts()) return;
  for (RayHit& h : hits)
    if (h.hit && !interest.contains(pack(h.key))) h = RayHit{};
}

}  // namespace qaview::visibility::detail
