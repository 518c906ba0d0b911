#include "visibility/detail/field_table.hpp"

#include <algorithm>
#include <cmath>

namespace qaview::visibility::detail {

double FieldTable::distance_to(const Eigen::Vector3d& p, double resolution) const noexcept {
  double d2 = 0;
  for (int a = 0; a < 3; ++a) {
    const double l = (static_cast<double>(lo[a]) - 32768 + 0.5) * resolution;
    const double h = (static_cast<double>(hi[a]) - 32768 + 0.5) * resolution;
    const double d = p[a] < l ? l - p[a] : (p[a] > h ? p[a] - h : 0.0);
    d2 += d * d;
  }
  return std::sqrt(d2);
}

FieldTable make_field_table(const world::InformationField& field) {
  FieldTable f;
  double wmax = 0;
  for (const auto& v : field.voxels)
    if (v.weight > 0 && std::isfinite(v.weight)) wmax = std::max(wmax, v.weight);
  if (wmax <= 0) return f;
  f.table = KeyTable(field.voxels.size());
  f.scale = wmax / kFixedScale;
  for (const auto& v : field.voxels) {
    if (!(v.weight > 0) || !std::isfinite(v.weight)) continue;
    const PackedKey p = pack(v.key);
    if (f.table.contains(p)) continue;
    f.table.insert(p, static_cast<std::uint32_t>(f.fixed.size()));
    f.keys.push_back(p);
    f.fixed.push_back(std::llround(v.weight / wmax * kFixedScale));
    for (int a = 0; a < 3; ++a) {
      f.lo[a] = std::min<unsigned>(f.lo[a], v.key[a]);
      f.hi[a] = std::max<unsigned>(f.hi[a], v.key[a]);
    }
  }
  return f;
}

}  // namespace qaview::visibility::detail
