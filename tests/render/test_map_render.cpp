// Map pictures: the map ↔ pixel transform, the occupancy image and the drawing helpers, with
// pixels worked out by hand.
#include <catch2/catch.hpp>

#include <numbers>

#include "qaview/core/error.hpp"
#include "qaview/render/map_render.hpp"

using namespace qaview;
using Eigen::Vector2d;

namespace {

/// 4 × 3 cells of 0.5 m, lower-left corner at (1, 2).
world::MapGeometry small_grid() {
  world::MapGeometry g;
  g.width = 4;
  g.height = 3;
  g.resolution = 0.5;
  g.origin = {1.0, 2.0};
  return g;
}

int count(const render::Image& img, render::Rgb c) {
  int n = 0;
  for (const auto& p : img.pixels()) n += p == c;
  return n;
}

}  // namespace

TEST_CASE("MapView maps map-frame metres to pixels with the top row at the maximum y", "[render]") {
  const render::MapView view(small_grid(), 2);  // 4 pixels per metre
  CHECK(view.width() == 8);
  CHECK(view.height() == 6);
  CHECK(view.pixels_per_metre() == Approx(4.0));
  CHECK(view.to_pixel({1.0, 2.0}).isApprox(Vector2d(0.0, 6.0)));  // lower-left corner: bottom of the image
  CHECK(view.to_pixel({3.0, 3.5}).isApprox(Vector2d(8.0, 0.0)));  // upper-right corner: top right
  CHECK(view.pixel_of({1.1, 2.1}) == Eigen::Vector2i(0, 5));
  CHECK(view.pixel_of({2.9, 3.4}) == Eigen::Vector2i(7, 0));
  const Vector2d p(2.3, 2.7);
  CHECK(view.to_world(view.to_pixel(p)).isApprox(p));
  CHECK_THROWS_AS(render::MapView(small_grid(), 0), InvalidArgument);
  CHECK_THROWS_AS(render::MapView(world::MapGeometry{}), InvalidArgument);
}

TEST_CASE("render_occupancy draws one block per cell in map_server greys", "[render]") {
  world::OccupancyMap map(small_grid(), world::kFreeValue);
  map.set_value(0, 0, world::kOccupiedValue);  // bottom-left cell
  map.set_value(1, 0, world::kUnknownValue);
  map.set_value(3, 2, 50);  // top-right cell, `scale` value
  const render::MapView view(map.geometry(), 2);
  const auto img = render::render_occupancy(map, view);
  REQUIRE(img.width() == 8);
  REQUIRE(img.height() == 6);
  const render::OccupancyStyle style;
  for (int y : {4, 5})
    for (int x : {0, 1}) CHECK(img.at(x, y) == style.occupied);
  for (int y : {4, 5})
    for (int x : {2, 3}) CHECK(img.at(x, y) == style.unknown);
  CHECK(img.at(7, 0) == render::Rgb{127, 127, 127});  // halfway between 254 and 0, rounded
  CHECK(img.at(0, 0) == style.free);
  CHECK(count(img, style.occupied) == 4);
  CHECK(count(img, style.unknown) == 4);
  CHECK(count(img, style.free) == 48 - 12);
  CHECK_THROWS_AS(render::render_occupancy(map, render::MapView(world::MapGeometry{1, 1, 0.5, {0, 0}})),
                  InvalidArgument);
}

TEST_CASE("fill_polygon colours exactly the pixels whose centres are inside", "[render]") {
  const render::MapView view(small_grid(), 2);
  render::Image img(view.width(), view.height(), {0, 0, 0});
  // x in [1, 2], y in [2, 2.5]: pixel columns 0..3, rows 4..5.
  const world::Polygon rect{{{1.0, 2.0}, {2.0, 2.0}, {2.0, 2.5}, {1.0, 2.5}}, {}};
  render::fill_polygon(img, view, rect, {255, 0, 0}, 1.0);
  CHECK(count(img, {255, 0, 0}) == 8);
  for (int y : {4, 5})
    for (int x = 0; x < 4; ++x) CHECK(img.at(x, y) == render::Rgb{255, 0, 0});
  // A hole leaves its pixels alone: a 2 m × 1.5 m square with a 0.5 m hole.
  render::Image img2(view.width(), view.height(), {0, 0, 0});
  const world::Polygon holed{{{1.0, 2.0}, {3.0, 2.0}, {3.0, 3.5}, {1.0, 3.5}},
                             {{{2.0, 2.5}, {2.0, 3.0}, {2.5, 3.0}, {2.5, 2.5}}}};
  render::fill_polygon(img2, view, holed, {0, 255, 0}, 0.5);
  CHECK(count(img2, {0, 128, 0}) == 48 - 4);
}

