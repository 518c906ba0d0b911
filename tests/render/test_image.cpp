// Image helpers for composed pictures: crop, paste, bilinear resize.
#include <catch2/catch.hpp>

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
