// Tests of M2D (qaview/world/occupancy_map.hpp): every map_server mode on tiny images whose cells
// are worked out by hand from nav2_map_server's (and ROS 1 map_server's) rules, every error case,
// the cell <-> world transforms and save -> load round trips.
//
// Notation in the comments: an 8-bit sample v is the GraphicsMagick quantum 257·v, so for grey
// pixels shade = v / 255 and occ = 1 - v/255 (negate: occ = v/255). Thresholds are strict:
// occupied when occupied_thresh < occ, free when occ < free_thresh.

#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "map_images.hpp"
#include "qaview/core/error.hpp"
#include "qaview/world/occupancy_map.hpp"
#include "test_support.hpp"

using qaview::FormatError;
using qaview::InvalidArgument;
using qaview::IoError;
using qaview::test::TempDir;
using namespace qaview::test::images;
using namespace qaview::world;

namespace {

std::string yaml_text(const std::string& image, const std::string& extra = "", double occupied = 0.65,
                      double free = 0.196, int negate = 0) {
  return "image: " + image + "\nresolution: 0.5\norigin: [-1.0, 2.0, 0.0]\nnegate: " + std::to_string(negate) +
         "\noccupied_thresh: " + std::to_string(occupied) + "\nfree_thresh: " + std::to_string(free) + "\n" + extra;
}

/// Writes map.yaml + the image into `dir` and loads it.
OccupancyMap load(const TempDir& dir, const std::string& image_name, const Bytes& image, const std::string& yaml,
                  MapLoadOptions options = {}) {
  write_bytes(dir / image_name, image);
  write_text(dir / "map.yaml", yaml);
  return load_occupancy_map(dir / "map.yaml", options);
}

/// Values of the map in image order (top row first), to compare with the image samples.
std::vector<int> image_order(const OccupancyMap& m) {
  std::vector<int> out;
  for (int cy = m.height() - 1; cy >= 0; --cy)
    for (int cx = 0; cx < m.width(); ++cx) out.push_back(m.value(cx, cy));
  return out;
}

}  // namespace

// ------------------------------------------------------------------ trinary, negate, P5/P2

TEST_CASE("trinary mode reads P5 and P2 greys with strict thresholds", "[occupancy_map]") {
  TempDir dir;
  // occupied 0.65, free 0.196.
  //   v=0   occ 1                 > 0.65  -> 100
  //   v=254 occ 1/255   = 0.0039  < 0.196 -> 0
  //   v=205 occ 50/255  = 0.19608 in between -> -1 (the saved "unknown" grey)
  //   v=255 occ 0                 -> 0
  //   v=89  occ 166/255 = 0.65098 > 0.65 -> 100
  //   v=90  occ 165/255 = 0.64706 in between -> -1
  const std::vector<int> px = {0, 254, 205, 255, 89, 90};
  const std::vector<int> expected = {100, 0, -1, 0, 100, -1};
  for (const bool ascii : {false, true}) {
    const auto m = load(dir, "m.pgm", ascii ? pgm_p2(3, 2, 255, px) : pgm_p5(3, 2, 255, px), yaml_text("m.pgm"));
    CHECK(m.width() == 3);
    CHECK(m.height() == 2);
    CHECK(m.resolution() == 0.5);
    CHECK(m.geometry().origin == Eigen::Vector2d(-1.0, 2.0));
    CHECK(m.metadata().mode == MapMode::Trinary);
    CHECK(image_order(m) == expected);
    // The image's first row is the top of the map: cy = 1.
    CHECK(m.value(0, 1) == 100);
    CHECK(m.value(1, 1) == 0);
    CHECK(m.value(0, 0) == 0);
    CHECK(m.value(1, 0) == 100);
  }
}

TEST_CASE("negate makes dark pixels free", "[occupancy_map]") {
  TempDir dir;
  // negate: occ = v/255.
  //   v=0   occ 0        -> 0
  //   v=254 occ 0.99608  -> 100
  //   v=205 occ 0.80392  -> 100
  //   v=49  occ 0.19216  < 0.196 -> 0
  //   v=50  occ 0.19608  in between -> -1
  //   v=165 occ 0.64706  in between -> -1
  const std::vector<int> px = {0, 254, 205, 49, 50, 165};
  const auto m = load(dir, "m.pgm", pgm_p5(3, 2, 255, px), yaml_text("m.pgm", "", 0.65, 0.196, 1));
  CHECK(m.metadata().negate);
  CHECK(image_order(m) == std::vector<int>{0, 100, 100, 0, -1, -1});
  // negate also reads as a YAML bool.
  const auto b = load(dir, "m.pgm", pgm_p5(3, 2, 255, px),
                      "image: m.pgm\nresolution: 0.5\norigin: [0, 0, 0]\nnegate: true\noccupied_thresh: 0.65\n"
                      "free_thresh: 0.196\n");
  CHECK(image_order(b) == image_order(m));
}

// ------------------------------------------------------------------ scale

