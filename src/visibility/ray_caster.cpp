// What every ray caster shares: the one-origin batch by default, and the backend factory.
#include "qaview/visibility/ray_caster.hpp"

#include <vector>

namespace qaview::visibility {

void RayCaster::cast_from(const Eigen::Vector3f& origin, std::span<const Eigen::Vector3f> directions,
                          double max_range_m, std::span<RayHit> hits) const {
  std::vector<Ray> rays(directions.size());
  for (std::size_t i = 0; i < rays.size(); ++i) {
    rays[i].origin = origin.cast<double>();
    rays[i].direction = directions[i].cast<double>();
  }
  cast(rays, max_range_m, hits);
}

std::unique_ptr<RayCaster> make_ray_caster(const octomap::OcTree& tree, RayCasterBackend backend,
                                           RayCastOptions options) {
  if (backend == RayCasterBackend::Embree && options.ignore_unknown)
    return std::make_unique<EmbreeRayCaster>(tree, options);
  return std::make_unique<OctomapRayCaster>(tree, options);
}

}  // namespace qaview::visibility
