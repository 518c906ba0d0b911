// Maps as nav2 loads them (qaview/world/occupancy_map.hpp): nav2_map_server's own unit-test map
// (testmap.yaml with the same 10 x 10 picture as PGM, PNG and BMP, origin [2.0, 3.0, 1.0]) gives
// the cell values its test expects at the map-frame positions of the rotated grid; the other
// formats GraphicsMagick reads (JPEG, TIFF, GIF, palette BMP, PPM) load; yaw round-trips through
// save; the rotated MapGeometry transforms.
//
// The three test-map images are recreated here from the values of nav2's test
// (nav2_map_server/test/test_constants.cpp: 0 = a white pixel, 100 = a black one), in the
// encodings of nav2's files: an 8-bit grey PGM of 254 / 0, an 8-bit RGB PNG and a 24-bit BMP of
// 255 / 0.

#include <catch2/catch.hpp>

#include <Magick++.h>

#include <cmath>
#include <cstdint>
#include <numbers>
#include <string>
#include <vector>

#include "map_images.hpp"
#include "qaview/core/error.hpp"
#include "qaview/world/occupancy_map.hpp"
#include "test_support.hpp"

using qaview::FormatError;
using qaview::test::TempDir;
using namespace qaview::test::images;
using namespace qaview::world;

namespace {

// The OccupancyGrid nav2's test expects (g_valid_image_content): row-major, the lower-left cell
// first, i.e. value(cx, cy) = kNav2Content[10 · cy + cx].
// clang-format off
const std::vector<int> kNav2Content = {
      0,   0,   0,   0, 0, 0,   0,   0,   0, 0,
    100, 100, 100, 100, 0, 0, 100, 100, 100, 0,
    100, 100, 100, 100, 0, 0, 100, 100, 100, 0,
    100,   0,   0,   0, 0, 0,   0,   0,   0, 0,
    100,   0,   0,   0, 0, 0,   0,   0,   0, 0,
    100,   0,   0,   0, 0, 0, 100, 100,   0, 0,
    100,   0,   0,   0, 0, 0, 100, 100,   0, 0,
    100,   0,   0,   0, 0, 0, 100, 100,   0, 0,
    100,   0,   0,   0, 0, 0, 100, 100,   0, 0,
    100,   0,   0,   0, 0, 0,   0,   0,   0, 0,
};
// clang-format on
constexpr int kSide = 10;

/// testmap.yaml (nav2_map_server/test), naming `image`.
std::string nav2_yaml(const std::string& image) {
  return "image: \"" + image +
         "\"\nresolution: 0.1\norigin: [2.0, 3.0, 1.0]\noccupied_thresh: 0.65\nfree_thresh: 0.196\n"
         "negate: 0\nmode: \"trinary\"\n";
}

/// The picture, top row first: a pixel is `dark` where the expected cell is 100, else `light`.
std::vector<std::uint8_t> nav2_picture(std::uint8_t light, std::uint8_t dark) {
  std::vector<std::uint8_t> grey;
  for (int y = 0; y < kSide; ++y)
    for (int x = 0; x < kSide; ++x) grey.push_back(kNav2Content[(kSide - 1 - y) * kSide + x] == 100 ? dark : light);
  return grey;
}

std::vector<std::uint8_t> to_rgb(const std::vector<std::uint8_t>& grey) {
  std::vector<std::uint8_t> rgb;
  for (const auto g : grey) rgb.insert(rgb.end(), {g, g, g});
  return rgb;
}

Bytes nav2_pgm() {
  const auto grey = nav2_picture(254, 0);
  return pgm_p5(kSide, kSide, 255, std::vector<int>(grey.begin(), grey.end()));
}

Bytes nav2_png() {
  const auto rgb = to_rgb(nav2_picture(255, 0));
  std::vector<Bytes> rows;
  for (int y = 0; y < kSide; ++y) rows.emplace_back(rgb.begin() + y * 3 * kSide, rgb.begin() + (y + 1) * 3 * kSide);
  return png(kSide, kSide, 8, 2, rows);  // colour type 2: RGB
}

Bytes nav2_bmp() {
  return bmp24(kSide, kSide, to_rgb(nav2_picture(255, 0)));
}

/// Map-frame metres of the centre of cell (cx, cy) of testmap.yaml, worked out by hand:
/// (2, 3) + R(1 rad) · (0.1 · (cx + 0.5), 0.1 · (cy + 0.5)).
Eigen::Vector2d nav2_cell_centre(int cx, int cy) {
  const double u = 0.1 * (cx + 0.5), v = 0.1 * (cy + 0.5);
  return {2.0 + std::cos(1.0) * u - std::sin(1.0) * v, 3.0 + std::sin(1.0) * u + std::cos(1.0) * v};
}

/// Encodes a grey picture (top row first) with GraphicsMagick in `magick` (e.g. "JPEG").
Bytes encode(const std::vector<std::uint8_t>& grey, int w, int h, const char* magick, unsigned depth = 8) {
  Magick::InitializeMagick(nullptr);
  Magick::Image img(static_cast<unsigned>(w), static_cast<unsigned>(h), "I", Magick::CharPixel, grey.data());
  img.magick(magick);
  img.depth(depth);
  img.quality(100);
  Magick::Blob blob;
  img.write(&blob);
  const auto* data = static_cast<const std::uint8_t*>(blob.data());
  return Bytes(data, data + blob.length());
}

OccupancyMap load(const TempDir& dir, const std::string& image_name, const Bytes& image, const std::string& yaml,
                  MapLoadOptions options = {}) {
  write_bytes(dir / image_name, image);
  write_text(dir / "map.yaml", yaml);
  return load_occupancy_map(dir / "map.yaml", options);
}

}  // namespace

