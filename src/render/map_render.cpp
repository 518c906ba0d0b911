#include "qaview/render/map_render.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>

#include "qaview/core/error.hpp"

namespace qaview::render {
namespace {

/// Image::line and Image::disc put pixel (i, j)'s centre at integer coordinates (i, j); MapView
/// puts it at (i + 0.5, j + 0.5).
Eigen::Vector2d drawing_coords(const MapView& view, const Eigen::Vector2d& p) {
  return view.to_pixel(p) - Eigen::Vector2d(0.5, 0.5);
}

std::uint64_t fnv1a(std::string_view s) noexcept {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : s) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

/// 3 × 5 glyphs, rows top to bottom, 3 bits per row (most significant = left column).
struct Glyph {
  char c;
  std::array<std::uint8_t, 5> rows;
};
constexpr std::array<Glyph, 40> kFont{{
    {'A', {2, 5, 7, 5, 5}}, {'B', {6, 5, 6, 5, 6}}, {'C', {3, 4, 4, 4, 3}}, {'D', {6, 5, 5, 5, 6}},
    {'E', {7, 4, 6, 4, 7}}, {'F', {7, 4, 6, 4, 4}}, {'G', {3, 4, 5, 5, 3}}, {'H', {5, 5, 7, 5, 5}},
    {'I', {7, 2, 2, 2, 7}}, {'J', {1, 1, 1, 5, 2}}, {'K', {5, 5, 6, 5, 5}}, {'L', {4, 4, 4, 4, 7}},
    {'M', {5, 7, 7, 5, 5}}, {'N', {6, 5, 5, 5, 5}}, {'O', {2, 5, 5, 5, 2}}, {'P', {6, 5, 6, 4, 4}},
    {'Q', {2, 5, 5, 6, 3}}, {'R', {6, 5, 6, 5, 5}}, {'S', {3, 4, 2, 1, 6}}, {'T', {7, 2, 2, 2, 2}},
    {'U', {5, 5, 5, 5, 7}}, {'V', {5, 5, 5, 5, 2}}, {'W', {5, 5, 7, 7, 5}}, {'X', {5, 5, 2, 5, 5}},
    {'Y', {5, 5, 2, 2, 2}}, {'Z', {7, 1, 2, 4, 7}}, {'0', {7, 5, 5, 5, 7}}, {'1', {2, 6, 2, 2, 7}},
    {'2', {6, 1, 2, 4, 7}}, {'3', {6, 1, 2, 1, 6}}, {'4', {5, 5, 7, 1, 1}}, {'5', {7, 4, 6, 1, 6}},
    {'6', {3, 4, 7, 5, 7}}, {'7', {7, 1, 2, 2, 2}}, {'8', {7, 5, 7, 5, 7}}, {'9', {7, 5, 7, 1, 6}},
    {'_', {0, 0, 0, 0, 7}}, {'-', {0, 0, 7, 0, 0}}, {'.', {0, 0, 0, 0, 2}}, {' ', {0, 0, 0, 0, 0}},
}};
constexpr Glyph kUnknownGlyph{'?', {6, 1, 2, 0, 2}};

const Glyph& glyph(char c) noexcept {
  if (c >= 'a' && c <= 'z') c = static_cast<char>(c - 'a' + 'A');
  for (const auto& g : kFont)
    if (g.c == c) return g;
  return kUnknownGlyph;
}

}  // namespace

MapView::MapView(const world::MapGeometry& geometry, int scale) : geometry_(geometry), scale_(scale) {
  check_image_size("MapView scale", geometry.width, geometry.height, scale);
  if (geometry.width <= 0 || geometry.height <= 0 || !(geometry.resolution > 0.0))
    throw InvalidArgument("MapView geometry", "empty grid or resolution <= 0");
}

Eigen::Vector2d MapView::to_pixel(const Eigen::Vector2d& p) const noexcept {
  const double k = pixels_per_metre();
  const Eigen::Vector2d q = geometry_.to_aligned(p);  // the picture shows the grid's own frame
  return {(q.x() - geometry_.origin.x()) * k, height() - (q.y() - geometry_.origin.y()) * k};
}

Eigen::Vector2d MapView::to_world(const Eigen::Vector2d& pixel) const noexcept {
  const double k = pixels_per_metre();
  return geometry_.from_aligned(
      {geometry_.origin.x() + pixel.x() / k, geometry_.origin.y() + (height() - pixel.y()) / k});
}

Eigen::Vector2i MapView::pixel_of(const Eigen::Vector2d& p) const noexcept {
  const Eigen::Vector2d q = to_pixel(p);
  return {static_cast<int>(std::floor(q.x())), static_cast<int>(std::floor(q.y()))};
}

Image render_occupancy(const world::OccupancyMap& map, const MapView& view, const OccupancyStyle& style) {
  if (map.width() != view.geometry().width || map.height() != view.geometry().height)
    throw InvalidArgument("render_occupancy view", "the view's grid size differs from the map's");
  Image image(view.width(), view.height(), style.unknown);
  const int s = view.scale();
  auto mix = [](std::uint8_t a, std::uint8_t b, double t) {
    return static_cast<std::uint8_t>(std::lround(a * (1.0 - t) + b * t));
  };
  for (int cy = 0; cy < map.height(); ++cy) {
    const int row0 = (map.height() - 1 - cy) * s;  // cy = 0 is the bottom row of the image
    for (int cx = 0; cx < map.width(); ++cx) {
      const int v = map.value(cx, cy);
      Rgb c = style.unknown;
      if (v == world::kFreeValue)
        c = style.free;
      else if (v >= world::kOccupiedValue)
        c = style.occupied;
      else if (v > 0) {
        const double t = v / 100.0;
        c = {mix(style.free.r, style.occupied.r, t), mix(style.free.g, style.occupied.g, t),
             mix(style.free.b, style.occupied.b, t)};
      }
      if (c == style.unknown) continue;
      for (int dy = 0; dy < s; ++dy)
        for (int dx = 0; dx < s; ++dx) image.set(cx * s + dx, row0 + dy, c);
    }
  }
  return image;
}

void draw_polyline(Image& image, const MapView& view, const std::vector<Eigen::Vector2d>& points, Rgb colour,
                   int thickness, bool closed) {
  if (points.empty()) return;
  if (points.size() == 1) {
    const auto q = drawing_coords(view, points.front());
    image.disc(q.x(), q.y(), std::max(0, thickness - 1) / 2.0, colour);
    return;
  }
  const std::size_t n = points.size(), segments = closed ? n : n - 1;
  for (std::size_t i = 0; i < segments; ++i) {
    const auto a = drawing_coords(view, points[i]), b = drawing_coords(view, points[(i + 1) % n]);
    image.line(a.x(), a.y(), b.x(), b.y(), colour, thickness);
  }
}

void draw_outline(Image& image, const MapView& view, const world::Polygon& polygon, Rgb colour, int thickness) {
  draw_polyline(image, view, polygon.outer, colour, thickness, true);
  for (const auto& hole : polygon.holes) draw_polyline(image, view, hole, colour, thickness, true);
}

void fill_polygon(Image& image, const MapView& view, const world::Polygon& polygon, Rgb colour, double alpha) {
  world::BoundingBox box;  // in pixels: the map-frame box's corners (a rotated map turns them)
  for (const Eigen::Vector2d& p : polygon.outer) box.extend(view.to_pixel(p));
  if (box.empty()) return;
  const int x0 = std::max(0, static_cast<int>(std::floor(box.min.x()))),
            y0 = std::max(0, static_cast<int>(std::floor(box.min.y())));
  const int x1 = std::min(image.width() - 1, static_cast<int>(std::ceil(box.max.x())));
  const int y1 = std::min(image.height() - 1, static_cast<int>(std::ceil(box.max.y())));
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x)
      if (world::contains(polygon, view.to_world({x + 0.5, y + 0.5}))) image.blend(x, y, colour, alpha);
}

