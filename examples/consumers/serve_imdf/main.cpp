// qaview-consumer-serve-imdf: uses one symbol of each component of an installed qaview — the
// serve component's page folder (qaview::serve::default_web_dir, in the server's sources) and the
// imdf component's anchor fit (qaview::world::fit_anchor, through PROJ) — and exits 0 when both
// answer as expected.
#include <cmath>
#include <cstdio>
#include <exception>

#include <qaview/imdf.hpp>
#include <qaview/serve.hpp>

int main(int argc, char** argv) try {
  namespace qw = qaview::world;
  // Two points 100 m apart along the map's x axis, placed 100 m apart due east in WGS84 (the
  // metres per degree of longitude of the WGS84 ellipsoid at 47° N): a similarity of scale 1.
  const double lat = 47.0, a = 6378137.0, e2 = 6.69437999014e-3, pi = std::acos(-1.0);
  const double phi = lat * pi / 180;
  const double metres_per_degree = a * std::cos(phi) / std::sqrt(1 - e2 * std::sin(phi) * std::sin(phi)) * pi / 180;
  qw::ImdfAnchor anchor;
  anchor.pairs = {{{0, 0}, {8.0, lat}}, {{100, 0}, {8.0 + 100 / metres_per_degree, lat}}};
  const qw::AnchorFit fit = qw::fit_anchor(anchor);
  std::printf("imdf: anchor fit scale %.3f, rotation %.2f deg\n", fit.scale, fit.rotation_rad * 180 / pi);

  const auto web = qaview::serve::default_web_dir(argc > 0 ? argv[0] : "");
  std::printf("serve: the page's folder %s\n", web.empty() ? "not found" : "found");
  return std::abs(fit.scale - 1) < 1e-3 && std::abs(fit.rotation_rad) < 1e-4 && !web.empty() ? 0 : 1;
} catch (const std::exception& e) {
  std::fprintf(stderr, "qaview-consumer-serve-imdf: %s\n", e.what());
  return 1;
}
