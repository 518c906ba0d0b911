// The Fig. 4 picture.
#include <catch2/catch.hpp>

#include "qaview/core/error.hpp"
#include "qaview/render/map_render.hpp"
#include "qaview/visibility/score_figure.hpp"
#include "scenes.hpp"

using namespace qaview;

TEST_CASE("render_score_figure: arrows, v*'s field of view, the region") {
  world::MapGeometry g;
  g.width = 40;
  g.height = 20;
  g.resolution = 0.1;
  const world::OccupancyMap map(g, world::kFreeValue);
  visibility::ScoreResult r;
  visibility::ViewpointScore best;
  best.viewpoint_id = 1;
  best.x = 1.0;
  best.y = 1.0;
  best.theta = 0.0;
  best.score = 2.0;
  visibility::ViewpointScore other = best;
  other.viewpoint_id = 2;
  other.x = 3.0;
  other.score = 0.0;
  r.ranked = {best, other};
  r.best = best;
  world::Polygon square;
  square.outer = {{2.5, 0.5}, {3.5, 0.5}, {3.5, 1.5}, {2.5, 1.5}};
  const world::MultiPolygon region = {square};
  visibility::ScoreFigureOptions o;
  o.scale = 4;
  o.crop = false;
  const auto img = visibility::render_score_figure(map, r, world::CameraParameters{}, &region, o);
  REQUIRE(img.width() == 160);
  REQUIRE(img.height() == 80);
  const render::MapView view(g, 4);
  // v* is marked with the field-of-view colour; the region's outline is drawn.
  const auto p = view.pixel_of({1.0, 1.0});
  CHECK(img.at(p.x(), p.y()) == o.fov);
  const auto q = view.pixel_of({2.5, 1.0});
  bool outline = false;
  for (int dx = -2; dx <= 2; ++dx) outline = outline || img.at(q.x() + dx, q.y()) == o.region;
  CHECK(outline);
  // A field-of-view line passes 2 m ahead at ±48.5°: (1 + 2 cos 48.5°, 1 + 2 sin 48.5°) is off the map
  // top, so check nearer: 1 m ahead.
  const double h = 48.5 * 3.14159265358979 / 180;
  const auto f = view.pixel_of({1.0 + std::cos(h) * 0.8, 1.0 - std::sin(h) * 0.8});
  bool line = false;
  for (int d = -2; d <= 2 && !line; ++d)
    for (int e = -2; e <= 2 && !line; ++e) line = img.at(f.x() + d, f.y() + e) == o.fov;
  CHECK(line);
  CHECK_FALSE(o.validate());
  o.scale = -1;
  REQUIRE(o.validate());
  CHECK(o.validate()->field == "scale");
  CHECK_THROWS_AS(visibility::render_score_figure(map, r, world::CameraParameters{}, &region, o), InvalidArgument);
  CHECK_THROWS_WITH(visibility::render_score_figure(map, r, world::CameraParameters{}, &region, o),
                    "ScoreFigureOptions::scale: must be >= 0");
  for (auto [field, change] : std::initializer_list<std::pair<const char*, void (*)(visibility::ScoreFigureOptions&)>>{
           {"arrow_length_m", [](visibility::ScoreFigureOptions& x) { x.arrow_length_m = 0; }},
           {"fov_length_m", [](visibility::ScoreFigureOptions& x) { x.fov_length_m = -1; }},
           {"margin_m", [](visibility::ScoreFigureOptions& x) { x.margin_m = -0.5; }}}) {
    visibility::ScoreFigureOptions x;
    change(x);
    REQUIRE(x.validate());
    CHECK(x.validate()->field == field);
  }
  o.scale = 0;
  o.crop = true;
  const auto cropped = visibility::render_score_figure(map, r, world::CameraParameters{}, &region, o);
  CHECK(cropped.width() > 0);
  CHECK(cropped.width() <= 1600);
}
