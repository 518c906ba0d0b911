// The reference ray caster: octomap::OcTree::castRay, one ray at a time.
#include <string>

#include "qaview/core/error.hpp"
#include "qaview/visibility/ray_caster.hpp"
#include "visibility/detail/cast_arguments.hpp"

namespace qaview::visibility {

OctomapRayCaster::OctomapRayCaster(const octomap::OcTree& tree, RayCastOptions options)
    : tree_(&tree), options_(options) {
  throw_if_invalid(options_.validate(), "RayCastOptions");
}

void OctomapRayCaster::cast(std::span<const Ray> rays, double max_range_m, std::span<RayHit> hits) const {
  detail::check_cast_arguments(rays.size(), hits.size(), max_range_m);
  for (std::size_t i = 0; i < rays.size(); ++i) {
    const auto& r = rays[i];
    const octomap::point3d origin(static_cast<float>(r.origin.x()), static_cast<float>(r.origin.y()),
                                  static_cast<float>(r.origin.z()));
    const octomap::point3d direction(static_cast<float>(r.direction.x()), static_cast<float>(r.direction.y()),
                                     static_cast<float>(r.direction.z()));
    octomap::point3d end;
    RayHit h;
    if (tree_->castRay(origin, direction, end, options_.ignore_unknown, max_range_m)) {
      h.hit = tree_->coordToKeyChecked(end, h.key);
    }
    hits[i] = h;
  }
}

}  // namespace qaview::visibility