TEST_CASE("scale mode maps in-between shades linearly (nav2: rint(100 ratio), ROS 1: 99 ratio truncated)",
          "[occupancy_map]") {
  TempDir dir;
  // occupied 0.65, free 0.2: ratio = (occ - 0.2) / 0.45.
  //   v=0   occ 1                        -> 100
  //   v=255 occ 0                        -> 0
  //   v=127 occ 128/255 = 0.50196, ratio 0.67102: nav2 rint(67.10) = 67; ROS 1 (int)(66.43) = 66
  //   v=200 occ  55/255 = 0.21569, ratio 0.03486: nav2 rint(3.49)  = 3;  ROS 1 (int)(3.45)  = 3
  //   v=90  occ 165/255 = 0.64706, ratio 0.99346: nav2 rint(99.35) = 99; ROS 1 (int)(98.35) = 98
  //   v=89  occ 166/255 = 0.65098 > 0.65 -> 100 in both
  const std::vector<int> px = {0, 255, 127, 200, 90, 89};
  const auto yaml = yaml_text("m.pgm", "mode: scale\n", 0.65, 0.2);
  const auto nav2 = load(dir, "m.pgm", pgm_p5(3, 2, 255, px), yaml);
  CHECK(nav2.metadata().mode == MapMode::Scale);
  CHECK(image_order(nav2) == std::vector<int>{100, 0, 67, 3, 99, 100});
  MapLoadOptions ros1;
  ros1.flavor = MapServerFlavor::Ros1;
  const auto r1 = load(dir, "m.pgm", pgm_p5(3, 2, 255, px), yaml, ros1);
  CHECK(image_order(r1) == std::vector<int>{100, 0, 66, 3, 98, 100});
  // State: 67 and 99 are occupied (>= 50), 3 is free.
  CHECK(nav2.state(2, 1) == CellState::Occupied);
  CHECK(nav2.state(0, 0) == CellState::Free);
}

// ------------------------------------------------------------------ raw

TEST_CASE("raw mode keeps the pixel value (nav2: 0..100 else -1, ROS 1: the byte, negated, wrapped)",
          "[occupancy_map]") {
  TempDir dir;
  const std::vector<int> px = {0, 37, 100, 101, 255, 205};
  // nav2: round(255 · v/255) = v when v <= 100, else -1; negate is ignored.
  for (const int negate : {0, 1}) {
    const auto m = load(dir, "m.pgm", pgm_p5(3, 2, 255, px), yaml_text("m.pgm", "mode: raw\n", 0.65, 0.196, negate));
    CHECK(m.metadata().mode == MapMode::Raw);
    CHECK(image_order(m) == std::vector<int>{0, 37, 100, -1, -1, -1});
  }
  MapLoadOptions ros1;
  ros1.flavor = MapServerFlavor::Ros1;
  // ROS 1: value = (unsigned char) v, stored into int8: 101 stays 101, 255 -> -1, 205 -> -51.
  const auto r = load(dir, "m.pgm", pgm_p5(3, 2, 255, px), yaml_text("m.pgm", "mode: raw\n"), ros1);
  CHECK(image_order(r) == std::vector<int>{0, 37, 100, 101, -1, -51});
  // ROS 1 with negate: 255 - v = 255, 218, 155, 154, 0, 50 -> int8 -1, -38, -101, -102, 0, 50.
  const auto rn = load(dir, "m.pgm", pgm_p5(3, 2, 255, px), yaml_text("m.pgm", "mode: raw\n", 0.65, 0.196, 1), ros1);
  CHECK(image_order(rn) == std::vector<int>{-1, -38, -101, -102, 0, 50});
}

// ------------------------------------------------------------------ PNG: alpha, RGB, palette, 16 bit

