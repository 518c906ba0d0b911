#pragma once
/// @file
/// The picture of a scoring result (the paper's Fig. 4): the 2D map, one arrow per viewpoint
/// coloured by its normalised score, the best viewpoint's field of view as two lines, and the
/// location region outlined.

#include <octomap/OcTree.h>

#include "qaview/core/validation.hpp"
#include "qaview/render/image.hpp"
#include "qaview/render/map_render.hpp"
#include "qaview/visibility/viewpoint_scorer.hpp"
#include "qaview/world/camera.hpp"
#include "qaview/world/geometry.hpp"
#include "qaview/world/occupancy_map.hpp"

namespace qaview::visibility {

/// Options of render_score_figure().
struct ScoreFigureOptions {
  int scale = 0;                    ///< pixels per map cell, 0 = automatic (longest side about 1600 px)
  double arrow_length_m = 0.45;     ///< viewpoint arrows, metres
  double fov_length_m = 4.0;        ///< length of the best viewpoint's field-of-view lines, metres
  render::Rgb region{220, 0, 220};  ///< region outline
  render::Rgb fov{230, 0, 0};       ///< field-of-view lines
  bool crop = true;                 ///< crop to the viewpoints and the region ...
  double margin_m = 2.0;            ///< ... with this margin, metres
  /// std::nullopt when valid, else the field at fault and why.
  Validation validate() const;
};

/// The scale `ScoreFigureOptions::scale` = 0 stands for: pixels per cell such that the map's
/// longest side is about 1600 px, in [1, 8].
int default_figure_scale(const world::OccupancyMap& map) noexcept;

/// Draws `result` on a map picture drawn with `view` (a render::MapFigure's): the outline of
/// `region` when given, the viewpoint arrows and v*'s field of view, as render_score_figure()
/// does (options' scale and crop do not apply). Throws InvalidArgument for invalid options.
void draw_scores(render::Image& image, const render::MapView& view, const ScoreResult& result,
                 const world::CameraParameters& camera, const world::MultiPolygon* region = nullptr,
                 const ScoreFigureOptions& options = {});

/// Renders `result` over `map`: arrows coloured by score / best score with render::colormap
/// (dark = 0, yellow = best; zero-score arrows drawn first, the best last and thicker), the field
/// of view of v* (θ ± HFOV/2), and the outline of `region` when given; cropped to the viewpoints
/// and the region unless `crop` is false. Throws InvalidArgument for
/// an empty map or invalid options.
render::Image render_score_figure(const world::OccupancyMap& map, const ScoreResult& result,
                                  const world::CameraParameters& camera, const world::MultiPolygon* region = nullptr,
                                  const ScoreFigureOptions& options = {});

}  // namespace qaview::visibility
