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

}  // namespace

Validation CameraParameters::validate() const {
  if (!std::isfinite(height_m)) return invalid("height_m", "must be finite" + got(height_m));
  if (!(hfov_deg > 0.0 && hfov_deg < 180.0)) return invalid("hfov_deg", "must be in (0, 180)" + got(hfov_deg));
  if (!(vfov_deg > 0.0 && vfov_deg < 180.0)) return invalid("vfov_deg", "must be in (0, 180)" + got(vfov_deg));
  if (rays_h < 1) return invalid("rays_h", "must be >= 1" + got(rays_h));
  if (rays_v < 1) return invalid("rays_v", "must be >= 1" + got(rays_v));
  if (!(max_range_m > 0.0 && std::isfinite(max_range_m)))
    return invalid("max_range_m", "must be finite and > 0" + got(max_range_m));
  if (!(pitch_deg >= -90.0 && pitch_deg <= 90.0)) return invalid("pitch_deg", "must be in [-90, 90]" + got(pitch_deg));
  if (yaws < 1) return invalid("yaws", "must be >= 1" + got(yaws));
  return std::nullopt;
}

Validation RobotParameters::validate() const {
  if (!(radius_m > 0.0 && std::isfinite(radius_m)))
    return invalid("radius_m", "must be finite and > 0" + got(radius_m));
  return std::nullopt;
}

}  // namespace qaview::world
