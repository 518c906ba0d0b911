#pragma once
// Units of casting (private): the viewpoints grouped by the ray set they share, and casting them.
//
// With the default grid every viewpoint casts its own rays. In panoramic mode the viewpoints of
// a place share one panorama: each uses the columns within ±half_width of its own centre column.
// A viewpoint off its place's position or column lattice is cast on its own, with the default grid.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "qaview/topology/topological_map.hpp"
#include "qaview/visibility/camera_rays.hpp"
#include "qaview/visibility/ray_caster.hpp"
#include "qaview/world/camera.hpp"
#include "visibility/detail/key_table.hpp"
#include "visibility/detail/visibility_index.hpp"

namespace qaview::visibility::detail {

/// One viewpoint, or one place's panorama shared by several viewpoints.
struct CastUnit {
  bool panoramic = false;          ///< casts the panorama (else the default grid)
  double x = 0, y = 0;             ///< camera position, map frame, metres
  double yaw = 0;                  ///< the default grid's yaw, or the panorama's column 0 azimuth, radians
  std::vector<std::size_t> views;  ///< indices into the viewpoints
  std::vector<int> columns;        ///< panoramic: centre column of each view
};

/// The units of `views`, in the order of their first viewpoint: one per viewpoint when `pano`
/// is null; else one panorama per place (at its first viewpoint's position, column 0 at its
/// yaw) and a unit of its own for each viewpoint off that position or column lattice.
std::vector<CastUnit> make_cast_units(const std::vector<topology::Viewpoint>& views, const PanoramicRayGrid* pano);

/// Whether panorama column `column` lies within the window of view k of panoramic unit `u`.
bool in_window(const CastUnit& u, std::size_t k, int column, const PanoramicRayGrid& pano) noexcept;

/// Yaw offset (from the unit's yaw) of each column of a ray set, and pitch of each row, radians;
/// which ray lies at each (column, row).
struct RayAngles {
  static constexpr std::uint32_t kNoRay = ~std::uint32_t{0};
  std::vector<double> column_yaw, row_pitch;
  std::vector<std::uint32_t> ray_at;  ///< column * rows + row → the ray's index, or kNoRay
  /// The columns in ascending yaw and the rows in ascending pitch, with their angles (for
  /// finding the columns or rows within an interval by binary search).
  std::vector<std::uint32_t> columns_by_yaw, rows_by_pitch;
  std::vector<double> sorted_yaw, sorted_tan_pitch;
  RayAngles() = default;
  /// From a ray set's per-ray offsets (yaw, pitch) and cells (column, row).
  RayAngles(const std::vector<Eigen::Vector2d>& offsets, const std::vector<Eigen::Vector2i>& cells);
};

/// Per-thread buffers of casting: ray directions, hits, and the hit keys per view.
struct CastBuffers {
  std::vector<Eigen::Vector3f> dirs, sub_dirs;
  std::vector<RayHit> hits, sub_hits;
  std::vector<std::vector<PackedKey>> by_column;
  std::vector<PackedKey> keys, tmp;
  SeenSet seen;
};

/// The ray sets of the units (the camera's default grid, and the panorama in panoramic mode)
/// and casting them with a RayCaster.
class UnitCaster {
public:
  /// Throws InvalidArgument naming the field for invalid camera parameters.
  UnitCaster(const world::CameraParameters& camera, bool panoramic);

  const CameraRayGrid& grid() const noexcept { return grid_; }
  /// The panorama, null unless panoramic.
  const PanoramicRayGrid* panorama() const noexcept { return pano_ ? &*pano_ : nullptr; }
  /// The units of `views` (make_cast_units with this caster's panorama).
  std::vector<CastUnit> units(const std::vector<topology::Viewpoint>& views) const {
    return make_cast_units(views, panorama());
  }

  /// The camera's range, metres: no ray reaches farther.
  double max_range_m() const noexcept { return camera_.max_range_m; }
  /// The camera centre of unit `u`, map frame, metres (as cast: float).
  Eigen::Vector3f origin(const CastUnit& u) const noexcept { return grid_.origin(u.x, u.y); }
  /// Column and row of each ray of unit `u`'s ray set, in ray order.
  const std::vector<Eigen::Vector2i>& cells(const CastUnit& u) const noexcept {
    return u.panoramic ? pano_->cells() : grid_.cells();
  }
  /// Yaw offset of each column and pitch of each row of unit `u`'s ray set.
  const RayAngles& angles(const CastUnit& u) const noexcept { return u.panoramic ? pano_angles_ : grid_angles_; }

  /// The directions of `u`'s rays (unit vectors, ray order), as cast.
  void directions(const CastUnit& u, std::vector<Eigen::Vector3f>& dirs) const;
  /// The directions of the rays of `u` with the given indices, as cast.
  void directions(const CastUnit& u, const std::vector<std::uint32_t>& rays, std::vector<Eigen::Vector3f>& dirs) const;
  /// Casts every ray of `u` into s.hits; returns the number of rays.
  std::size_t cast(const RayCaster& caster, const CastUnit& u, CastBuffers& s) const;
  /// Casts only the rays of `u` with the given indices (ray order) into `hits`.
  void cast_selected(const RayCaster& caster, const CastUnit& u, const std::vector<std::uint32_t>& rays, CastBuffers& s,
                     std::vector<RayHit>& hits) const;

  /// After cast(): calls f(k, keys) for each view k of `u` with the hit keys of its rays that
  /// pass `keep`, repeated once per ray (a panorama's views: the columns of their window).
  template <class Keep, class F>
  void for_each_view_hits(const CastUnit& u, CastBuffers& s, Keep&& keep, F&& f) const;

  /// After cast(): appends each view of `u`'s visible voxels with ray counts to `out`.
  void count_hits(const CastUnit& u, CastBuffers& s, std::vector<ViewKeyCounts>& out) const;

private:
  world::CameraParameters camera_;
  CameraRayGrid grid_;
  std::optional<PanoramicRayGrid> pano_;
  RayAngles grid_angles_, pano_angles_;
};

template <class Keep, class F>
void UnitCaster::for_each_view_hits(const CastUnit& u, CastBuffers& s, Keep&& keep, F&& f) const {
  if (!u.panoramic) {
    s.keys.clear();
    for (const RayHit& h : s.hits)
      if (h.hit) {
        const PackedKey p = pack(h.key);
        if (keep(p)) s.keys.push_back(p);
      }
    f(std::size_t{0}, s.keys);
    return;
  }
  const int nc = pano_->columns();
  const auto& cells = pano_->cells();
  s.by_column.resize(static_cast<std::size_t>(nc));
  for (auto& c : s.by_column) c.clear();
  for (std::size_t n = 0; n < s.hits.size(); ++n)
    if (s.hits[n].hit) {
      const PackedKey p = pack(s.hits[n].key);
      if (keep(p)) s.by_column[static_cast<std::size_t>(cells[n].x())].push_back(p);
    }
  const int hw = pano_->half_width();
  for (std::size_t k = 0; k < u.views.size(); ++k) {
    s.keys.clear();
    for (int d = -hw; d <= hw; ++d) {
      const auto& c = s.by_column[static_cast<std::size_t>(((u.columns[k] + d) % nc + nc) % nc)];
      s.keys.insert(s.keys.end(), c.begin(), c.end());
    }
    f(k, s.keys);
  }
}

}  // namespace qaview::visibility::detail