TEST_CASE("nav2's test map as PGM, PNG and BMP with yaw 1 rad has the values its test expects where it expects them",
          "[occupancy_map][nav2]") {
  TempDir dir;
  const std::vector<std::pair<std::string, Bytes>> images = {
      {"testmap.pgm", nav2_pgm()}, {"testmap.png", nav2_png()}, {"testmap.bmp", nav2_bmp()}};
  for (const auto flavor : {MapServerFlavor::Nav2, MapServerFlavor::Ros1}) {
    for (const auto& [name, bytes] : images) {
      INFO(name << (flavor == MapServerFlavor::Ros1 ? " (ROS 1)" : " (nav2)"));
      MapLoadOptions options;
      options.flavor = flavor;
      const auto m = load(dir, name, bytes, nav2_yaml(name), options);
      // verifyMapMsg: resolution, size, every value in OccupancyGrid order.
      CHECK(m.resolution() == 0.1);
      REQUIRE(m.width() == kSide);
      REQUIRE(m.height() == kSide);
      std::vector<int> values(m.values().begin(), m.values().end());
      CHECK(values == kNav2Content);
      // The pose: origin [2.0, 3.0] and yaw 1 rad.
      CHECK(m.geometry().origin == Eigen::Vector2d(2.0, 3.0));
      CHECK(m.geometry().yaw == 1.0);
      // Each cell is where the rotated grid puts it in the map frame.
      for (int cy = 0; cy < kSide; ++cy)
        for (int cx = 0; cx < kSide; ++cx) {
          const Eigen::Vector2d p = nav2_cell_centre(cx, cy);
          CHECK((m.geometry().cell_center(cx, cy) - p).norm() < 1e-12);
          const Eigen::Vector2i c = m.geometry().world_to_cell(p);
          REQUIRE(c == Eigen::Vector2i(cx, cy));
          CHECK(m.value(c.x(), c.y()) == kNav2Content[static_cast<std::size_t>(kSide * cy + cx)]);
        }
    }
  }
  // Two map-frame points worked out by hand. The grid's x axis points along (cos 1, sin 1) =
  // (0.5403, 0.8415), its y axis along (-0.8415, 0.5403). 0.95 m along x and 0.15 m along y from
  // the origin is cell (9, 1), free. The point (2.95, 3.15), where that cell would be with the
  // yaw ignored, lies 0.95·0.5403 + 0.15·0.8415 = 0.6395 m along the grid's x axis and
  // -0.95·0.8415 + 0.15·0.5403 = -0.7184 m along its y axis: cell (6, -8), outside.
  const auto m = load(dir, "testmap.png", nav2_png(), nav2_yaml("testmap.png"));
  const Eigen::Vector2d inside(2.0 + 0.95 * 0.5403023058681398 - 0.15 * 0.8414709848078965,
                               3.0 + 0.95 * 0.8414709848078965 + 0.15 * 0.5403023058681398);
  CHECK(m.geometry().world_to_cell(inside) == Eigen::Vector2i(9, 1));
  CHECK(m.state(9, 1) == CellState::Free);
  const Eigen::Vector2i ignored = m.geometry().world_to_cell({2.95, 3.15});
  CHECK(ignored == Eigen::Vector2i(6, -8));  // floor(6.395), floor(-7.184)
  CHECK_FALSE(m.geometry().contains(ignored.x(), ignored.y()));
  // Cell (0, 1) is occupied; its centre (0.05, 0.15) along the grid's axes.
  const Eigen::Vector2d wall(2.0 + 0.05 * 0.5403023058681398 - 0.15 * 0.8414709848078965,
                             3.0 + 0.05 * 0.8414709848078965 + 0.15 * 0.5403023058681398);
  const Eigen::Vector2i w = m.geometry().world_to_cell(wall);
  CHECK(w == Eigen::Vector2i(0, 1));
  CHECK(m.state(w.x(), w.y()) == CellState::Occupied);
}

