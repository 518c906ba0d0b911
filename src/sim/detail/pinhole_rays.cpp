#include "sim/detail/pinhole_rays.hpp"

#include <cmath>
#include <numbers>
#include <string>

namespace qaview::sim::detail {

Validation validate_pinhole(int width, int height, double hfov_deg, double vfov_deg, double height_m,
                            double pitch_deg) {
  auto open_interval = [](double v, double lo, double hi) { return std::isfinite(v) && v > lo && v < hi; };
  if (width < 1) return invalid("width", "must be >= 1 (got " + std::to_string(width) + ")");
  if (height < 1) return invalid("height", "must be >= 1 (got " + std::to_string(height) + ")");
  if (!open_interval(hfov_deg, 0, 180)) return invalid("hfov_deg", "must be in (0, 180) degrees");
  if (!open_interval(vfov_deg, 0, 180)) return invalid("vfov_deg", "must be in (0, 180) degrees");
  if (!std::isfinite(height_m)) return invalid("height_m", "must be finite");
  if (!open_interval(pitch_deg, -90, 90)) return invalid("pitch_deg", "must be in (-90, 90) degrees");
  return std::nullopt;
}

PinholeRays make_pinhole_rays(const execution::PinholeIntrinsics& k) {
  PinholeRays out;
  const std::size_t n = static_cast<std::size_t>(k.width) * static_cast<std::size_t>(k.height);
  out.rays.reserve(n);
  out.pixel.reserve(n);
  for (int ty = 0; ty < k.height; ty += 4)
    for (int tx = 0; tx < k.width; tx += 4)
      for (int v = ty; v < std::min(ty + 4, k.height); ++v)
        for (int u = tx; u < std::min(tx + 4, k.width); ++u) {
          const Eigen::Vector3d r((u - k.cx) / k.fx, (v - k.cy) / k.fy, 1.0);
          out.rays.push_back(r.normalized().cast<float>());
          out.pixel.push_back(static_cast<std::uint32_t>(v) * static_cast<std::uint32_t>(k.width) +
                              static_cast<std::uint32_t>(u));
        }
  return out;
}

double normal_variate(std::uint64_t seed, std::uint64_t index) noexcept {
  const std::uint64_t a = splitmix64(seed ^ splitmix64(2 * index + 1));
  const std::uint64_t b = splitmix64(a ^ 0xD1B54A32D192ED03ull);
  // Box–Muller on two uniforms in (0, 1].
  const double u1 = (static_cast<double>(a >> 11) + 1.0) * 0x1.0p-53;
  const double u2 = static_cast<double>(b >> 11) * 0x1.0p-53;
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

}  // namespace qaview::sim::detail