TEST_CASE("polylines, outlines and points land on the pixels of their map-frame points", "[render]") {
  const render::MapView view(small_grid(), 2);
  render::Image img(view.width(), view.height(), {0, 0, 0});
  render::draw_point(img, view, {1.125, 2.125}, 0.0, {9, 9, 9});  // centre of pixel (0, 5)
  CHECK(img.at(0, 5) == render::Rgb{9, 9, 9});
  CHECK(count(img, {9, 9, 9}) == 1);
  // A horizontal line along the pixel row 2 centres (y = 3.5 - 2.5/4 = 2.875).
  render::draw_polyline(img, view, {{1.125, 2.875}, {2.875, 2.875}}, {200, 0, 0});
  for (int x = 0; x < 8; ++x) CHECK(img.at(x, 2) == render::Rgb{200, 0, 0});
  CHECK(count(img, {200, 0, 0}) == 8);
  render::Image img3(view.width(), view.height(), {0, 0, 0});
  const world::Polygon square{{{1.125, 2.125}, {1.875, 2.125}, {1.875, 2.875}, {1.125, 2.875}}, {}};
  render::draw_outline(img3, view, square, {1, 2, 3});
  // The 4 × 4-pixel ring of pixels (0..3, 2..5): 12 pixels, the inside 2 × 2 untouched.
  CHECK(count(img3, {1, 2, 3}) == 12);
  CHECK(img3.at(1, 3) == render::Rgb{0, 0, 0});
}

TEST_CASE("colours are fixed for common names and deterministic for others", "[render]") {
  CHECK(render::palette(0) == render::palette(12));
  CHECK(render::palette(0) != render::palette(1));
  CHECK(render::category_colour("office") == render::Rgb{31, 119, 180});
  CHECK(render::category_colour("corridor") != render::category_colour("office"));
  CHECK(render::category_colour("greenhouse") == render::category_colour("greenhouse"));
  CHECK(render::target_colour("person") != render::target_colour("food"));
  CHECK(render::darker({100, 200, 50}, 0.5) == render::Rgb{50, 100, 25});
}

TEST_CASE("draw_semantics tints locations and colours doors by state", "[render]") {
  world::OccupancyMap map(small_grid(), world::kFreeValue);
  const render::MapView view(map.geometry(), 2);
  auto img = render::render_occupancy(map, view);
  world::SemanticMap sem;
  world::Location l;
  l.id = "room";
  l.category = "office";
  l.area = {world::Polygon{{{1.0, 2.0}, {3.0, 2.0}, {3.0, 3.5}, {1.0, 3.5}}, {}}};
  sem.locations.push_back(l);
  world::Structure door;
  door.kind = world::StructureKind::Door;
  door.open = false;
  door.line = world::LineString{{2.125, 2.625}, {2.875, 2.625}};  // pixel row 3, columns 4..7
  sem.structures.push_back(door);
  render::SemanticStyle style;
  style.structure_thickness = 1;
  style.targets = false;
  render::draw_semantics(img, view, sem, style);
  CHECK(img.at(5, 3) == style.door_closed);
  CHECK(img.at(2, 3) != render::OccupancyStyle{}.free);  // tinted
  CHECK(img.at(2, 3) != style.door_closed);
}

TEST_CASE("draw_text renders the 3 x 5 font at its top-left corner", "[render]") {
  render::Image img(20, 10, {0, 0, 0});
  render::draw_text(img, 1, 2, "i", {255, 255, 255});  // lower case drawn as 'I': 3 + 1 + 1 + 1 + 3 pixels
  CHECK(count(img, {255, 255, 255}) == 9);
  CHECK(img.at(1, 2) == render::Rgb{255, 255, 255});  // top bar starts at (1, 2)
  CHECK(img.at(2, 4) == render::Rgb{255, 255, 255});  // stem in the middle column
  CHECK(img.at(1, 4) == render::Rgb{0, 0, 0});
  render::Image big(20, 12, {0, 0, 0});
  render::draw_text(big, 0, 0, "I", {1, 1, 1}, 2);
  CHECK(count(big, {1, 1, 1}) == 36);
  CHECK(render::text_width("AB") == 7);
  CHECK(render::text_width("AB", 2) == 14);
  CHECK(render::text_width("") == 0);
  CHECK(render::text_height(3) == 15);
  render::Image q(4, 5, {0, 0, 0});
  render::draw_text(q, 0, 0, "#", {7, 7, 7});  // unknown characters draw '?'
  CHECK(count(q, {7, 7, 7}) == 5);
  CHECK_THROWS_AS(render::draw_text(q, 0, 0, "A", {1, 1, 1}, 0), InvalidArgument);
}

