// The anchor of an IMDF import: its YAML, its validation and its fit (PROJ for the projection).
#include <proj.h>

#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include "core/detail/text_input.hpp"
#include "core/detail/yaml_fields.hpp"
#include "qaview/core/angles.hpp"
#include "qaview/core/error.hpp"
#include "qaview/world/imdf.hpp"
#include "world/detail/local_projection.hpp"

namespace qaview::world {
namespace detail {

struct LocalProjection::Impl {
  PJ_CONTEXT* ctx = nullptr;
  PJ* pj = nullptr;
};

LocalProjection::LocalProjection(const GeoPoint& centre) : impl_(std::make_unique<Impl>()) {
  impl_->ctx = proj_context_create();
  if (!impl_->ctx) throw InvalidArgument("centre", "PROJ could not create a context");
  proj_log_level(impl_->ctx, PJ_LOG_NONE);  // errors are returned, never printed
  char text[160];
  std::snprintf(text, sizeof text, "+proj=tmerc +lat_0=%.12f +lon_0=%.12f +k=1 +x_0=0 +y_0=0 +ellps=WGS84",
                centre.lat_deg, centre.lon_deg);
  impl_->pj = proj_create(impl_->ctx, text);
  if (!impl_->pj) {
    const std::string why = proj_context_errno_string(impl_->ctx, proj_context_errno(impl_->ctx));
    proj_context_destroy(impl_->ctx);
    throw InvalidArgument("centre", "PROJ could not make the projection '" + std::string(text) + "': " + why);
  }
}

LocalProjection::~LocalProjection() {
  if (impl_->pj) proj_destroy(impl_->pj);
  if (impl_->ctx) proj_context_destroy(impl_->ctx);
}

Eigen::Vector2d LocalProjection::forward(const GeoPoint& p, const char* where) const {
  const PJ_COORD in = proj_coord(proj_torad(p.lon_deg), proj_torad(p.lat_deg), 0, 0);
  const PJ_COORD out = proj_trans(impl_->pj, PJ_FWD, in);
  if (!std::isfinite(out.xy.x) || !std::isfinite(out.xy.y) || out.xy.x == HUGE_VAL)
    throw InvalidArgument(where, "PROJ cannot project it (longitude " + std::to_string(p.lon_deg) + ", latitude " +
                                     std::to_string(p.lat_deg) + ")");
  return {out.xy.x, out.xy.y};
}

}  // namespace detail

namespace {

Validation check_geo(const GeoPoint& p) {
  if (!std::isfinite(p.lon_deg) || std::abs(p.lon_deg) > 180) return invalid("longitude", "must be in [-180, 180]");
  if (!std::isfinite(p.lat_deg) || std::abs(p.lat_deg) >= 90) return invalid("latitude", "must be in (-90, 90)");
  return std::nullopt;
}

GeoPoint geo_point(const qaview::detail::YamlFields& r, const YAML::Node& node, const std::string& where) {
  if (!node.IsSequence() || node.size() != 2) r.fail(where, "must be [longitude, latitude] in degrees");
  return {r.number(node[0], where + "[0]"), r.number(node[1], where + "[1]")};
}

Eigen::Vector2d map_point(const qaview::detail::YamlFields& r, const YAML::Node& node, const std::string& where) {
  if (!node.IsSequence() || node.size() != 2) r.fail(where, "must be [x, y] in map-frame metres");
  return {r.number(node[0], where + "[0]"), r.number(node[1], where + "[1]")};
}

}  // namespace

Validation ImdfAnchor::validate() const {
  if (georeferenced && !pairs.empty()) return invalid("pairs", "give either pairs or a georeference origin, not both");
  if (!georeferenced && pairs.size() < 2)
    return invalid("pairs", "needs at least 2 map <-> WGS84 pairs (got " + std::to_string(pairs.size()) + ")");
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    const std::string at = "pairs[" + std::to_string(i) + "]";
    if (!pairs[i].map.allFinite()) return invalid(at + ".map", "must be finite");
    if (auto v = check_geo(pairs[i].wgs84)) return nested(at + ".wgs84", v);
  }
  if (georeferenced) {
    if (auto v = check_geo(origin)) return nested("origin.wgs84", v);
    if (!origin_map.allFinite()) return invalid("origin.map", "must be finite");
    if (!(std::abs(rotation_deg) <= 360)) return invalid("rotation_deg", "must be in [-360, 360] degrees");
  }
  if (!(std::isfinite(max_residual_m) && max_residual_m > 0))
    return invalid("max_residual_m", "must be finite and > 0");
  return std::nullopt;
}

