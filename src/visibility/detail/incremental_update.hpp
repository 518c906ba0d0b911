#pragma once
// The geometry of an incremental index update (private): after the map changed inside a few
// boxes, which viewpoints may see a box, which of their rays pass through one, and the net change
// of their ray counts from those rays cast before and after the change.
//
// Every test is conservative (a superset): re-casting a viewpoint or a ray that misses the box
// changes nothing, so the updated index equals a full rebuild.

#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "qaview/topology/topological_map.hpp"
#include "qaview/visibility/camera_rays.hpp"
#include "qaview/visibility/ray_caster.hpp"
#include "qaview/world/camera.hpp"
#include "qaview/world/voxel_map.hpp"
#include "visibility/detail/cast_units.hpp"
#include "visibility/detail/hit_record.hpp"
#include "visibility/detail/visibility_index.hpp"

namespace qaview::visibility::detail {

/// The azimuths under which a box's footprint is seen from `o` (outside it): the centre's, and
/// the corners' relative to it (lo <= 0 <= hi), radians.
struct AzimuthSpan {
  double centre, lo, hi;
};
AzimuthSpan azimuth_span(const Eigen::Vector3d& o, const world::Box3& box) noexcept;

/// Whether any ray of viewpoint `v` (any direction of its horizontal field of view, any pitch,
/// within the range) can pass through `box` (map frame, metres).
bool may_see(const topology::Viewpoint& v, const world::CameraParameters& camera, const world::Box3& box) noexcept;

/// `changed` (voxel bounds) grown by 1 % of a voxel + 1e-6 m on every side, for rounding: a ray's
/// first hit can change only where the ray meets a flipped voxel's closed box (every face that
/// appeared or vanished lies on its boundary).
world::Box3 grown_for_rounding(const world::Box3& changed, double resolution) noexcept;

/// Which units an update re-casts: whole (from scratch) or only their rays through the box.
struct UpdatePlan {
  std::vector<std::size_t> whole;    ///< indices of units
  std::vector<std::size_t> per_ray;  ///< indices of units
};

/// The smallest box holding all non-empty `boxes` (empty for none).
world::Box3 bounding_box(std::span<const world::Box3> boxes) noexcept;

/// A unit goes whole when one of its viewpoints moved into or out of the map's bounds
/// (`was_inside` vs `inside`), or when one may see one of `boxes` and `per_ray_possible` is false
/// (the caster reads the live map: it cannot cast "before"); else per ray when one may see one.
/// With `unit_bounds` (one per unit, see UnitInterest::bounds), a unit sees only the boxes that
/// meet its bounds.
UpdatePlan plan_update(const std::vector<CastUnit>& units, const std::vector<topology::Viewpoint>& views,
                       const world::CameraParameters& camera, const std::vector<std::uint8_t>& was_inside,
                       const std::vector<std::uint8_t>& inside, std::span<const world::Box3> boxes,
                       bool per_ray_possible, std::span<const world::Box3> unit_bounds = {});

/// Which rays can still be affected by a change, given each ray's recorded first hit: ray n is
/// kept only when the nearest point of a box it may pass through lies within the reach of its hit
/// (HitRecord::reach_m) + slack metres of the origin (slack >= a voxel's half diagonal keeps it
/// exact). An empty `hits` keeps every ray.
/// With `rays` (sorted ray indices, one per entry of `hits`: a sparse record), only those rays
/// are kept at all.
struct ReachFilter {
  std::span<const std::uint32_t> hits;  ///< HitRecord codes: per ray of the set, or per entry of `rays`
  const HitRecord* record = nullptr;    ///< decodes `hits`; required when `hits` is not empty
  double slack = 0;                     ///< metres
  std::span<const std::uint32_t> rays;  ///< empty: `hits` is dense (ray order)
};

/// Per-thread scratch space of rays_through (reused across calls to avoid a pass over every ray).
struct ThroughScratch {
  std::vector<float> nearest;         // per (column, row): distance to the nearest box admitting it
  std::vector<std::uint32_t> marked;  // the (column, row) cells set in `nearest`
  std::vector<std::uint32_t> col_ok, row_ok;
  std::vector<std::uint64_t> kept;  // bits by ray index
  std::vector<float> ray_nearest;   // per ray index, for a sparse filter: `nearest` of its cell
};

/// Indices of the rays of a ray set (per-column/row `angles`, yaws relative to `yaw0`) from
/// `origin` that can pass through one of `boxes` within `max_range_m`: for each box, those whose
/// column lies within its azimuth interval and whose row within its elevation interval (a
/// superset); with `filter`, of those only the rays whose reach extends to such a box; sorted,
/// each once. With a sparse filter, `slots` (if given) receives each kept ray's entry in it.
void rays_through(const Eigen::Vector3d& origin, double yaw0, const RayAngles& angles, double max_range_m,
                  std::span<const world::Box3> boxes, std::vector<std::uint32_t>& out, const ReachFilter& filter,
                  ThroughScratch& scratch, std::vector<std::uint32_t>* slots = nullptr);

/// The same for the ray set of unit `u` as `caster` casts it (up to the camera's range).
void rays_through(const UnitCaster& caster, const CastUnit& u, std::span<const world::Box3> boxes,
                  std::vector<std::uint32_t>& out, const ReachFilter& filter = {}, ThroughScratch* scratch = nullptr,
                  std::vector<std::uint32_t>* slots = nullptr);

/// The per-ray part of an update of one unit: the selected rays (indices into its ray set) and
/// their hits before (as recorded, or cast) and after the change.
struct RayDelta {
  std::vector<std::uint32_t> rays;
  std::vector<std::uint32_t> slots;  ///< where each ray's hit is recorded (a sparse record's entries)
  std::vector<RayHit> before, after;
};

/// The net change of ray counts per voxel for each view of unit `u` from its re-cast rays
/// (views without a change left out). `pano` is needed when `u` is panoramic.
std::vector<ViewDelta> net_deltas(const CastUnit& u, const RayDelta& d, const PanoramicRayGrid* pano);

}  // namespace qaview::visibility::detail
