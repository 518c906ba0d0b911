// 16-bit grey PNG output (depth images in millimetres, label-id images): written values read back
// exactly with the map loader's decoder (GraphicsMagick), and bad sizes are refused without leaving a file.
#include <catch2/catch.hpp>

#include <fstream>
#include <iterator>
#include <vector>

#include "qaview/core/error.hpp"
#include "qaview/render/image.hpp"
#include "test_support.hpp"
#include "world/detail/image_io.hpp"

using namespace qaview;

namespace {

std::vector<std::uint8_t> slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

}  // namespace

TEST_CASE("write_png16 writes 16-bit grey samples that read back exactly", "[render]") {
  test::TempDir dir;
  // 3 × 2, top row first: values that need both bytes (a byte-order mistake changes them).
  const std::vector<std::uint16_t> values = {0, 1, 4500, 65535, 258, 0x1234};
  render::write_png16(dir / "d.png", 3, 2, values);
  const auto bytes = slurp(dir / "d.png");
  REQUIRE(world::detail::sniff_format(bytes) == world::detail::ImageFormat::Png);
  const auto img = world::detail::decode_image(bytes, "d.png", 100);
  CHECK(img.width == 3);
  CHECK(img.height == 2);
  CHECK(img.colour_channels == 1);
  CHECK_FALSE(img.has_alpha);
  CHECK(img.maxval == 65535);
  CHECK(img.samples == values);
}

TEST_CASE("write_png16 refuses a size mismatch and leaves no file", "[render]") {
  test::TempDir dir;
  const std::vector<std::uint16_t> values(5, 7);
  CHECK_THROWS_AS(render::write_png16(dir / "bad.png", 3, 2, values), InvalidArgument);
  CHECK_THROWS_AS(render::write_png16(dir / "bad.png", 0, 2, {}), InvalidArgument);
  CHECK_FALSE(std::filesystem::exists(dir / "bad.png"));
  CHECK_THROWS_AS(render::write_png16(dir / "missing-folder" / "x.png", 5, 1, values), IoError);
}