ImdfAnchor load_imdf_anchor(const std::filesystem::path& path) {
  const YAML::Node doc = qaview::detail::load_yaml_file(path);
  const qaview::detail::YamlFields r(path.string());
  if (!doc.IsMap()) r.fail("document", "must be a YAML mapping (pairs, or origin and rotation_deg)");
  ImdfAnchor a;
  a.source = path.string();
  try {
    for (const auto& [key, node] : r.entries(doc, "document")) {
      if (key == "pairs") {
        if (!node.IsSequence()) r.fail("pairs", "must be a list of {map: [x, y], wgs84: [lon, lat]}");
        for (std::size_t i = 0; i < node.size(); ++i) {
          const std::string at = "pairs[" + std::to_string(i) + "]";
          if (!node[i].IsMap()) r.fail(at, "must be a mapping {map: [x, y], wgs84: [lon, lat]}");
          AnchorPair p;
          bool has_map = false, has_geo = false;
          for (const auto& [k, v] : r.entries(node[i], at, at + ".")) {
            if (k == "map")
              p.map = map_point(r, v, at + ".map"), has_map = true;
            else if (k == "wgs84")
              p.wgs84 = geo_point(r, v, at + ".wgs84"), has_geo = true;
            else
              r.fail(at + "." + k, "unknown key (expected map, wgs84)");
          }
          if (!has_map) r.fail(at + ".map", "missing");
          if (!has_geo) r.fail(at + ".wgs84", "missing");
          a.pairs.push_back(p);
        }
      } else if (key == "origin") {
        if (!node.IsMap()) r.fail("origin", "must be a mapping {wgs84: [lon, lat], map: [x, y]}");
        a.georeferenced = true;
        bool has_geo = false;
        for (const auto& [k, v] : r.entries(node, "origin", "origin.")) {
          if (k == "wgs84")
            a.origin = geo_point(r, v, "origin.wgs84"), has_geo = true;
          else if (k == "map")
            a.origin_map = map_point(r, v, "origin.map");
          else
            r.fail("origin." + k, "unknown key (expected wgs84, map)");
        }
        if (!has_geo) r.fail("origin.wgs84", "missing");
      } else if (key == "rotation_deg") {
        a.rotation_deg = r.number(node, "rotation_deg");
      } else if (key == "max_residual_m") {
        a.max_residual_m = r.number(node, "max_residual_m");
      } else {
        r.fail(qaview::detail::key_where(key), "unknown key (expected pairs, origin, rotation_deg, max_residual_m)");
      }
    }
  } catch (const YAML::Exception& e) {
    r.fail("line " + std::to_string(e.mark.line + 1), "invalid anchor YAML: " + e.msg);
  }
  if (doc["rotation_deg"] && !a.georeferenced) r.fail("rotation_deg", "needs an origin (the georeference form)");
  if (auto v = a.validate()) r.fail(v->field, v->reason);
  return a;
}

namespace {
/// The range of a fitted scale (map metres per projected metre).
constexpr double kMinScale = 0.5, kMaxScale = 2.0;
}  // namespace

AnchorFit fit_anchor(const ImdfAnchor& anchor) {
  if (auto v = anchor.validate()) throw FormatError(anchor.source, v->field, v->reason);
  AnchorFit fit;
  if (anchor.georeferenced) {
    fit.lon0_deg = anchor.origin.lon_deg;
    fit.lat0_deg = anchor.origin.lat_deg;
    fit.rotation_rad = -radians(anchor.rotation_deg);  // e = R(rotation) · map, so map = R(-rotation) · e
    fit.translation = anchor.origin_map;
    return fit;
  }
  const std::size_t n = anchor.pairs.size();
  for (const auto& p : anchor.pairs) {
    fit.lon0_deg += p.wgs84.lon_deg / static_cast<double>(n);
    fit.lat0_deg += p.wgs84.lat_deg / static_cast<double>(n);
  }
  const detail::LocalProjection projection({fit.lon0_deg, fit.lat0_deg});
  std::vector<Eigen::Vector2d> e(n);
  Eigen::Vector2d e_mean(0, 0), m_mean(0, 0);
  for (std::size_t i = 0; i < n; ++i) {
    e[i] = projection.forward(anchor.pairs[i].wgs84, "pairs.wgs84");
    e_mean += e[i] / static_cast<double>(n);
    m_mean += anchor.pairs[i].map / static_cast<double>(n);
  }
  // The least-squares similarity (Umeyama's closed form in 2D).
  double dot = 0, cross = 0, spread = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d a = e[i] - e_mean, b = anchor.pairs[i].map - m_mean;
    dot += a.dot(b);
    cross += a.x() * b.y() - a.y() * b.x();
    spread += a.squaredNorm();
  }
  if (spread < 1e-6)
    throw FormatError(anchor.source, "pairs", "the WGS84 points coincide: no rotation or scale can be fitted");
  fit.rotation_rad = std::atan2(cross, dot);
  fit.scale = std::hypot(dot, cross) / spread;
  if (!(fit.scale > 0))
    throw FormatError(anchor.source, "pairs", "the map points coincide: no rotation or scale can be fitted");
  // Both frames are metres: the fitted scale is 1 but for the projection's and the map's errors.
  if (!(fit.scale >= kMinScale && fit.scale <= kMaxScale))
    throw FormatError(
        anchor.source, "pairs",
        "the fitted scale " +
            [&] {
              std::ostringstream out;
              out << fit.scale;
              return out.str();
            }() +
            " is not in [0.5, 2]" + ": the map is not in metres, or a pair's points do not match");
  fit.translation = Eigen::Vector2d(0, 0);
  fit.translation = m_mean - detail::apply_fit(fit, e_mean);
  double sum2 = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double d = (detail::apply_fit(fit, e[i]) - anchor.pairs[i].map).norm();
    sum2 += d * d;
    if (d > fit.max_residual_m) fit.max_residual_m = d, fit.worst_pair = i;
  }
  fit.rms_residual_m = std::sqrt(sum2 / static_cast<double>(n));
  if (fit.max_residual_m > anchor.max_residual_m)
    throw FormatError(anchor.source, "pairs[" + std::to_string(fit.worst_pair) + "]",
                      "lies " + std::to_string(fit.max_residual_m) + " m from where the fitted similarity puts it (" +
                          "max_residual_m " + std::to_string(anchor.max_residual_m) +
                          " m): a wrong pair, or a map that is not in metres");
  return fit;
}

}  // namespace qaview::world