TEST_CASE("saving writes the yaw back: nav2's test map round-trips with origin [2.0, 3.0, 1.0]",
          "[occupancy_map][nav2][save]") {
  TempDir dir;
  const auto m = load(dir, "testmap.bmp", nav2_bmp(), nav2_yaml("testmap.bmp"));
  save_occupancy_map(m, dir / "saved.yaml");
  const auto text = read_bytes(dir / "saved.yaml");
  CHECK_THAT(std::string(text.begin(), text.end()), Catch::Contains("origin: [2.0, 3.0, 1.0]"));
  const auto back = load_occupancy_map(dir / "saved.yaml");
  CHECK(back.geometry().yaw == 1.0);
  CHECK(back.geometry().origin == m.geometry().origin);
  CHECK(back.values() == m.values());
  // A yaw that is no short decimal survives exactly too.
  MapGeometry g = m.geometry();
  g.yaw = -std::numbers::pi / 7;
  save_occupancy_map(OccupancyMap(g, m.values()), dir / "odd.yaml");
  CHECK(load_occupancy_map(dir / "odd.yaml").geometry().yaw == g.yaw);
  // A non-finite yaw is refused before anything is written.
  g.yaw = std::nan("");
  CHECK_THROWS_AS(save_occupancy_map(OccupancyMap(g, m.values()), dir / "bad.yaml"), qaview::InvalidArgument);
  CHECK_FALSE(std::filesystem::exists(dir / "bad.yaml"));
}