TEST_CASE("MapView of a rotated grid draws the grid's frame: cells stay pixel blocks, headings turn", "[render][yaw]") {
  world::MapGeometry g = small_grid();
  g.yaw = 0.9;
  const render::MapView view(g, 2);
  // The centre of cell (cx, cy) is the centre of its 2 x 2 block, rows counted from the top.
  for (int cy = 0; cy < g.height; ++cy)
    for (int cx = 0; cx < g.width; ++cx)
      CHECK(view.to_pixel(g.cell_center(cx, cy)).isApprox(Vector2d(2 * cx + 1.0, 2 * (g.height - 1 - cy) + 1.0)));
  // The origin is the image's lower-left corner, whatever the yaw.
  CHECK(view.to_pixel(g.origin).isApprox(Vector2d(0.0, 6.0)));
  const Vector2d p(0.3, 2.9);
  CHECK(view.to_world(view.to_pixel(p)).isApprox(p));
  // A heading along the grid's x axis (0.9 rad in the map frame) points along the image's columns.
  CHECK(view.to_pixel_angle(0.9) == Approx(0.0).margin(1e-15));
  CHECK(view.to_pixel_angle(0.9 + 1.5707963267948966) == Approx(1.5707963267948966));
  // fill_polygon on a rotated view: exactly the pixels whose centres lie in the polygon.
  render::Image img(view.width(), view.height(), {255, 255, 255});
  world::Polygon tri{{g.cell_center(0, 0), g.cell_center(3, 0), g.cell_center(0, 2)}, {}};
  world::normalize_orientation(tri);
  render::fill_polygon(img, view, tri, {0, 0, 0}, 1.0);
  int want = 0;
  for (int y = 0; y < img.height(); ++y)
    for (int x = 0; x < img.width(); ++x) {
      const bool in = world::contains(tri, view.to_world({x + 0.5, y + 0.5}));
      want += in;
      CHECK((img.at(x, y) == render::Rgb{0, 0, 0}) == in);
    }
  CHECK(want > 4);
}

TEST_CASE("MapFigure starts from the occupancy picture, with the semantics when given, and crops to what it keeps",
          "[render]") {
  world::OccupancyMap map(small_grid(), world::kFreeValue);
  map.set_value(0, 0, world::kOccupiedValue);
  render::MapFigure plain(map, 2);
  CHECK(plain.view.scale() == 2);
  CHECK(plain.image.pixels() == render::render_occupancy(map, render::MapView(map.geometry(), 2)).pixels());
  CHECK(plain.cropped(0.0).pixels() == plain.image.pixels());  // nothing kept: the whole picture
  world::SemanticMap semantics;
  world::Location office;
  office.id = "o";
  office.category = "office";
  office.area = {world::Polygon{{{1.0, 2.0}, {2.0, 2.0}, {2.0, 3.0}, {1.0, 3.0}}, {}}};
  semantics.locations.push_back(office);
  render::MapFigure tinted(map, 2, &semantics);
  render::Image expected = render::render_occupancy(map, tinted.view);
  render::draw_semantics(expected, tinted.view, semantics);
  CHECK(tinted.image.pixels() == expected.pixels());
  CHECK(tinted.image.pixels() != plain.image.pixels());
  // The office's outline kept with no margin: pixel columns 0..4, rows 2..6 clamped to 0..5.
  tinted.keep_outlines(semantics.locations.front().area);
  CHECK(tinted.keep.size() == 4);
  const render::Image crop = tinted.cropped(0.0);
  CHECK(crop.width() == 5);
  CHECK(crop.height() == 4);
  CHECK_THROWS_AS(render::MapFigure(map, 0), InvalidArgument);
}

