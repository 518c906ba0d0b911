// What every ray caster shares: the argument checks, the one-origin batch by default, and the
// backend factory.
#include "qaview/visibility/ray_caster.hpp"

#include <string>
#include <vector>

#include "qaview/core/error.hpp"
#include "visibility/detail/cast_arguments.hpp"

namespace qaview::visibility {

void detail::check_cast_arguments(std::size_t rays, std::size_t hits, double max_range_m) {
  if (hits != rays)
    throw InvalidArgument("hits",
                          "must have one entry per ray (" + std::to_string(rays) + "), got " + std::to_string(hits));
  if (!(max_range_m > 0)) throw InvalidArgument("max_range_m", "must be > 0");
}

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