Image cropped_to(const Image& image, const MapView& view, const std::vector<Eigen::Vector2d>& points, double margin_m) {
  if (points.empty() || image.width() == 0 || image.height() == 0) return image;
  double x0 = image.width(), y0 = image.height(), x1 = 0, y1 = 0;
  for (const Eigen::Vector2d& w : points) {
    const Eigen::Vector2d p = view.to_pixel(w);
    x0 = std::min(x0, p.x());
    y0 = std::min(y0, p.y());
    x1 = std::max(x1, p.x());
    y1 = std::max(y1, p.y());
  }
  const double margin = margin_m * view.pixels_per_metre();
  const int cx0 = std::clamp(static_cast<int>(x0 - margin), 0, image.width() - 1);
  const int cy0 = std::clamp(static_cast<int>(y0 - margin), 0, image.height() - 1);
  const int cx1 = std::clamp(static_cast<int>(x1 + margin), cx0, image.width() - 1);
  const int cy1 = std::clamp(static_cast<int>(y1 + margin), cy0, image.height() - 1);
  return image.cropped(cx0, cy0, cx1, cy1);
}

void draw_point(Image& image, const MapView& view, const Eigen::Vector2d& p, double radius_px, Rgb colour) {
  const auto q = drawing_coords(view, p);
  image.disc(q.x(), q.y(), radius_px, colour);
}

