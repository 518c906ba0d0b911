// Image helpers for composed pictures: crop, paste, bilinear resize.
#include <catch2/catch.hpp>

#include <cstdint>
#include <string>
#include <vector>

#include "qaview/core/error.hpp"
#include "qaview/render/image.hpp"

using namespace qaview::render;

TEST_CASE("cropped keeps the rectangle, clamped to the image") {
  Image img(10, 8, {0, 0, 0});
  img.set(3, 2, {255, 0, 0});
  const Image c = img.cropped(3, 2, 5, 4);
  REQUIRE(c.width() == 3);
  REQUIRE(c.height() == 3);
  CHECK(c.at(0, 0) == Rgb{255, 0, 0});
  CHECK(img.cropped(-5, -5, 100, 100).width() == 10);
  CHECK(img.cropped(20, 20, 30, 30).width() == 0);
}

TEST_CASE("paste copies another image and drops what falls outside") {
  Image big(6, 6, {0, 0, 0});
  const Image small(3, 3, {9, 9, 9});
  big.paste(small, 4, 4);
  CHECK(big.at(4, 4) == Rgb{9, 9, 9});
  CHECK(big.at(5, 5) == Rgb{9, 9, 9});
  CHECK(big.at(3, 3) == Rgb{0, 0, 0});
}

TEST_CASE("resized interpolates bilinearly and keeps uniform colours") {
  Image grad(2, 1);
  grad.set(0, 0, {0, 0, 0});
  grad.set(1, 0, {200, 100, 50});
  const Image r = grad.resized(4, 1);
  CHECK(r.at(0, 0) == Rgb{0, 0, 0});
  CHECK(r.at(3, 0) == Rgb{200, 100, 50});
  CHECK(r.at(1, 0).r == 50);  // a quarter of the way
  CHECK(r.at(2, 0).r == 150);
  const Image flat = Image(7, 5, {10, 20, 30}).resized(3, 11);
  for (int y = 0; y < flat.height(); ++y)
    for (int x = 0; x < flat.width(); ++x) CHECK(flat.at(x, y) == Rgb{10, 20, 30});
  CHECK_THROWS_AS(flat.resized(0, 3), qaview::InvalidArgument);
}

TEST_CASE("encode_png and decode_png round-trip an image at every level, with and without row filters") {
  Image img(37, 21);
  for (int y = 0; y < img.height(); ++y)
    for (int x = 0; x < img.width(); ++x)
      img.set(x, y,
              {static_cast<std::uint8_t>(7 * x), static_cast<std::uint8_t>(11 * y), static_cast<std::uint8_t>(x ^ y)});
  std::size_t fastest = 0, smallest = 0;
  for (int level : {-1, 0, 1, 9})
    for (bool filter : {true, false}) {
      INFO("level " << level << " filter " << filter);
      const auto bytes = encode_png(img, {level, filter});
      const Image back = decode_png(bytes, "test.png");
      REQUIRE(back.width() == img.width());
      REQUIRE(back.height() == img.height());
      CHECK(back.pixels() == img.pixels());
      if (level == 0 && filter) fastest = bytes.size();
      if (level == 9 && filter) smallest = bytes.size();
    }
  CHECK(smallest < fastest);  // level 0 stores the rows uncompressed
  // The defaults are libpng's: the same bytes as an explicit level 6 with filters.
  CHECK(encode_png(img) == encode_png(img, {6, true}));
  CHECK_THROWS_AS(encode_png(img, {10, true}), qaview::InvalidArgument);
  CHECK_THROWS_AS(encode_png(img, {-2, true}), qaview::InvalidArgument);
}

TEST_CASE("decode_png refuses what is not a PNG, and a truncated one, with a qaview::FormatError naming the file") {
  const std::vector<std::uint8_t> text = {'n', 'o', 't', ' ', 'a', ' ', 'p', 'n', 'g'};
  try {
    (void)decode_png(text, "photo.png");
    FAIL("no error");
  } catch (const qaview::FormatError& e) {
    CHECK(std::string(e.what()).find("photo.png") != std::string::npos);
    CHECK(std::string(e.what()).find("not a PNG") != std::string::npos);
  }
  Image img(16, 16, {200, 10, 10});
  auto bytes = encode_png(img);
  bytes.resize(bytes.size() / 2);
  CHECK_THROWS_AS(decode_png(bytes, "half.png"), qaview::FormatError);
  CHECK_THROWS_AS(decode_png({}, "empty.png"), qaview::FormatError);
}
