#pragma once
/// @file
/// Pictures of maps: M2D as a grey image, the map-frame ↔ pixel transform, and drawing of map-frame
/// geometry (polygons, polylines, points) and of a whole semantic map on top of it.
///
/// Every later picture (places, viewpoints, visibility) starts from render_occupancy() and draws
/// with the same MapView, so pictures of one map line up:
/// ```cpp
/// const render::MapView view(map.geometry(), 2);          // 2 pixels per cell
/// render::Image img = render::render_occupancy(map, view);
/// render::draw_semantics(img, view, semantics);
/// render::draw_point(img, view, {3.0, 4.5}, 3.0, {255, 0, 0});
/// render::write_png("out.png", img);
/// ```

#include <cstddef>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "qaview/render/image.hpp"
#include "qaview/world/geometry.hpp"
#include "qaview/world/occupancy_map.hpp"
#include "qaview/world/semantic_map.hpp"

namespace qaview::render {

/// The transform between map-frame metres and the pixels of a rendered map: the image shows the
/// whole grid, `scale` pixels per cell, the top row of the image at the grid's maximum y. A
/// rotated grid (MapGeometry::yaw) is drawn in its own frame, so the map frame's axes turn by
/// −yaw in the picture; to_pixel_angle() turns headings the same way.
class MapView {
public:
  /// Throws qaview::InvalidArgument when `scale` < 1 or the geometry is empty.
  explicit MapView(const world::MapGeometry& geometry, int scale = 1);

  /// Image width in pixels (grid width × scale).
  int width() const noexcept { return geometry_.width * scale_; }
  /// Image height in pixels (grid height × scale).
  int height() const noexcept { return geometry_.height * scale_; }
  /// Pixels per cell.
  int scale() const noexcept { return scale_; }
  /// Pixels per metre.
  double pixels_per_metre() const noexcept { return scale_ / geometry_.resolution; }
  const world::MapGeometry& geometry() const noexcept { return geometry_; }

  /// Continuous pixel coordinates (column, row) of a map-frame point: pixel (i, j) covers
  /// [i, i+1) × [j, j+1), so a pixel's centre is at (i + 0.5, j + 0.5). Row 0 is the top.
  Eigen::Vector2d to_pixel(const Eigen::Vector2d& p) const noexcept;
  /// Map-frame metres of continuous pixel coordinates (inverse of to_pixel).
  Eigen::Vector2d to_world(const Eigen::Vector2d& pixel) const noexcept;
  /// The pixel (column, row) containing a map-frame point (may lie outside the image).
  Eigen::Vector2i pixel_of(const Eigen::Vector2d& p) const noexcept;
  /// A map-frame heading (radians, counter-clockwise from +x) as drawn: counter-clockwise from
  /// the image's columns, rows growing downwards (as Image::arrow takes it).
  double to_pixel_angle(double theta) const noexcept { return geometry_.to_grid_angle(theta); }

private:
  world::MapGeometry geometry_;
  int scale_;
};

/// Colours of the occupancy picture; the defaults are map_server's greys.
struct OccupancyStyle {
  Rgb free{254, 254, 254};
  Rgb occupied{0, 0, 0};
  Rgb unknown{205, 205, 205};
};

/// M2D as an image: one `scale`×`scale` block per cell; `scale` values (1..99) shade linearly
/// between free and occupied.
Image render_occupancy(const world::OccupancyMap& map, const MapView& view, const OccupancyStyle& style = {});

/// Draws a polyline through map-frame points, `thickness` pixels wide; `closed` joins the last
/// point to the first.
void draw_polyline(Image& image, const MapView& view, const std::vector<Eigen::Vector2d>& points, Rgb colour,
                   int thickness = 1, bool closed = false);
/// Draws the outer ring and the holes of a polygon.
void draw_outline(Image& image, const MapView& view, const world::Polygon& polygon, Rgb colour, int thickness = 1);
/// Blends `colour` with opacity `alpha` in [0, 1] over every pixel whose centre lies inside the
/// polygon (holes excluded; the even-odd rule of world::contains).
void fill_polygon(Image& image, const MapView& view, const world::Polygon& polygon, Rgb colour, double alpha);
/// Draws a filled disc of `radius_px` pixels at a map-frame point.
void draw_point(Image& image, const MapView& view, const Eigen::Vector2d& p, double radius_px, Rgb colour);

/// The part of `image` (drawn with `view`) that holds the map-frame `points` with `margin_m`
/// metres around them, clamped to the image (at least one pixel); `image` itself when there are
/// no points.
Image cropped_to(const Image& image, const MapView& view, const std::vector<Eigen::Vector2d>& points, double margin_m);

/// A map figure being drawn: the canvas (M2D, and a semantic map over it when given) at `scale`
/// pixels per cell, the view that maps it, and the map-frame points its crop must keep. The run,
/// recall, score and live-map figures all start here.
struct MapFigure {
  MapView view;
  Image image;
  std::vector<Eigen::Vector2d> keep;  ///< what cropped() keeps in the picture

