// world::detail map pixels: how nav2 and ROS 1 map_server read one pixel (hand-computed values
// for each row of the table in map_pixels.hpp), the image's row order, and the greys save
// writes (each reads back as its value).
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>

#include "world/detail/map_pixels.hpp"

using namespace qaview;
using world::MapMetadata;
using world::MapMode;
using world::detail::Nav2Interpreter;
using world::detail::Pixel;
using world::detail::Ros1Interpreter;

namespace {

Pixel grey(std::uint32_t v) {
  Pixel p;
  p.colour = {v, v, v};
  return p;
}

Pixel rgb(std::uint32_t r, std::uint32_t g, std::uint32_t b) {
  Pixel p;
  p.colour = {r, g, b};
  return p;
}

Pixel with_alpha(Pixel p, std::uint32_t a) {
  p.alpha = a;
  p.has_alpha = true;
  return p;
}

MapMetadata meta(MapMode mode, bool negate = false) {
  MapMetadata m;  // occupied_thresh 0.65, free_thresh 0.196
  m.mode = mode;
  m.negate = negate;
  return m;
}

}  // namespace

TEST_CASE("trinary: map_saver's 254 / 0 / 205 read as free / occupied / unknown in both flavours") {
  const auto m = meta(MapMode::Trinary);
  const Nav2Interpreter nav2(m, 255);
  const Ros1Interpreter ros1(m, 255);
  CHECK(nav2(grey(254)) == world::kFreeValue);  // occ = 1 − 65278/65535 = 0.0039
  CHECK(nav2(grey(0)) == world::kOccupiedValue);
  CHECK(nav2(grey(205)) == world::kUnknownValue);  // occ = 50/255 = 0.19608, not < 0.196
  CHECK(ros1(grey(254), 1) == world::kFreeValue);
  CHECK(ros1(grey(0), 1) == world::kOccupiedValue);
  CHECK(ros1(grey(205), 1) == world::kUnknownValue);
  // negate swaps dark and light.
  const auto n = meta(MapMode::Trinary, true);
  CHECK(Nav2Interpreter(n, 255)(grey(0)) == world::kFreeValue);
  CHECK(Ros1Interpreter(n, 255)(grey(254), 1) == world::kOccupiedValue);
}

TEST_CASE("16-bit channels: nav2 keeps the quanta, ROS 1 the high byte") {
  const auto m = meta(MapMode::Trinary);
  // 52700 / 65535 = 0.80415: occ 0.19585 < 0.196 (free); the high byte 205 gives occ 0.19608.
  CHECK(Nav2Interpreter(m, 65535)(grey(52700)) == world::kFreeValue);
  CHECK(Ros1Interpreter(m, 65535)(grey(52700), 1) == world::kUnknownValue);
  // A small PGM maxval scales to the full range in both.
  CHECK(Nav2Interpreter(m, 15)(grey(15)) == world::kFreeValue);
  CHECK(Ros1Interpreter(m, 15)(grey(0), 1) == world::kOccupiedValue);
}

TEST_CASE("grey + alpha in trinary: the alpha joins the mean in both flavours") {
  const auto m = meta(MapMode::Trinary);
  // (3 · 254 + 0) / 4 = 190.5: occ 0.2529, between the thresholds.
  CHECK(Nav2Interpreter(m, 255)(with_alpha(grey(254), 0)) == world::kUnknownValue);
  CHECK(Ros1Interpreter(m, 255)(with_alpha(grey(254), 0), 1) == world::kUnknownValue);
  CHECK(Nav2Interpreter(m, 255)(with_alpha(grey(254), 255)) == world::kFreeValue);
  CHECK(Ros1Interpreter(m, 255)(with_alpha(grey(254), 255), 1) == world::kFreeValue);
}

TEST_CASE("scale, in between: nav2 rint(100 ratio), ROS 1 (unsigned char)(99 ratio)") {
  const auto m = meta(MapMode::Scale);
  // Grey 128: occ = 0.49804 (nav2: 1 − 32896/65535; ROS 1: 127/255), ratio 0.66528.
  CHECK(Nav2Interpreter(m, 255)(grey(128)) == 67);
  CHECK(Ros1Interpreter(m, 255)(grey(128), 1) == 65);
  // Outside the thresholds both give 0 / 100.
  CHECK(Nav2Interpreter(m, 255)(grey(254)) == world::kFreeValue);
  CHECK(Ros1Interpreter(m, 255)(grey(0), 1) == world::kOccupiedValue);
}

TEST_CASE("scale, unknown: nav2 any alpha below the maximum, ROS 1 alpha 0 between the thresholds") {
  const auto m = meta(MapMode::Scale);
  const Nav2Interpreter nav2(m, 255);
  const Ros1Interpreter ros1(m, 255);
  // Black, nearly opaque: nav2 unknown before the thresholds, ROS 1 occupied (alpha out of the mean).
  CHECK(nav2(with_alpha(grey(0), 254)) == world::kUnknownValue);
  CHECK(ros1(with_alpha(grey(0), 254), 1) == world::kOccupiedValue);
  // Grey 128 between the thresholds: ROS 1 unknown only at alpha 0.
  CHECK(ros1(with_alpha(grey(128), 0), 1) == world::kUnknownValue);
  CHECK(ros1(with_alpha(grey(128), 1), 1) == 65);
  CHECK(nav2(with_alpha(grey(128), 255)) == 67);
  // ROS 1 without alpha takes the last byte as alpha: blue 0 makes an RGB pixel unknown.
  // RGB (150, 150, 0): mean 100, occ 0.6078 between the thresholds.
  CHECK(ros1(rgb(150, 150, 0), 3) == world::kUnknownValue);
  CHECK(nav2(rgb(150, 150, 0)) == 91);  // rint(100 · (0.60784 − 0.196) / 0.454)
}

