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

std::string CameraParameters::validate() const {
  if (!std::isfinite(height_m)) return "height_m: must be finite" + got(height_m);
  if (!(hfov_deg > 0.0 && hfov_deg < 180.0)) return "hfov_deg: must be in (0, 180)" + got(hfov_deg);
  if (!(vfov_deg > 0.0 && vfov_deg < 180.0)) return "vfov_deg: must be in (0, 180)" + got(vfov_deg);
  if (rays_h < 1) return "rays_h: must be >= 1" + got(rays_h);
  if (rays_v < 1) return "rays_v: must be >= 1" + got(rays_v);
  if (!(max_range_m > 0.0 && std::isfinite(max_range_m)))
    return "max_range_m: must be finite and > 0" + got(max_range_m);
  if (!(pitch_deg >= -90.0 && pitch_deg <= 90.0)) return "pitch_deg: must be in [-90, 90]" + got(pitch_deg);
  if (yaws < 1) return "yaws: must be >= 1" + got(yaws);
  return {};
}

std::string RobotParameters::validate() const {
  if (!(radius_m > 0.0 && std::isfinite(radius_m))) return "radius_m: must be finite and > 0" + got(radius_m);
  return {};
}

}  // namespace qaview::world