TEST_CASE("PNG grey+alpha: alpha averaged in trinary, unknown when not opaque in scale", "[occupancy_map][png]") {
  TempDir dir;
  // Pixels (grey, alpha): (254,255) (0,255) (0,0) (254,0) (127,255) (127,254)
  const auto image = png(3, 2, 8, 4, {{254, 255, 0, 255, 0, 0}, {254, 0, 127, 255, 127, 254}});
  // nav2 trinary: mean of the quanta R, G, B, A, truncated: 257·(3g + a)/4.
  //   (254,255): 257·1017/4 = 65342.25 -> 65342, shade 0.99706, occ 0.00294 -> 0
  //   (0,255):   257·255/4  = 16383.75 -> 16383, shade 0.24999, occ 0.75001 -> 100
  //   (0,0):     0, occ 1 -> 100
  //   (254,0):   257·762/4  = 48958.5  -> 48958, shade 0.74705, occ 0.25295 -> -1
  //   (127,255): 257·636/4  = 40863    -> shade 0.62353, occ 0.37647 -> -1
  //   (127,254): 257·635/4  = 40798.75 -> 40798, occ 0.37745 -> -1
  const auto t = load(dir, "m.png", image, yaml_text("m.png"));
  CHECK(image_order(t) == std::vector<int>{0, 100, 100, -1, -1, -1});
  // nav2 scale (occupied 0.65, free 0.2): alpha != 255 -> -1 first; else the grey alone.
  //   (254,255): occ 1/255 -> 0;  (0,255): occ 1 -> 100;  (0,0), (254,0), (127,254): -1
  //   (127,255): occ 0.50196, rint(67.10) = 67
  const auto yaml_scale = yaml_text("m.png", "mode: scale\n", 0.65, 0.2);
  const auto s = load(dir, "m.png", image, yaml_scale);
  CHECK(image_order(s) == std::vector<int>{0, 100, -1, -1, 67, -1});
  // ROS 1 scale: SDL expands grey+alpha to RGBA; the thresholds come first, alpha only matters
  // in between, and only alpha == 0 is unknown:
  //   (0,0): occ 1 -> 100;  (254,0): occ 1/255 -> 0;  (127,254): (int)(99·0.67102) = 66
  MapLoadOptions ros1;
  ros1.flavor = MapServerFlavor::Ros1;
  const auto r = load(dir, "m.png", image, yaml_scale, ros1);
  CHECK(image_order(r) == std::vector<int>{0, 100, 100, 0, 66, 66});

  // nav2 truncates the mean to an integer quantum: (0,255) has mean 16383.75 -> 16383, so
  // occ = 1 - 16383/65535 = 0.7500114 > 0.750005 -> 100, where the exact mean (occ 0.75) would
  // give -1. ROS 1 averages bytes as doubles: (0+0+0+255)/4 = 63.75, occ = 0.75 -> -1.
  const auto one = png(1, 1, 8, 4, {{0, 255}});
  const auto yaml_edge = yaml_text("m.png", "", 0.750005, 0.196);
  CHECK(image_order(load(dir, "m.png", one, yaml_edge)) == std::vector<int>{100});
  CHECK(image_order(load(dir, "m.png", one, yaml_edge, ros1)) == std::vector<int>{-1});
}

TEST_CASE("PNG RGB: shade is the mean of the three channels", "[occupancy_map][png]") {
  TempDir dir;
  // nav2: mean of the quanta 257·(r + g + b)/3, truncated.
  //   (255,0,0):     257·255/3 = 21845,    shade 1/3,     occ 0.66667 > 0.65 -> 100
  //   (255,255,0):   257·510/3 = 43690,    shade 2/3,     occ 0.33333 -> -1
  //   (255,255,250): 257·760/3 = 65106.67 -> 65106, shade 0.99345, occ 0.00655 -> 0
  //   (10,20,30):    257·60/3  = 5140,     shade 20/255,  occ 0.92157 -> 100
  const auto image = png(2, 2, 8, 2, {{255, 0, 0, 255, 255, 0}, {255, 255, 250, 10, 20, 30}});
  const auto m = load(dir, "m.png", image, yaml_text("m.png"));
  CHECK(image_order(m) == std::vector<int>{100, -1, 0, 100});
  // ROS 1 gives the same here (mean 85 -> occ 0.66667, 170 -> 0.33333, 253.33 -> 0.00654, 20).
  MapLoadOptions ros1;
  ros1.flavor = MapServerFlavor::Ros1;
  CHECK(image_order(load(dir, "m.png", image, yaml_text("m.png"), ros1)) == std::vector<int>{100, -1, 0, 100});
}

TEST_CASE("PNG RGBA in scale mode excludes alpha from the mean", "[occupancy_map][png]") {
  TempDir dir;
  // (255,255,0,255): occ 1/3, in between: rint(100·(0.33333 - 0.2)/0.45) = rint(29.63) = 30
  // (255,255,0,128): not opaque -> -1
  const auto image = png(2, 1, 8, 6, {{255, 255, 0, 255, 255, 255, 0, 128}});
  const auto m = load(dir, "m.png", image, yaml_text("m.png", "mode: scale\n", 0.65, 0.2));
  CHECK(image_order(m) == std::vector<int>{30, -1});
}

