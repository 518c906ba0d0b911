#include "qaview/visibility/score_figure.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "qaview/core/error.hpp"
#include "qaview/render/map_render.hpp"

namespace qaview::visibility {

Validation ScoreFigureOptions::validate() const {
  if (scale < 0) return invalid("scale", "must be >= 0");
  if (!(arrow_length_m > 0)) return invalid("arrow_length_m", "must be > 0");
  if (!(fov_length_m > 0)) return invalid("fov_length_m", "must be > 0");
  if (!(margin_m >= 0)) return invalid("margin_m", "must be >= 0");
  return std::nullopt;
}

int default_figure_scale(const world::OccupancyMap& map) noexcept {
  return std::clamp(static_cast<int>(std::lround(1600.0 / std::max({map.width(), map.height(), 1}))), 1, 8);
}

void draw_scores(render::Image& image, const render::MapView& view, const ScoreResult& result,
                 const world::CameraParameters& camera, const world::MultiPolygon* region,
                 const ScoreFigureOptions& options) {
  throw_if_invalid(options.validate(), "ScoreFigureOptions");
  if (region)
    for (const auto& polygon : *region) render::draw_outline(image, view, polygon, options.region, 2);
  const double best = result.best ? result.best->score : 0.0;
  // Low scores first so that the high ones stay visible on top.
  std::vector<const ViewpointScore*> order;
  for (const auto& v : result.ranked) order.push_back(&v);
  std::stable_sort(order.begin(), order.end(), [](auto* a, auto* b) { return a->score < b->score; });
  const double len = options.arrow_length_m * view.pixels_per_metre();
  for (const ViewpointScore* v : order) {
    const double t = best > 0 ? v->score / best : 0.0;
    // Zero scores (and unreachable viewpoints) in light grey so that the scored ones stand out.
    const render::Rgb colour = v->reachable && v->score > 0 ? render::colormap(t) : render::Rgb{170, 170, 190};
    const auto p = view.to_pixel({v->x, v->y});
    image.arrow(p.x(), p.y(), view.to_pixel_angle(v->theta), std::max(4.0, len), colour, t > 0.5 ? 2 : 1);
  }
  if (result.best) {
    const auto& b = *result.best;
    const double h = camera.hfov_deg * std::numbers::pi / 360;
    const auto p = view.to_pixel({b.x, b.y});
    for (double side : {-1.0, 1.0}) {
      const Eigen::Vector2d end =
          Eigen::Vector2d(b.x, b.y) +
          options.fov_length_m * Eigen::Vector2d(std::cos(b.theta + side * h), std::sin(b.theta + side * h));
      const auto q = view.to_pixel(end);
      image.line(p.x(), p.y(), q.x(), q.y(), options.fov, 2);
    }
    image.arrow(p.x(), p.y(), view.to_pixel_angle(b.theta), std::max(6.0, 1.6 * len), render::colormap(1.0), 3);
    image.disc(p.x(), p.y(), std::max(2.0, 0.6 * view.scale()), options.fov);
  }
}

render::Image render_score_figure(const world::OccupancyMap& map, const ScoreResult& result,
                                  const world::CameraParameters& camera, const world::MultiPolygon* region,
                                  const ScoreFigureOptions& options) {
  throw_if_invalid(options.validate(), "ScoreFigureOptions");
  if (map.width() == 0 || map.height() == 0) throw InvalidArgument("map", "is empty");
  render::MapFigure figure(map, options.scale == 0 ? default_figure_scale(map) : options.scale);
  draw_scores(figure.image, figure.view, result, camera, region, options);
  if (!options.crop) return figure.image;
  // Crop to the viewpoints and the region, with a margin.
  for (const auto& v : result.ranked) figure.keep.emplace_back(v.x, v.y);
  if (region) figure.keep_outlines(*region);
  return figure.cropped(options.margin_m);
}

}  // namespace qaview::visibility