TEST_CASE("every format GraphicsMagick reads loads with the same per-pixel rules", "[occupancy_map][formats]") {
  TempDir dir;
  // The greys of the trinary test of test_occupancy_map.cpp: 0 -> 100, 254 -> 0, 205 -> -1,
  // 255 -> 0, 89 -> 100 (occ 0.65098), 90 -> -1 (occ 0.64706).
  const std::vector<std::uint8_t> grey = {0, 254, 205, 255, 89, 90};
  const std::vector<int> expected = {100, 0, -1, 0, 100, -1};
  const auto image_order = [](const OccupancyMap& m) {
    std::vector<int> out;
    for (int cy = m.height() - 1; cy >= 0; --cy)
      for (int cx = 0; cx < m.width(); ++cx) out.push_back(m.value(cx, cy));
    return out;
  };
  for (const char* magick : {"TIFF", "BMP", "BMP3", "PPM", "PGM", "PNG"}) {
    INFO(magick);
    const auto m = load(dir, "m.img", encode(grey, 3, 2, magick), nav2_yaml("m.img"));
    CHECK(image_order(m) == expected);
  }
  // GraphicsMagick's GIF writer keeps 0, 254, 205 and 89 but writes 255 and 90 as 254 and 89:
  // the GIF gets greys that survive it.
  {
    const auto m = load(dir, "m.gif", encode({0, 254, 205, 254, 89, 205}, 3, 2, "GIF"), nav2_yaml("m.gif"));
    CHECK(image_order(m) == expected);
  }
  // 16-bit TIFF: the quanta are the samples (52685 = 205·257 -> -1).
  {
    const auto m = load(dir, "m.tif", encode(grey, 3, 2, "TIFF", 16), nav2_yaml("m.tif"));
    CHECK(image_order(m) == expected);
  }
  // JPEG is lossy: 8 x 8 blocks of black and white (each block one JPEG unit) stay far from the
  // thresholds at quality 100.
  {
    std::vector<std::uint8_t> blocks(16 * 8);
    for (int y = 0; y < 8; ++y)
      for (int x = 0; x < 16; ++x) blocks[static_cast<std::size_t>(16 * y + x)] = x < 8 ? 0 : 255;
    const auto m = load(dir, "m.jpg", encode(blocks, 16, 8, "JPEG"), nav2_yaml("m.jpg"));
    REQUIRE(m.width() == 16);
    REQUIRE(m.height() == 8);
    for (int cy = 0; cy < 8; ++cy)
      for (int cx = 0; cx < 16; ++cx) CHECK(m.value(cx, cy) == (cx < 8 ? 100 : 0));
  }
}

TEST_CASE("images GraphicsMagick cannot decode, and formats qaview does not read, are FormatErrors",
          "[occupancy_map][formats][errors]") {
  TempDir dir;
  const auto error = [&](const Bytes& image) {
    write_bytes(dir / "m.img", image);
    write_text(dir / "map.yaml", nav2_yaml("m.img"));
    try {
      load_occupancy_map(dir / "map.yaml");
    } catch (const FormatError& e) {
      CHECK(e.path() == (dir / "m.img").string());
      return e;
    }
    FAIL("no FormatError");
    return FormatError("", "", "");
  };
  // A JPEG cut in half: GraphicsMagick's reason, at "pixel data".
  std::vector<std::uint8_t> grey(64 * 64);
  for (std::size_t i = 0; i < grey.size(); ++i) grey[i] = static_cast<std::uint8_t>(i * 37);
  auto jpeg = encode(grey, 64, 64, "JPEG");
  jpeg.resize(jpeg.size() / 2);
  auto e = error(jpeg);
  CHECK(e.where() == "pixel data");
  CHECK_THAT(e.what(), Catch::Contains("GraphicsMagick cannot decode the JPEG image"));
  // A BMP header and nothing else.
  e = error(Bytes{'B', 'M', 0, 0, 0, 0});
  CHECK(e.where() == "header");
  CHECK_THAT(e.what(), Catch::Contains("BMP"));
  // PostScript, SVG and anything else GraphicsMagick might hand to an external program are not
  // images qaview reads: refused from their first bytes.
  for (const std::string text : {"%!PS-Adobe-3.0\n", "<svg xmlns=\"http://www.w3.org/2000/svg\"/>", "%PDF-1.4"}) {
    e = error(Bytes(text.begin(), text.end()));
    CHECK(e.where() == "header");
    CHECK_THAT(e.what(), Catch::Contains("not an image qaview reads"));
  }
  // A TIFF whose header claims more cells than the limit is refused from the header.
  const auto tiff = encode(std::vector<std::uint8_t>(20 * 10, 128), 20, 10, "TIFF");
  write_bytes(dir / "m.img", tiff);
  MapLoadOptions small;
  small.max_cells = 199;
  try {
    load_occupancy_map(dir / "map.yaml", small);
    FAIL("no FormatError");
  } catch (const FormatError& f) {
    CHECK(f.where() == "header");
    CHECK_THAT(f.what(), Catch::Contains("200") && Catch::Contains("max_cells"));
  }
}

