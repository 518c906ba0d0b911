#include "qaview/world/camera.hpp"

#include <cmath>
#include <sstream>

namespace qaview::world {
namespace {

std::string got(double value) {
  std::ostringstream out;
  out << " (got " << value << ")";
  return out.str();
}

constexpr int kMaxRays = 4096;
constexpr long long kMaxRaysPerView = 1'000'000;
// The work and memory of a view grow with the rays times their length: at most 2·10^6
// ray-metres (10^5 rays of 20 m, or 2000 rays of 1000 m; the default is 1.5·10^5): about a
// second of work that no cancel interrupts (the interest rays of ViewpointScorer).
constexpr double kMaxRayMetresPerView = 2e6;

}  // namespace

Validation CameraParameters::validate() const {
  if (!(std::abs(height_m) <= 100.0)) return invalid("height_m", "must be in [-100, 100] m" + got(height_m));
  if (!(hfov_deg > 0.0 && hfov_deg < 180.0)) return invalid("hfov_deg", "must be in (0, 180)" + got(hfov_deg));
  if (!(vfov_deg > 0.0 && vfov_deg < 180.0)) return invalid("vfov_deg", "must be in (0, 180)" + got(vfov_deg));
  if (rays_h < 1 || rays_h > kMaxRays) return invalid("rays_h", "must be in [1, 4096] rays" + got(rays_h));
  if (rays_v < 1 || rays_v > kMaxRays) return invalid("rays_v", "must be in [1, 4096] rays" + got(rays_v));
  if (static_cast<long long>(rays_h) * rays_v > kMaxRaysPerView)
    return invalid("rays_h", "rays_h × rays_v must be at most 10^6 rays per view (got " +
                                 std::to_string(static_cast<long long>(rays_h) * rays_v) + ")");
  if (!(max_range_m > 0.0 && max_range_m <= 1000.0))
    return invalid("max_range_m", "must be in (0, 1000] m" + got(max_range_m));
  if (static_cast<double>(rays_h) * rays_v * max_range_m > kMaxRayMetresPerView)
    return invalid("max_range_m", "rays_h × rays_v × max_range_m must be at most 2·10^6 ray-metres per view (got " +
                                      got(static_cast<double>(rays_h) * rays_v * max_range_m).substr(6));
  if (!(pitch_deg >= -90.0 && pitch_deg <= 90.0)) return invalid("pitch_deg", "must be in [-90, 90]" + got(pitch_deg));
  if (yaws < 1 || yaws > 360) return invalid("yaws", "must be in [1, 360] viewpoints per place" + got(yaws));
  return std::nullopt;
}

Validation RobotParameters::validate() const {
  if (!(radius_m > 0.0 && radius_m <= 10.0)) return invalid("radius_m", "must be in (0, 10] m" + got(radius_m));
  return std::nullopt;
}

}  // namespace qaview::world