TEST_CASE("PNG palette (with tRNS), 1-bit grey and 16-bit grey", "[occupancy_map][png]") {
  TempDir dir;
  // Palette: 0 black, 1 grey 254, 2 grey 205, 3 white but transparent (tRNS 0).
  const Bytes plte = {0, 0, 0, 254, 254, 254, 205, 205, 205, 255, 255, 255};
  const auto pal = png(4, 1, 8, 3, {{0, 1, 2, 3}}, plte, {255, 255, 255, 0});
  // Trinary with alpha (palette entries 0..2 opaque): (3·0+255)/4 -> occ 0.75 -> 100;
  // (3·254+255)/4 -> 0; (3·205 + 255)/4 = 217.5 -> 257·870/4 = 55897.5 -> 55897, occ 0.14706 -> 0;
  // white, alpha 0: 257·765/4 = 49151.25 -> 49151, occ 0.25 -> -1.
  CHECK(image_order(load(dir, "m.png", pal, yaml_text("m.png"))) == std::vector<int>{100, 0, 0, -1});
  // Without tRNS the palette is plain RGB: 0 -> 100, 254 -> 0, 205 -> -1, 255 -> 0.
  CHECK(image_order(load(dir, "m.png", png(4, 1, 8, 3, {{0, 1, 2, 3}}, plte), yaml_text("m.png"))) ==
        std::vector<int>{100, 0, -1, 0});
  // 1-bit grey 1,0,1 (bits 101xxxxx): 1 expands to 255 (free), 0 to 0 (occupied).
  CHECK(image_order(load(dir, "m.png", png(3, 1, 1, 0, {{0xa0}}), yaml_text("m.png"))) == std::vector<int>{0, 100, 0});
  // 16-bit grey: 65535 -> 0; 0 -> 100; 52685 = 205·257 -> occ 0.19608 -> -1; 12850 -> occ 0.80392 -> 100.
  const auto g16 = png(4, 1, 16, 0, {{0xff, 0xff, 0x00, 0x00, 0xcd, 0xcd, 0x32, 0x32}});
  CHECK(image_order(load(dir, "m.png", g16, yaml_text("m.png"))) == std::vector<int>{0, 100, -1, 100});
  // The same samples in a 16-bit PGM.
  CHECK(image_order(load(dir, "m.pgm", pgm_p5(4, 1, 65535, {65535, 0, 52685, 12850}), yaml_text("m.pgm"))) ==
        std::vector<int>{0, 100, -1, 100});
  // maxval 15 (P2): 15 -> white -> 0; 3 -> quantum 13107, shade 0.2, occ 0.8 -> 100;
  // 12 -> shade 0.8, occ 0.2 (in [0.196, 0.65]) -> -1.
  CHECK(image_order(load(dir, "m.pgm", pgm_p2(3, 1, 15, {15, 3, 12}), yaml_text("m.pgm"))) ==
        std::vector<int>{0, 100, -1});
}

TEST_CASE("parse_occupancy_map reads YAML and image from memory", "[occupancy_map]") {
  const auto image = pgm_p5(3, 2, 255, {0, 254, 205, 255, 89, 90});
  const auto m = parse_occupancy_map(yaml_text("ignored.pgm"), image);
  CHECK(image_order(m) == std::vector<int>{100, 0, -1, 0, 100, -1});
  CHECK(m.metadata().image == "ignored.pgm");
  try {
    parse_occupancy_map(yaml_text("x.pgm"), Bytes{'P', '5', '\n', '3'}, {}, "mem.yaml", "mem.pgm");
    FAIL("no exception");
  } catch (const FormatError& e) {
    CHECK(e.path() == "mem.pgm");
    CHECK(e.where() == "header");
  }
}

// ------------------------------------------------------------------ errors

namespace {

/// Loads and returns the FormatError; fails the test when none (or another type) is thrown.
FormatError format_error(const std::filesystem::path& yaml, MapLoadOptions options = {}) {
  try {
    load_occupancy_map(yaml, options);
  } catch (const FormatError& e) {
    return e;
  }
  FAIL("no FormatError for " << yaml);
  return FormatError("", "", "");
}

}  // namespace

TEST_CASE("missing, mistyped and out-of-range keys are FormatErrors naming the file and the key",
          "[occupancy_map][errors]") {
  TempDir dir;
  write_bytes(dir / "m.pgm", pgm_p5(3, 2, 255, {0, 0, 0, 0, 0, 0}));
  const std::vector<std::string> lines = {"image: m.pgm", "resolution: 0.5",       "origin: [0.0, 0.0, 0.0]",
                                          "negate: 0",    "occupied_thresh: 0.65", "free_thresh: 0.196"};
  const std::vector<std::string> keys = {"image", "resolution", "origin", "negate", "occupied_thresh", "free_thresh"};
  for (std::size_t skip = 0; skip < lines.size(); ++skip) {
    std::string yaml;
    for (std::size_t i = 0; i < lines.size(); ++i)
      if (i != skip) yaml += lines[i] + "\n";
    write_text(dir / "map.yaml", yaml);
    const auto e = format_error(dir / "map.yaml");
    INFO(e.what());
    CHECK(e.path() == (dir / "map.yaml").string());
    CHECK(e.where() == "key '" + keys[skip] + "'");
    CHECK_THAT(e.what(), Catch::Contains("map.yaml") && Catch::Contains("key '" + keys[skip] + "'") &&
                             Catch::Contains("missing"));
  }

  struct Bad {
    std::string replace_line;  // index into lines by key
    std::string with;
    std::string key;
  };
  const std::vector<Bad> bad = {
      {"resolution", "resolution: 0", "resolution"},
      {"resolution", "resolution: -0.05", "resolution"},
      {"resolution", "resolution: abc", "resolution"},
      {"resolution", "resolution: .nan", "resolution"},
      {"origin", "origin: [0.0, 0.0, .nan]", "origin"},  // the yaw: finite, any value
      {"origin", "origin: [0.0, 0.0, -.inf]", "origin"},
      {"origin", "origin: [0.0, 0.0]", "origin"},
      {"origin", "origin: 3", "origin"},
      {"negate", "negate: maybe", "negate"},
      {"occupied_thresh", "occupied_thresh: 1.5", "occupied_thresh"},
      {"free_thresh", "free_thresh: -0.1", "free_thresh"},
      {"free_thresh", "free_thresh: 0.65", "free_thresh"},  // free >= occupied
      {"free_thresh", "free_thresh: 0.7", "free_thresh"},
      {"image", "image: ''", "image"},
      {"image", "image: m.pgm\nmode: ternary", "mode"},
      {"image", "image: m.pgm\nmode: [scale]", "mode"},
  };
  for (const auto& b : bad) {
    std::string yaml;
    for (std::size_t i = 0; i < lines.size(); ++i) yaml += (keys[i] == b.replace_line ? b.with : lines[i]) + "\n";
    write_text(dir / "map.yaml", yaml);
    const auto e = format_error(dir / "map.yaml");
    INFO(b.with << " -> " << e.what());
    CHECK(e.path() == (dir / "map.yaml").string());
    CHECK(e.where().rfind("key '" + b.key + "'", 0) == 0);
    CHECK_THAT(e.what(), Catch::Contains("map.yaml") && Catch::Contains("key '" + b.key + "'"));
  }
  // A non-finite yaw names the element.
  write_text(dir / "map.yaml",
             "image: m.pgm\nresolution: 0.5\norigin: [0, 0, .inf]\nnegate: 0\n"
             "occupied_thresh: 0.65\nfree_thresh: 0.196\n");
  CHECK(format_error(dir / "map.yaml").where() == "key 'origin' element 2");
  CHECK_THAT(format_error(dir / "map.yaml").what(), Catch::Contains("finite"));
  // Any finite yaw loads: the grid is rotated.
  write_text(dir / "map.yaml",
             "image: m.pgm\nresolution: 0.5\norigin: [0, 0, -2.5]\nnegate: 0\n"
             "occupied_thresh: 0.65\nfree_thresh: 0.196\n");
  CHECK(load_occupancy_map(dir / "map.yaml").geometry().yaw == -2.5);
}