TEST_CASE("nav2 truncates the mean to a quantum") {
  // 16-bit RGB (52690, 52690, 52691): mean 52690.33, truncated to 52690: occ = 0.1960021, not
  // < 0.196 (unknown); the untruncated mean would give 0.1959986 (free).
  const auto m = meta(MapMode::Trinary);
  const Nav2Interpreter nav2(m, 65535);
  CHECK(nav2(rgb(52690, 52690, 52691)) == world::kUnknownValue);
  CHECK(nav2(rgb(52691, 52691, 52691)) == world::kFreeValue);  // occ = 0.1959869
}

TEST_CASE("raw: nav2 round(255 shade) in 0..100 else unknown, negate ignored, ROS 1 the byte, wrapped") {
  const auto m = meta(MapMode::Raw), n = meta(MapMode::Raw, true);
  CHECK(Nav2Interpreter(m, 255)(grey(50)) == 50);
  CHECK(Nav2Interpreter(n, 255)(grey(50)) == 50);
  CHECK(Nav2Interpreter(m, 255)(grey(200)) == world::kUnknownValue);
  CHECK(Ros1Interpreter(m, 255)(grey(50), 1) == 50);
  CHECK(Ros1Interpreter(n, 255)(grey(50), 1) == -51);  // 255 − 50 = 205 as int8
  CHECK(Ros1Interpreter(m, 255)(grey(200), 1) == -56);
}

TEST_CASE("interpret: the image's top row becomes the map's last row, channels as decoded") {
  world::detail::DecodedImage img;
  img.width = 2;
  img.height = 2;
  img.samples = {0, 254, 205, 0};  // top row: black, white; bottom row: 205, black
  const auto m = meta(MapMode::Trinary);
  for (auto flavor : {world::MapServerFlavor::Nav2, world::MapServerFlavor::Ros1}) {
    const auto v = world::detail::interpret(img, m, flavor);
    CHECK(v == std::vector<std::int8_t>{-1, 100, 100, 0});
  }
  // RGBA in scale mode: nav2 unknown unless opaque, then rint(100 · 0.9071); ROS 1 99 · 0.9071.
  world::detail::DecodedImage rgba;
  rgba.width = 1;
  rgba.height = 1;
  rgba.colour_channels = 3;
  rgba.has_alpha = true;
  rgba.samples = {150, 150, 0, 0};
  const auto s = meta(MapMode::Scale);
  CHECK(world::detail::interpret(rgba, s, world::MapServerFlavor::Nav2) == std::vector<std::int8_t>{-1});
  rgba.samples = {150, 150, 0, 255};
  CHECK(world::detail::interpret(rgba, s, world::MapServerFlavor::Nav2) == std::vector<std::int8_t>{91});
  CHECK(world::detail::interpret(rgba, s, world::MapServerFlavor::Ros1) == std::vector<std::int8_t>{89});
}

TEST_CASE("grey_table: every grey save writes reads back as its value under nav2") {
  std::array<bool, 102> none{}, all{}, known{};
  all.fill(true);
  known.fill(true);
  known[0] = false;  // every value but unknown
  for (auto mode : {MapMode::Trinary, MapMode::Scale, MapMode::Raw}) {
    INFO("mode " << static_cast<int>(mode));
    const auto m = meta(mode);
    const auto table = world::detail::grey_table(m, none);
    REQUIRE(table);
    const Nav2Interpreter nav2(m, 255);
    int written = 0;
    for (int v = -1; v <= 100; ++v) {
      const int g = (*table)[static_cast<std::size_t>(v + 1)];
      if (g < 0) continue;
      CHECK(g <= 255);
      CHECK(nav2(grey(static_cast<std::uint32_t>(g))) == v);
      ++written;
    }
    if (mode == MapMode::Trinary) {
      CHECK(written == 3);
      CHECK((*table)[0] == 205);
      CHECK((*table)[1] == 254);
      CHECK((*table)[101] == 0);
      CHECK_FALSE(world::detail::grey_table(m, all));  // 1..99 cannot be written
    } else if (mode == MapMode::Scale) {
      CHECK((*table)[0] == -1);  // an opaque grey is never unknown in scale mode
      CHECK(written == 101);
      CHECK(world::detail::grey_table(m, known));
      CHECK_FALSE(world::detail::grey_table(m, all));
    } else {
      CHECK(written == 102);
      CHECK((*table)[0] == 255);
      CHECK((*table)[51] == 50);
      CHECK(world::detail::grey_table(m, all));
    }
  }
}