MapFigure::MapFigure(const world::OccupancyMap& map, int scale, const world::SemanticMap* semantics)
    : view(map.geometry(), scale), image(render_occupancy(map, view)) {
  if (semantics) draw_semantics(image, view, *semantics);
}

void MapFigure::keep_outlines(const world::MultiPolygon& polygons) {
  for (const auto& polygon : polygons) keep.insert(keep.end(), polygon.outer.begin(), polygon.outer.end());
}

void draw_pose(Image& image, const MapView& view, const Eigen::Vector2d& position, double theta,
               const PoseMarker& marker) {
  const auto q = drawing_coords(view, position);
  image.arrow(q.x(), q.y(), view.to_pixel_angle(theta), marker.arrow_px, marker.colour, marker.thickness);
  image.disc(q.x(), q.y(), marker.radius_px, marker.colour);
}

void draw_path(Image& image, const MapView& view, const std::vector<Eigen::Vector2d>& path, const PathStyle& style) {
  if (path.empty()) return;
  draw_polyline(image, view, path, style.colour, style.thickness);
  if (style.arrow_every_m > 0) {
    double since = std::numeric_limits<double>::infinity();  // an arrow at the first step
    for (std::size_t i = 1; i < path.size(); ++i) {
      const Eigen::Vector2d d = path[i] - path[i - 1];
      since += d.norm();
      if (since < style.arrow_every_m) continue;
      since = 0;
      if (d.norm() < 1e-6) continue;
      const auto q = drawing_coords(view, path[i]);
      image.arrow(q.x(), q.y(), view.to_pixel_angle(std::atan2(d.y(), d.x())),
                  style.arrow_length_m * view.pixels_per_metre(), style.colour, style.arrow_thickness);
    }
  }
  if (style.start_radius_px > 0) {
    const auto q = drawing_coords(view, path.front());
    image.disc(q.x(), q.y(), style.start_radius_px, style.colour);
    image.disc(q.x(), q.y(), style.start_radius_px * 2 / 3, {255, 255, 255});
  }
}

Image beside(const Image& left, const Image& right, int right_height, int right_top, int gap) {
  if (right.width() == 0 || right.height() == 0) return left;
  if (right_height < 1) throw InvalidArgument("beside right_height", "must be >= 1");
  const int w =
      std::max(1, static_cast<int>(std::lround(static_cast<double>(right.width()) * right_height / right.height())));
  Image out(left.width() + gap + w, std::max(left.height(), right_top + right_height), {255, 255, 255});
  out.paste(left, 0, 0);
  out.paste(right.resized(w, right_height), left.width() + gap, right_top);
  return out;
}

void draw_text(Image& image, int x, int y, std::string_view text, Rgb colour, int scale) {
  if (scale < 1) throw InvalidArgument("draw_text scale", "must be >= 1 (got " + std::to_string(scale) + ")");
  for (std::size_t i = 0; i < text.size(); ++i) {
    const Glyph& g = glyph(text[i]);
    const int x0 = x + static_cast<int>(i) * 4 * scale;
    for (int row = 0; row < 5; ++row)
      for (int col = 0; col < 3; ++col) {
        if (!(g.rows[row] & (4 >> col))) continue;
        for (int dy = 0; dy < scale; ++dy)
          for (int dx = 0; dx < scale; ++dx) image.set(x0 + col * scale + dx, y + row * scale + dy, colour);
      }
  }
}

int text_width(std::string_view text, int scale) noexcept {
  return text.empty() ? 0 : (4 * static_cast<int>(text.size()) - 1) * scale;
}

Rgb palette(std::size_t i) noexcept {
  static constexpr std::array<Rgb, 12> kPalette{{{31, 119, 180},
                                                 {255, 127, 14},
                                                 {44, 160, 44},
                                                 {214, 39, 40},
                                                 {148, 103, 189},
                                                 {140, 86, 75},
                                                 {227, 119, 194},
                                                 {127, 127, 127},
                                                 {188, 189, 34},
                                                 {23, 190, 207},
                                                 {255, 187, 120},
                                                 {152, 223, 138}}};
  return kPalette[i % kPalette.size()];
}

/// A named colour of a fixed table.
struct NamedColour {
  std::string_view name;
  Rgb colour;
};