TEST_CASE("invalid YAML, missing files and bad options", "[occupancy_map][errors]") {
  TempDir dir;
  write_text(dir / "map.yaml", "image: m.pgm\nresolution: [0.5\n");
  const auto e = format_error(dir / "map.yaml");
  CHECK(e.path() == (dir / "map.yaml").string());
  CHECK_THAT(e.where(), Catch::StartsWith("line "));
  // Deep nesting is refused by yaml-cpp's depth guard, not by a stack overflow.
  write_text(dir / "map.yaml", "image: " + std::string(5000, '[') + std::string(5000, ']') + "\n");
  CHECK_THAT(format_error(dir / "map.yaml").what(), Catch::Contains("nested too deeply"));
  write_text(dir / "map.yaml", "- just\n- a list\n");
  CHECK(format_error(dir / "map.yaml").where() == "document");

  CHECK_THROWS_AS(load_occupancy_map(dir / "absent.yaml"), IoError);

  // A missing image is the YAML's fault: key 'image'.
  write_text(dir / "map.yaml", yaml_text("nothere.pgm"));
  const auto m = format_error(dir / "map.yaml");
  CHECK(m.path() == (dir / "map.yaml").string());
  CHECK(m.where() == "key 'image'");
  CHECK_THAT(m.what(), Catch::Contains("nothere.pgm"));

  MapLoadOptions zero;
  zero.max_cells = 0;
  REQUIRE(zero.validate());
  CHECK(zero.validate()->field == "max_cells");
  CHECK_FALSE(MapLoadOptions{}.validate());
  CHECK_THROWS_AS(load_occupancy_map(dir / "map.yaml", zero), InvalidArgument);
}

