#include "memory/detail/png_codec.hpp"

#include <png.h>

#include <cstring>

#include "qaview/core/error.hpp"

namespace qaview::memory::detail {
namespace {

struct Reader {
  std::span<const std::uint8_t> bytes;
  std::size_t offset = 0;
};

void read_bytes(png_structp png, png_bytep out, png_size_t n) {
  auto* r = static_cast<Reader*>(png_get_io_ptr(png));
  if (r->offset + n > r->bytes.size()) png_error(png, "truncated");
  std::memcpy(out, r->bytes.data() + r->offset, n);
  r->offset += n;
}

void write_bytes(png_structp png, png_bytep data, png_size_t n) {
  auto* out = static_cast<std::vector<std::uint8_t>*>(png_get_io_ptr(png));
  out->insert(out->end(), data, data + n);
}

void flush_nothing(png_structp) {}

}  // namespace

std::vector<std::uint8_t> encode_png(const render::Image& image, int level, bool filter) {
  std::vector<std::uint8_t> out;
  out.reserve(static_cast<std::size_t>(image.width()) * static_cast<std::size_t>(image.height()));
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!png || !info) {
    png_destroy_write_struct(&png, &info);
    throw Error("PNG encoder: libpng initialisation failed");
  }
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    throw Error("PNG encoder: libpng failed");
  }
  png_set_write_fn(png, &out, write_bytes, flush_nothing);
  png_set_compression_level(png, level);
  // Unfiltered rows encode about twice as fast as libpng's adaptive filtering and, for the
  // flat-shaded simulated images, compress as well.
  if (!filter) png_set_filter(png, 0, PNG_FILTER_NONE);
  png_set_IHDR(png, info, static_cast<png_uint_32>(image.width()), static_cast<png_uint_32>(image.height()), 8,
               PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  const auto* base = reinterpret_cast<const png_byte*>(image.pixels().data());
  for (int y = 0; y < image.height(); ++y)
    png_write_row(png, base + static_cast<std::size_t>(y) * static_cast<std::size_t>(image.width()) * 3);
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return out;
}

render::Image decode_png(std::span<const std::uint8_t> bytes, const std::string& name) {
  if (bytes.size() < 8 || png_sig_cmp(bytes.data(), 0, 8) != 0) throw FormatError(name, "header", "not a PNG file");
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!png || !info) {
    png_destroy_read_struct(&png, &info, nullptr);
    throw FormatError(name, "header", "libpng initialisation failed");
  }
  Reader reader{bytes, 0};
  render::Image image;
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, &info, nullptr);
    throw FormatError(name, "data", "corrupt or truncated PNG");
  }
  png_set_read_fn(png, &reader, read_bytes);
  png_read_info(png, info);
  png_set_expand(png);
  png_set_strip_16(png);
  png_set_strip_alpha(png);
  png_set_gray_to_rgb(png);
  png_read_update_info(png, info);
  const int w = static_cast<int>(png_get_image_width(png, info));
  const int h = static_cast<int>(png_get_image_height(png, info));
  std::vector<png_byte> row(static_cast<std::size_t>(w) * 3);
  image = render::Image(w, h);
  for (int y = 0; y < h; ++y) {
    png_read_row(png, row.data(), nullptr);
    for (int x = 0; x < w; ++x) image.set(x, y, {row[3 * x], row[3 * x + 1], row[3 * x + 2]});
  }
  png_destroy_read_struct(&png, &info, nullptr);
  return image;
}

}  // namespace qaview::memory::detail