/// The colour of `name` in `table`, else a palette colour derived from the name.
template <std::size_t N>
Rgb lookup_colour(const std::array<NamedColour, N>& table, std::string_view name, std::size_t palette_shift) noexcept {
  for (const auto& e : table)
    if (e.name == name) return e.colour;
  return palette(fnv1a(name) + palette_shift);
}

Rgb category_colour(std::string_view category) noexcept {
  static constexpr std::array<NamedColour, 9> kFixed{{{"office", {31, 119, 180}},
                                                      {"lab", {214, 39, 40}},
                                                      {"conference", {148, 103, 189}},
                                                      {"kitchen", {255, 127, 14}},
                                                      {"lounge", {44, 160, 44}},
                                                      {"printer", {140, 86, 75}},
                                                      {"mail", {227, 119, 194}},
                                                      {"reception", {188, 189, 34}},
                                                      {"corridor", {160, 160, 160}}}};
  return lookup_colour(kFixed, category, 0);
}

Rgb target_colour(std::string_view target) noexcept {
  static constexpr std::array<NamedColour, 10> kFixed{{{"person", {230, 0, 126}},
                                                       {"food", {255, 140, 0}},
                                                       {"mail", {0, 120, 255}},
                                                       {"stapler", {120, 0, 200}},
                                                       {"package", {150, 90, 20}},
                                                       {"laptop", {255, 215, 0}},
                                                       {"coffee", {100, 50, 20}},
                                                       {"whiteboard", {0, 200, 200}},
                                                       {"umbrella", {0, 150, 80}},
                                                       {"printer_paper", {170, 170, 255}}}};
  return lookup_colour(kFixed, target, 3);
}

Rgb darker(Rgb c, double factor) noexcept {
  factor = std::clamp(factor, 0.0, 1.0);
  auto f = [factor](std::uint8_t v) { return static_cast<std::uint8_t>(std::lround(v * factor)); };
  return {f(c.r), f(c.g), f(c.b)};
}

void draw_semantics(Image& image, const MapView& view, const world::SemanticMap& semantics,
                    const SemanticStyle& style) {
  if (style.locations) {
    for (const auto& l : semantics.locations)
      for (const auto& p : l.area) fill_polygon(image, view, p, category_colour(l.category), style.location_alpha);
    for (const auto& l : semantics.locations)
      for (const auto& p : l.area)
        draw_outline(image, view, p, darker(category_colour(l.category), 0.6), style.outline_thickness);
  }
  if (style.structures) {
    for (const auto& s : semantics.structures) {
      Rgb c = style.wall;
      int thickness = 1;
      switch (s.kind) {
        case world::StructureKind::Wall:
          break;
        case world::StructureKind::Window:
          c = style.window;
          thickness = style.structure_thickness;
          break;
        case world::StructureKind::Door:
          c = s.open ? style.door_open : style.door_closed;
          thickness = style.structure_thickness;
          break;
        case world::StructureKind::Furniture:
          c = style.furniture;
          break;
      }
      if (s.line) draw_polyline(image, view, *s.line, c, thickness);
      if (s.polygon) {
        if (s.kind == world::StructureKind::Furniture) fill_polygon(image, view, *s.polygon, c, 0.3);
        draw_outline(image, view, *s.polygon, c, thickness);
      }
    }
  }
  if (style.targets) {
    for (const auto& t : semantics.targets) {
      const Rgb c = target_colour(t.target);
      if (t.point) {
        draw_point(image, view, *t.point, style.target_radius_px + 1.0, {0, 0, 0});
        draw_point(image, view, *t.point, style.target_radius_px, c);
      }
      if (t.polygon) draw_outline(image, view, *t.polygon, c, 1);
    }
  }
  if (style.labels) {
    for (const auto& l : semantics.locations) {
      const world::BoundingBox box = world::bounding_box(l.area);
      if (box.empty()) continue;
      const Eigen::Vector2d centre = 0.5 * (box.min + box.max);
      if (!world::contains(l.area, centre)) continue;
      const int w = text_width(l.id, style.label_scale), h = text_height(style.label_scale);
      const double box_w = (box.max.x() - box.min.x()) * view.pixels_per_metre();
      const double box_h = (box.max.y() - box.min.y()) * view.pixels_per_metre();
      if (w + 2 > box_w || h + 2 > box_h) continue;
      const Eigen::Vector2d p = view.to_pixel(centre);
      draw_text(image, static_cast<int>(std::lround(p.x() - w / 2.0)), static_cast<int>(std::lround(p.y() - h / 2.0)),
                l.id, darker(category_colour(l.category), 0.45), style.label_scale);
    }
  }
}

}  // namespace qaview::render