TEST_CASE("truncated, malformed and oversized images are FormatErrors naming the image", "[occupancy_map][errors]") {
  TempDir dir;
  write_text(dir / "map.yaml", yaml_text("m.pgm"));
  const auto image_error = [&](const Bytes& image, MapLoadOptions options = {}) {
    write_bytes(dir / "m.pgm", image);
    return format_error(dir / "map.yaml", options);
  };
  const std::string image_path = (dir / "m.pgm").string();

  // P5 of 3 x 2 with only 4 of 6 bytes: row 0 complete, row 1 truncated.
  auto p5 = pgm_p5(3, 2, 255, {0, 0, 0, 0});
  auto e = image_error(p5);
  CHECK(e.path() == image_path);
  CHECK(e.where() == "pixel row 1");
  CHECK_THAT(e.what(), Catch::Contains("truncated"));
  // P2 with 5 of 6 samples: GraphicsMagick's reason (it does not say where).
  e = image_error(pgm_p2(3, 2, 255, {0, 0, 0, 0, 0}));
  CHECK(e.path() == image_path);
  CHECK(e.where() == "pixel data");
  CHECK_THAT(e.what(), Catch::Contains("GraphicsMagick") && Catch::Contains("end-of-file"));
  // A sample above maxval.
  e = image_error(pgm_p2(3, 2, 100, {0, 0, 0, 0, 0, 101}));
  CHECK(e.where() == "pixel data");
  CHECK_THAT(e.what(), Catch::Contains("Corrupt"));
  // Header-only and garbage files.
  CHECK(image_error(Bytes{'P', '5', ' ', '3', ' ', '2'}).where() == "header");
  CHECK(image_error(Bytes{'G', 'I', 'F', '8', '9', 'a'}).where() == "header");
  CHECK(image_error(pgm_p5(0, 2, 255, {})).where() == "header");
  CHECK(image_error(Bytes{}).where() == "header");
  // A truncated PNG: cut inside the IDAT chunk.
  auto full = png(3, 2, 8, 0, {{0, 0, 0}, {255, 255, 255}});
  full.resize(full.size() - 20);
  e = image_error(full);
  CHECK(e.path() == image_path);
  CHECK_THAT(e.what(), Catch::Contains("m.pgm"));
  // A corrupt checksum alone: GraphicsMagick, and so nav2, read the image anyway.
  full = png(3, 2, 8, 0, {{0, 0, 0}, {255, 255, 255}});
  full[29] ^= 0xff;  // a byte of the IHDR CRC
  write_bytes(dir / "m.pgm", full);
  CHECK(load_occupancy_map(dir / "map.yaml").values() == std::vector<std::int8_t>{0, 0, 0, 100, 100, 100});
  // A corrupt zlib stream in IDAT is not an image.
  full = png(3, 2, 8, 0, {{0, 0, 0}, {255, 255, 255}});
  full[41] = 0;  // the zlib header's first byte (IDAT data starts at 8 + 25 + 8)
  e = image_error(full);
  CHECK(e.path() == image_path);
  CHECK(e.where() == "pixel data");

  // Oversized: 6 cells with max_cells = 5.
  MapLoadOptions small;
  small.max_cells = 5;
  e = image_error(pgm_p5(3, 2, 255, {0, 0, 0, 0, 0, 0}), small);
  CHECK(e.path() == image_path);
  CHECK(e.where() == "header");
  CHECK_THAT(e.what(), Catch::Contains("max_cells"));
  // Refused from the header before the pixels are read: a header claiming 100000 x 100000 with no
  // data at all reports the limit, not a truncation (and allocates nothing).
  e = image_error(pgm_p5(100000, 100000, 255, {}));
  CHECK(e.where() == "header");
  CHECK_THAT(e.what(), Catch::Contains("max_cells") && Catch::Contains("10000000000"));
  // The same for a PNG whose IHDR claims 2^31-1 x 2^31-1 pixels.
  auto huge = png(3, 2, 8, 0, {{0, 0, 0}, {255, 255, 255}});
  Bytes ihdr = {'I', 'H', 'D', 'R', 0x7f, 0xff, 0xff, 0xff, 0x7f, 0xff, 0xff, 0xff, 8, 0, 0, 0, 0};
  std::copy(ihdr.begin(), ihdr.end(), huge.begin() + 12);
  const auto crc = crc32(ihdr, 0);
  for (int i = 0; i < 4; ++i) huge[29 + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(crc >> (24 - 8 * i));
  e = image_error(huge);
  CHECK(e.where() == "header");
  CHECK_THAT(e.what(), Catch::Contains("max_cells"));
}

TEST_CASE("images larger than the 64 KiB header prefix: limit from the header, long headers still load",
          "[occupancy_map][errors]") {
  TempDir dir;
  // 300 x 300 = 90000 bytes of pixels: the loader reads a prefix, checks the header, then the rest.
  std::vector<int> px(300 * 300, 254);
  px[0] = 0;                // top-left: occupied, cell (0, 299)
  px[300 * 300 - 1] = 205;  // bottom-right: unknown, cell (299, 0)
  const auto image = pgm_p5(300, 300, 255, px);
  const auto m = load(dir, "m.pgm", image, yaml_text("m.pgm"));
  CHECK(m.value(0, 299) == 100);
  CHECK(m.value(299, 0) == -1);
  CHECK(m.value(150, 150) == 0);
  MapLoadOptions small;
  small.max_cells = 89999;
  const auto e = format_error(dir / "map.yaml", small);
  CHECK(e.where() == "header");
  CHECK_THAT(e.what(), Catch::Contains("90000") && Catch::Contains("max_cells"));
  // A 70 000-byte comment pushes the header past the prefix: still read correctly.
  std::string header = "P5\n#" + std::string(70000, 'c') + "\n2 1\n255\n";
  Bytes long_header(header.begin(), header.end());
  long_header.push_back(0);
  long_header.push_back(254);
  CHECK(image_order(load(dir, "m.pgm", long_header, yaml_text("m.pgm"))) == std::vector<int>{100, 0});
}

// ------------------------------------------------------------------ transforms and states

TEST_CASE("cell <-> world: origin is the lower-left corner, floor, and the image's top row is max y",
          "[occupancy_map][geometry]") {
  MapGeometry g;
  g.width = 4;
  g.height = 3;
  g.resolution = 0.5;
  g.origin = {-1.0, 2.0};
  CHECK(g.world_to_cell({-1.0, 2.0}) == Eigen::Vector2i(0, 0));      // the corner belongs to cell (0, 0)
  CHECK(g.world_to_cell({-0.51, 2.49}) == Eigen::Vector2i(0, 0));    // (0.49/0.5, 0.49/0.5) floor to 0
  CHECK(g.world_to_cell({-0.5, 2.5}) == Eigen::Vector2i(1, 1));      // exactly one cell on
  CHECK(g.world_to_cell({-1.01, 1.99}) == Eigen::Vector2i(-1, -1));  // floor, not truncation
  CHECK(g.world_to_cell({0.99, 3.49}) == Eigen::Vector2i(3, 2));     // (1.99/0.5, 1.49/0.5) -> (3, 2)
  CHECK(g.world_to_cell({1.0, 3.5}) == Eigen::Vector2i(4, 3));       // just outside
  CHECK_FALSE(g.contains(4, 3));
  CHECK(g.cell_center(0, 0).isApprox(Eigen::Vector2d(-0.75, 2.25)));
  CHECK(g.cell_center(3, 2).isApprox(Eigen::Vector2d(0.75, 3.25)));
  for (int cy = 0; cy < g.height; ++cy)
    for (int cx = 0; cx < g.width; ++cx) CHECK(g.world_to_cell(g.cell_center(cx, cy)) == Eigen::Vector2i(cx, cy));
  const auto nan = g.world_to_cell({std::numeric_limits<double>::quiet_NaN(), 1e300});
  CHECK_FALSE(g.contains(nan.x(), nan.y()));
  CHECK(g.index(1, 2) == 9u);  // row-major from cy = 0: 2·4 + 1

  // Row flip on a loaded map: only the image's top-left pixel is black.
  TempDir dir;
  const auto m = load(dir, "m.pgm", pgm_p5(4, 3, 255, {0, 254, 254, 254, 254, 254, 254, 254, 254, 254, 254, 254}),
                      yaml_text("m.pgm"));
  CHECK(m.value(0, 2) == 100);  // top row of the image = cy = height - 1
  CHECK(m.value(0, 0) == 0);
  // The point 0.1 m inside the map's top-left corner (x = ox + 0.1, y = oy + 3·0.5 - 0.1).
  const auto c = m.geometry().world_to_cell({-1.0 + 0.1, 2.0 + 1.5 - 0.1});
  CHECK(c == Eigen::Vector2i(0, 2));
  CHECK(m.state(c.x(), c.y()) == CellState::Occupied);
}

TEST_CASE("cell states from values", "[occupancy_map]") {
  MapGeometry g;
  g.width = 6;
  g.height = 1;
  OccupancyMap m(g, std::vector<std::int8_t>{-1, 0, 49, 50, 100, -51});
  CHECK(m.state(0, 0) == CellState::Unknown);
  CHECK(m.state(1, 0) == CellState::Free);
  CHECK(m.state(2, 0) == CellState::Free);
  CHECK(m.state(3, 0) == CellState::Occupied);
  CHECK(m.state(4, 0) == CellState::Occupied);
  CHECK(m.state(5, 0) == CellState::Unknown);
  CHECK(m.state(-1, 0) == CellState::Unknown);
  CHECK(m.state(6, 0) == CellState::Unknown);
  CHECK(m.state(0, 1) == CellState::Unknown);
  CHECK(OccupancyMap(g).value(2, 0) == kUnknownValue);
  CHECK_THROWS_AS(OccupancyMap(g, std::vector<std::int8_t>(5, 0)), InvalidArgument);
}

// ------------------------------------------------------------------ saving

namespace {

OccupancyMap round_trip(const OccupancyMap& m, const TempDir& dir, const std::string& name = "saved.yaml") {
  save_occupancy_map(m, dir / name);
  return load_occupancy_map(dir / name);
}

void check_same(const OccupancyMap& a, const OccupancyMap& b) {
  CHECK(a.width() == b.width());
  CHECK(a.height() == b.height());
  CHECK(a.resolution() == b.resolution());
  CHECK(a.geometry().origin == b.geometry().origin);
  CHECK(a.geometry().yaw == b.geometry().yaw);
  CHECK(a.values() == b.values());
  CHECK(a.metadata().occupied_thresh == b.metadata().occupied_thresh);
  CHECK(a.metadata().free_thresh == b.metadata().free_thresh);
}

}  // namespace

TEST_CASE("save -> load round trip in trinary mode writes 254 / 0 / 205", "[occupancy_map][save]") {
  TempDir dir;
  MapGeometry g;
  g.width = 3;
  g.height = 2;
  g.resolution = 0.05;
  g.origin = {-3.4000000000000004, -49.650000000000006};  // as in a real map YAML: must survive exactly
  OccupancyMap m(g, std::vector<std::int8_t>{0, 100, -1, -1, 0, 100});
  const auto back = round_trip(m, dir);
  check_same(m, back);
  CHECK(back.metadata().mode == MapMode::Trinary);
  CHECK(back.metadata().image == "saved.pgm");
  // The PGM: header, then the image rows top first, i.e. cy = 1 then cy = 0.
  const auto pgm = read_bytes(dir / "saved.pgm");
  const std::string header = "P5\n3 2\n255\n";
  REQUIRE(pgm.size() == header.size() + 6);
  CHECK(std::string(pgm.begin(), pgm.begin() + static_cast<std::ptrdiff_t>(header.size())) == header);
  CHECK(Bytes(pgm.begin() + static_cast<std::ptrdiff_t>(header.size()), pgm.end()) == Bytes{205, 254, 0, 254, 0, 205});
  // Nothing else (no temporaries) left in the folder.
  int files = 0;
  for ([[maybe_unused]] const auto& entry : std::filesystem::directory_iterator(dir.path())) ++files;
  CHECK(files == 2);
  // Also identical under the ROS 1 rules.
  MapLoadOptions ros1;
  ros1.flavor = MapServerFlavor::Ros1;
  CHECK(load_occupancy_map(dir / "saved.yaml", ros1).values() == m.values());
}

TEST_CASE("save writes scale mode for values 1..99 and they reload identically", "[occupancy_map][save]") {
  TempDir dir;
  // Every value 0..100, for several threshold pairs (including the defaults).
  for (const auto& [occ, fr] :
       std::vector<std::pair<double, double>>{{0.65, 0.196}, {0.9, 0.1}, {0.65, 0.25}, {1.0, 0.0}}) {
    MapGeometry g;
    g.width = 101;
    g.height = 1;
    std::vector<std::int8_t> values;
    for (int v = 0; v <= 100; ++v) values.push_back(static_cast<std::int8_t>(v));
    OccupancyMap m(g, values);
    MapMetadata meta;
    meta.occupied_thresh = occ;
    meta.free_thresh = fr;
    m.set_metadata(meta);
    INFO("occupied " << occ << " free " << fr);
    const auto back = round_trip(m, dir);
    check_same(m, back);
    CHECK(back.metadata().mode == MapMode::Scale);
  }
  // The inverse mapping for the defaults (occupied 0.65, free 0.196): value 50 is written as the grey
  // p nearest occ = 0.196 + 0.5·0.454 = 0.423, i.e. p = 255·(1 - 0.423) = 147.1 -> 147, whose reading is
  // rint(100·((1 - 147/255) - 0.196)/0.454) = rint(50.12) = 50.
  MapGeometry g;
  g.width = 1;
  g.height = 1;
  save_occupancy_map(OccupancyMap(g, std::vector<std::int8_t>{50}), dir / "one.yaml");
  const auto pgm = read_bytes(dir / "one.pgm");
  CHECK(pgm.back() == 147);
}

TEST_CASE("save falls back to raw mode when scale or trinary cannot express the values", "[occupancy_map][save]") {
  TempDir dir;
  MapGeometry g;
  g.width = 4;
  g.height = 1;
  // -1 together with 1..99: a PGM has no alpha, so scale cannot say unknown -> raw, -1 -> 255.
  OccupancyMap m(g, std::vector<std::int8_t>{-1, 0, 42, 100});
  auto back = round_trip(m, dir);
  check_same(m, back);
  CHECK(back.metadata().mode == MapMode::Raw);
  const auto raw = read_bytes(dir / "saved.pgm");
  REQUIRE(raw.size() >= 4);
  CHECK(Bytes(raw.end() - 4, raw.end()) == Bytes{255, 0, 42, 100});
  // Trinary values with free_thresh 0.25: 205 (occ 0.196) would read free -> raw.
  OccupancyMap t(g, std::vector<std::int8_t>{-1, 0, 100, 0});
  MapMetadata meta;
  meta.free_thresh = 0.25;
  t.set_metadata(meta);
  back = round_trip(t, dir);
  check_same(t, back);
  CHECK(back.metadata().mode == MapMode::Raw);
  // Thresholds too close for 100 distinct scale values (occupied 0.5, free 0.45) -> raw.
  OccupancyMap s(g, std::vector<std::int8_t>{0, 13, 77, 100});
  meta.occupied_thresh = 0.5;
  meta.free_thresh = 0.45;
  s.set_metadata(meta);
  back = round_trip(s, dir);
  check_same(s, back);
  CHECK(back.metadata().mode == MapMode::Raw);
}

TEST_CASE("save refuses what it cannot write and leaves nothing behind", "[occupancy_map][save]") {
  TempDir dir;
  MapGeometry g;
  g.width = 2;
  g.height = 1;
  CHECK_THROWS_AS(save_occupancy_map(OccupancyMap(g, std::vector<std::int8_t>{0, 101}), dir / "a.yaml"),
                  InvalidArgument);
  CHECK_THROWS_AS(save_occupancy_map(OccupancyMap(), dir / "a.yaml"), InvalidArgument);
  OccupancyMap bad(g, std::vector<std::int8_t>{0, 0});
  MapMetadata meta;
  meta.free_thresh = 0.7;
  bad.set_metadata(meta);
  CHECK_THROWS_AS(save_occupancy_map(bad, dir / "a.yaml"), InvalidArgument);
  CHECK(std::filesystem::is_empty(dir.path()));
  CHECK_THROWS_AS(save_occupancy_map(OccupancyMap(g, kFreeValue), dir / "no" / "such" / "dir" / "a.yaml"),
                  qaview::Error);
  CHECK(std::filesystem::is_empty(dir.path()));
}