TEST_CASE("a rotated grid: cells and map-frame metres through MapGeometry only", "[occupancy_map][geometry]") {
  MapGeometry g;
  g.width = 7;
  g.height = 5;
  g.resolution = 0.2;
  g.origin = {-1.5, 4.0};
  g.yaw = 2.0;
  const Eigen::Vector2d ux(std::cos(2.0), std::sin(2.0)), uy(-std::sin(2.0), std::cos(2.0));
  for (int cy = 0; cy < g.height; ++cy)
    for (int cx = 0; cx < g.width; ++cx) {
      const Eigen::Vector2d c = g.origin + 0.2 * (cx + 0.5) * ux + 0.2 * (cy + 0.5) * uy;
      CHECK((g.cell_center(cx, cy) - c).norm() < 1e-12);
      CHECK(g.world_to_cell(c) == Eigen::Vector2i(cx, cy));
      // Just inside the cell's corners.
      CHECK(g.world_to_cell(c + 0.099 * (ux + uy)) == Eigen::Vector2i(cx, cy));
      CHECK(g.world_to_cell(c - 0.099 * (ux + uy)) == Eigen::Vector2i(cx, cy));
      CHECK(g.world_to_cell(c + 0.101 * ux) == Eigen::Vector2i(cx + 1, cy));
      CHECK(g.world_to_cell(c - 0.101 * uy) == Eigen::Vector2i(cx, cy - 1));
    }
  // to_grid / from_grid and to_aligned / from_aligned are inverses.
  const Eigen::Vector2d p(0.3, 2.9);
  CHECK((g.from_grid(g.to_grid(p)) - p).norm() < 1e-12);
  CHECK((g.from_aligned(g.to_aligned(p)) - p).norm() < 1e-12);
  CHECK((g.to_grid(p) - (g.to_aligned(p) - g.origin) / 0.2).norm() < 1e-12);
  // Corners: counter-clockwise from the origin; bounds hold them.
  const auto corners = g.corners();
  REQUIRE(corners.size() == 4);
  CHECK((corners[0] - g.origin).norm() < 1e-12);
  CHECK((corners[1] - (g.origin + 7 * 0.2 * ux)).norm() < 1e-12);
  CHECK((corners[2] - (g.origin + 7 * 0.2 * ux + 5 * 0.2 * uy)).norm() < 1e-12);
  CHECK(signed_area(corners) == Approx(1.4 * 1.0));
  const BoundingBox b = g.bounds();
  for (const auto& c : corners) CHECK((c.array() >= b.min.array() - 1e-12).all());
  CHECK(b.min.x() == Approx(g.origin.x() + 7 * 0.2 * ux.x() + 5 * 0.2 * uy.x()));
  // Angles turn with the grid.
  CHECK(g.to_grid_angle(2.5) == Approx(0.5));
  CHECK(g.from_grid_angle(0.5) == Approx(2.5));
  // With yaw 0 the transforms are the plain formulas, bit for bit.
  MapGeometry a = g.aligned();
  CHECK(a.yaw == 0.0);
  CHECK_FALSE(a.rotated());
  const Eigen::Vector2d q(-0.77, 4.33);
  CHECK(a.to_aligned(q) == q);
  CHECK(a.to_grid(q) == Eigen::Vector2d((q.x() - a.origin.x()) / 0.2, (q.y() - a.origin.y()) / 0.2));
  CHECK(a.cell_center(3, 2) == a.origin + 0.2 * Eigen::Vector2d(3.5, 2.5));
}