TEST_CASE("draw_pose draws a disc at the position and an arrow along the heading", "[render]") {
  const render::MapView view(small_grid(), 2);  // 4 pixels per metre
  render::Image img(view.width(), view.height(), {0, 0, 0});
  const render::Rgb c{0, 200, 0};
  // The centre of pixel (1, 4), heading +x: the arrow runs along row 4 to column 5.
  render::draw_pose(img, view, {1.375, 2.375}, 0.0, {c, 0.0, 4.0, 1});
  CHECK(img.at(1, 4) == c);
  for (int x = 1; x <= 5; ++x) CHECK(img.at(x, 4) == c);
  CHECK(img.at(0, 4) == render::Rgb{0, 0, 0});  // nothing behind it
  CHECK(img.at(1, 1) == render::Rgb{0, 0, 0});
  // Heading +y (up the picture): the arrow runs up column 1.
  render::Image up(view.width(), view.height(), {0, 0, 0});
  render::draw_pose(up, view, {1.375, 2.375}, std::numbers::pi / 2, {c, 0.0, 4.0, 1});
  for (int y = 0; y <= 4; ++y) CHECK(up.at(1, y) == c);
  CHECK(up.at(5, 4) == render::Rgb{0, 0, 0});
}

TEST_CASE("draw_path draws the line, its start ring and its direction arrows", "[render]") {
  world::MapGeometry g;
  g.width = 40;
  g.height = 20;
  g.resolution = 0.25;  // 10 m × 5 m, 4 pixels per metre at scale 1
  const render::MapView view(g, 1);
  const render::Rgb blue{20, 90, 230}, white{255, 255, 255}, black{0, 0, 0};
  const std::vector<Vector2d> path{{1.125, 2.625}, {3.125, 2.625}, {5.125, 2.625}, {7.125, 2.625}};  // row 9
  render::Image line(view.width(), view.height(), black);
  render::PathStyle plain;
  plain.thickness = 1;
  render::draw_path(line, view, path, plain);
  for (int x = 4; x <= 28; ++x) CHECK(line.at(x, 9) == blue);
  CHECK(count(line, blue) == 25);
  // The start ring: outer radius 3 px in the path's colour, white inside (radius 2).
  render::Image ring(view.width(), view.height(), black);
  render::PathStyle started = plain;
  started.start_radius_px = 3.0;
  render::draw_path(ring, view, path, started);
  CHECK(ring.at(4, 9) == white);
  CHECK(ring.at(4, 7) == white);
  CHECK(ring.at(4, 6) == blue);
  CHECK(ring.at(1, 9) == blue);
  // Arrows every 4 m: at the 2nd point (the first step) and the 4th, none at the 3rd.
  render::Image arrows(view.width(), view.height(), black);
  render::PathStyle directed = plain;
  directed.arrow_every_m = 4.0;
  directed.arrow_length_m = 1.0;  // 4 px: the head's barbs reach back off the line
  directed.arrow_thickness = 1;
  render::draw_path(arrows, view, path, directed);
  const auto off_line = [&](int x0, int x1) {
    int n = 0;
    for (int y = 0; y < arrows.height(); ++y)
      for (int x = x0; x <= x1; ++x) n += y != 9 && arrows.at(x, y) == blue;
    return n;
  };
  CHECK(off_line(10, 15) > 0);   // the head of the arrow at x = 12 (ending at 16)
  CHECK(off_line(18, 23) == 0);  // none at x = 20
  CHECK(off_line(26, 31) > 0);   // the arrow at x = 28 (ending at 32)
}

TEST_CASE("beside puts the second picture right of the first, resized to a height", "[render]") {
  const render::Image left(10, 8, {1, 1, 1});
  const render::Image right(4, 2, {2, 2, 2});
  const render::Image out = render::beside(left, right, 6, 3, 5);  // 12 × 6 from row 3
  CHECK(out.width() == 10 + 5 + 12);
  CHECK(out.height() == 9);
  CHECK(out.at(0, 7) == render::Rgb{1, 1, 1});
  CHECK(out.at(12, 0) == render::Rgb{255, 255, 255});  // the gap
  CHECK(out.at(15, 2) == render::Rgb{255, 255, 255});  // above the right picture
  CHECK(out.at(15, 3) == render::Rgb{2, 2, 2});
  CHECK(out.at(26, 8) == render::Rgb{2, 2, 2});
  CHECK(out.at(5, 8) == render::Rgb{255, 255, 255});  // below the left picture
  CHECK(render::beside(left, render::Image(), 6).pixels() == left.pixels());
}