  /// render_occupancy() of `map` with MapView(map.geometry(), scale), then draw_semantics() of
  /// `semantics` when given. Throws InvalidArgument for an empty map or `scale` < 1.
  MapFigure(const world::OccupancyMap& map, int scale, const world::SemanticMap* semantics = nullptr);
  /// Adds the outer rings of `polygons` to `keep`.
  void keep_outlines(const world::MultiPolygon& polygons);
  /// cropped_to(image, view, keep, margin_m): the whole image when `keep` is empty.
  Image cropped(double margin_m) const { return cropped_to(image, view, keep, margin_m); }
};

/// How draw_pose() draws a pose.
struct PoseMarker {
  Rgb colour;
  double radius_px = 3.0;  ///< the disc at the position
  double arrow_px = 8.0;   ///< the arrow along the heading, from the position
  int thickness = 2;       ///< the arrow's width
};
/// Draws a map-frame pose (position, heading `theta`): a disc with an arrow along the heading.
void draw_pose(Image& image, const MapView& view, const Eigen::Vector2d& position, double theta,
               const PoseMarker& marker);

/// How draw_path() draws a path.
struct PathStyle {
  Rgb colour{20, 90, 230};
  int thickness = 2;            ///< the line, pixels
  double arrow_every_m = 0;     ///< > 0: a direction arrow where the path has gone this far past the last one
  double arrow_length_m = 0.5;  ///< the direction arrows' length, metres
  int arrow_thickness = 2;      ///< their width, pixels
  double start_radius_px = 0;   ///< > 0: a ring of this outer radius (white inside, 2/3 of it) at the start
};
/// Draws a map-frame path (a polyline through its points) with the marks `style` asks for.
void draw_path(Image& image, const MapView& view, const std::vector<Eigen::Vector2d>& path, const PathStyle& style);

/// `left` with `right` beside it: `right` resized to `right_height` pixels tall (its aspect kept),
/// `gap` pixels right of `left`, its top at row `right_top`; white where neither is. `left` alone
/// when `right` is empty.
Image beside(const Image& left, const Image& right, int right_height, int right_top = 0, int gap = 12);

/// Draws `text` in a 3 × 5-pixel capital font (letters, digits, `_`, `-`, `.`, space; anything
/// else as `?`), each glyph scaled by `scale` ≥ 1, with its top-left corner at pixel (x, y).
void draw_text(Image& image, int x, int y, std::string_view text, Rgb colour, int scale = 1);
/// Width in pixels of draw_text()'s rendering of `text` (4 · scale per glyph, less the last gap).
int text_width(std::string_view text, int scale = 1) noexcept;
/// Height in pixels of draw_text()'s rendering (5 · scale).
inline int text_height(int scale = 1) noexcept {
  return 5 * scale;
}

/// The i-th colour of a fixed palette of well-separated, saturated colours (cycles after 12).
Rgb palette(std::size_t i) noexcept;
/// A colour for a location category (`office`, `lab`, `kitchen`, `corridor`, ...): fixed for the
/// common ones, a palette colour derived from the name for the others. Deterministic.
Rgb category_colour(std::string_view category) noexcept;
/// A colour for a target symbol (`person`, `food`, ...), deterministic like category_colour().
Rgb target_colour(std::string_view target) noexcept;
/// `c` scaled towards black by `factor` in [0, 1] (0 = black, 1 = unchanged).
Rgb darker(Rgb c, double factor) noexcept;

/// What draw_semantics() draws, and how.
struct SemanticStyle {
  double location_alpha = 0.35;   ///< tint opacity of location areas, [0, 1]
  int outline_thickness = 1;      ///< location outlines, pixels
  int structure_thickness = 3;    ///< windows and doors, pixels
  double target_radius_px = 3.0;  ///< target Gaussian centres, pixels
  bool locations = true, structures = true, targets = true;
  bool labels = true;           ///< location ids at their centres, where they fit
  int label_scale = 1;          ///< glyph scale of the labels (1 = 3 × 5 pixels)
  Rgb wall{90, 90, 110};        ///< `wall` structures (thin)
  Rgb window{0, 190, 255};      ///< `window` structures
  Rgb door_open{0, 170, 0};     ///< `door` structures, state open
  Rgb door_closed{220, 0, 0};   ///< `door` structures, state closed
  Rgb furniture{150, 100, 50};  ///< furniture outlines
};

/// Draws a semantic map over a rendered map: location areas tinted with their category colour and
/// outlined in a darker shade, then furniture, walls, windows and doors, then target priors
/// (Gaussian centres as dots, uniform polygons outlined) in their target colour, then each
/// location's id centred on its bounding box when the label fits inside the box and its centre
/// lies in the location.
void draw_semantics(Image& image, const MapView& view, const world::SemanticMap& semantics,
                    const SemanticStyle& style = {});

}  // namespace qaview::render
