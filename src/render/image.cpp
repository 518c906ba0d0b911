#include "qaview/render/image.hpp"

#include <png.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "qaview/core/atomic_file.hpp"
#include "qaview/core/error.hpp"

namespace qaview::render {

void check_image_size(const std::string& parameter, int width, int height, int scale, std::int64_t max_pixels) {
  if (scale < 1 || scale > kMaxImageScale)
    throw InvalidArgument(parameter, "must be in [1, " + std::to_string(kMaxImageScale) + "] pixels per cell (got " +
                                         std::to_string(scale) + ")");
  const std::int64_t w = std::int64_t(width) * scale, h = std::int64_t(height) * scale;
  if (w * h > max_pixels)
    throw InvalidArgument(parameter, std::to_string(scale) + " pixels per cell make a " + std::to_string(w) + " x " +
                                         std::to_string(h) + " picture, above the limit of " +
                                         std::to_string(max_pixels) + " pixels");
}

Image::Image(int width, int height, Rgb fill) : width_(width), height_(height) {
  if (width < 0 || height < 0) throw InvalidArgument("Image", "negative size");
  if (std::int64_t(width) * height > 4 * kMaxImagePixels)
    throw InvalidArgument("Image", std::to_string(width) + " x " + std::to_string(height) + " pixels is too large");
  pixels_.assign(static_cast<std::size_t>(width) * static_cast<std::size_t>(height), fill);
}

void Image::set(int x, int y, Rgb c) {
  if (contains(x, y)) pixels_[static_cast<std::size_t>(y) * width_ + x] = c;
}

void Image::blend(int x, int y, Rgb c, double alpha) {
  if (!contains(x, y)) return;
  alpha = std::clamp(alpha, 0.0, 1.0);
  auto& p = pixels_[static_cast<std::size_t>(y) * width_ + x];
  auto mix = [alpha](std::uint8_t a, std::uint8_t b) {
    return static_cast<std::uint8_t>(std::lround(a * (1.0 - alpha) + b * alpha));
  };
  p = {mix(p.r, c.r), mix(p.g, c.g), mix(p.b, c.b)};
}

void Image::line(double x0, double y0, double x1, double y1, Rgb c, int thickness) {
  const double len = std::hypot(x1 - x0, y1 - y0);
  const int steps = std::max(1, static_cast<int>(std::ceil(len * 2)));
  const double r = std::max(0, thickness - 1) / 2.0;
  for (int i = 0; i <= steps; ++i) {
    const double t = static_cast<double>(i) / steps;
    const double x = x0 + t * (x1 - x0), y = y0 + t * (y1 - y0);
    if (r <= 0) {
      set(static_cast<int>(std::lround(x)), static_cast<int>(std::lround(y)), c);
    } else {
      disc(x, y, r, c);
    }
  }
}

void Image::disc(double cx, double cy, double radius, Rgb c) {
  const int x0 = static_cast<int>(std::floor(cx - radius)), x1 = static_cast<int>(std::ceil(cx + radius));
  const int y0 = static_cast<int>(std::floor(cy - radius)), y1 = static_cast<int>(std::ceil(cy + radius));
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x)
      if ((x - cx) * (x - cx) + (y - cy) * (y - cy) <= radius * radius + 0.25) set(x, y, c);
}

void Image::arrow(double x, double y, double angle, double length, Rgb c, int thickness) {
  // Image rows grow downwards, so the map's +y is the image's -y.
  const double ex = x + length * std::cos(angle), ey = y - length * std::sin(angle);
  line(x, y, ex, ey, c, thickness);
  const double head = std::max(2.0, length * 0.35);
  for (double da : {2.6, -2.6}) {
    line(ex, ey, ex + head * std::cos(angle + da), ey - head * std::sin(angle + da), c, thickness);
  }
}

Image Image::resized(int width, int height) const {
  if (width < 1 || height < 1) throw InvalidArgument("Image::resized", "the size must be >= 1 x 1");
  Image out(width, height);
  if (width_ == 0 || height_ == 0) return out;
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const double sx = std::clamp((x + 0.5) * width_ / width - 0.5, 0.0, width_ - 1.0);
      const double sy = std::clamp((y + 0.5) * height_ / height - 0.5, 0.0, height_ - 1.0);
      const int x0 = static_cast<int>(sx), y0 = static_cast<int>(sy);
      const int x1 = std::min(x0 + 1, width_ - 1), y1 = std::min(y0 + 1, height_ - 1);
      const double fx = sx - x0, fy = sy - y0;
      const auto mix = [&](auto channel) {
        const double top = (1 - fx) * channel(at(x0, y0)) + fx * channel(at(x1, y0));
        const double bottom = (1 - fx) * channel(at(x0, y1)) + fx * channel(at(x1, y1));
        return static_cast<std::uint8_t>(std::lround((1 - fy) * top + fy * bottom));
      };
      out.set(x, y, {mix([](Rgb c) { return c.r; }), mix([](Rgb c) { return c.g; }), mix([](Rgb c) { return c.b; })});
    }
  return out;
}

Image Image::cropped(int x0, int y0, int x1, int y1) const {
  x0 = std::max(x0, 0);
  y0 = std::max(y0, 0);
  x1 = std::min(x1, width_ - 1);
  y1 = std::min(y1, height_ - 1);
  if (x1 < x0 || y1 < y0) return {};
  Image out(x1 - x0 + 1, y1 - y0 + 1);
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x) out.set(x - x0, y - y0, at(x, y));
  return out;
}

void Image::paste(const Image& other, int x, int y) {
  for (int j = 0; j < other.height(); ++j)
    for (int i = 0; i < other.width(); ++i) set(x + i, y + j, other.at(i, j));
}

Image Image::scaled(int factor) const {
  if (factor < 1) throw InvalidArgument("Image::scaled factor", "must be >= 1");
  Image out(width_ * factor, height_ * factor);
  for (int y = 0; y < out.height_; ++y)
    for (int x = 0; x < out.width_; ++x)
      out.pixels_[static_cast<std::size_t>(y) * out.width_ + x] = at(x / factor, y / factor);
  return out;
}

Rgb colormap(double v) {
  // Five anchor colours of matplotlib's viridis, linearly interpolated.
  static constexpr std::array<std::array<double, 3>, 5> kAnchors{
      {{68, 1, 84}, {59, 82, 139}, {33, 145, 140}, {94, 201, 98}, {253, 231, 37}}};
  if (!std::isfinite(v)) v = 0;
  v = std::clamp(v, 0.0, 1.0) * (kAnchors.size() - 1);
  const auto i = std::min<std::size_t>(static_cast<std::size_t>(v), kAnchors.size() - 2);
  const double t = v - static_cast<double>(i);
  auto ch = [&](int k) {
    return static_cast<std::uint8_t>(std::lround(kAnchors[i][k] * (1 - t) + kAnchors[i + 1][k] * t));
  };
  return {ch(0), ch(1), ch(2)};
}

namespace {

/// Encodes `height` rows through libpng: `init(png)` sets where the bytes go; `row(y)` returns the
/// bytes of row y (top first) as libpng takes them for the given bit depth and colour type.
template <class Init, class RowBytes>
void encode_png_rows(const std::string& what, Init&& init, int width, int height, int bit_depth, int colour_type,
                     RowBytes&& row) {
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!png || !info) {
    png_destroy_write_struct(&png, &info);
    throw IoError(what, "libpng initialisation failed");
  }
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    throw IoError(what, "PNG write failed");
  }
  init(png);
  png_set_IHDR(png, info, static_cast<png_uint_32>(width), static_cast<png_uint_32>(height), bit_depth, colour_type,
               PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  for (int y = 0; y < height; ++y) png_write_row(png, row(y));
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
}

/// Writes a PNG of `height` rows atomically (see encode_png_rows).
template <class RowBytes>
void write_png_rows(const std::filesystem::path& path, int width, int height, int bit_depth, int colour_type,
                    RowBytes&& row) {
  write_atomically(path, [&](const std::filesystem::path& tmp) {
    std::unique_ptr<FILE, int (*)(FILE*)> file(std::fopen(tmp.c_str(), "wb"), &std::fclose);
    if (!file) throw IoError(path.string(), "cannot open for writing");
    encode_png_rows(
        path.string(), [&](png_structp png) { png_init_io(png, file.get()); }, width, height, bit_depth, colour_type,
        row);
    if (std::fflush(file.get()) != 0) throw IoError(path.string(), "write failed");
  });
}

/// Rows of an RGB image as libpng takes them.
const png_byte* rgb_row(const Image& image, int y) {
  return reinterpret_cast<const png_byte*>(image.pixels().data()) +
         static_cast<std::size_t>(y) * static_cast<std::size_t>(image.width()) * 3;
}

void append_bytes(png_structp png, png_bytep data, png_size_t length) {
  auto* out = static_cast<std::vector<std::uint8_t>*>(png_get_io_ptr(png));
  out->insert(out->end(), data, data + length);
}

}  // namespace

void write_png(const std::filesystem::path& path, const Image& image) {
  write_png_rows(path, image.width(), image.height(), 8, PNG_COLOR_TYPE_RGB, [&](int y) { return rgb_row(image, y); });
}

std::vector<std::uint8_t> encode_png(const Image& image, const PngOptions& options) {
  if (options.level < -1 || options.level > 9)
    throw InvalidArgument("level", "must be in [-1, 9] (got " + std::to_string(options.level) + ")");
  std::vector<std::uint8_t> out;
  out.reserve(static_cast<std::size_t>(image.width()) * static_cast<std::size_t>(image.height()));
  encode_png_rows(
      "png",
      [&](png_structp png) {
        png_set_write_fn(png, &out, append_bytes, nullptr);
        if (options.level >= 0) png_set_compression_level(png, options.level);
        if (!options.filter) png_set_filter(png, 0, PNG_FILTER_NONE);
      },
      image.width(), image.height(), 8, PNG_COLOR_TYPE_RGB, [&](int y) { return rgb_row(image, y); });
  return out;
}

namespace {

struct ByteReader {
  std::span<const std::uint8_t> bytes;
  std::size_t offset = 0;
};

void read_bytes(png_structp png, png_bytep out, png_size_t n) {
  auto* r = static_cast<ByteReader*>(png_get_io_ptr(png));
  if (r->offset + n > r->bytes.size()) png_error(png, "truncated");
  std::memcpy(out, r->bytes.data() + r->offset, n);
  r->offset += n;
}

}  // namespace

Image decode_png(std::span<const std::uint8_t> bytes, const std::string& name) {
  if (bytes.size() < 8 || png_sig_cmp(bytes.data(), 0, 8) != 0) throw FormatError(name, "header", "not a PNG file");
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!png || !info) {
    png_destroy_read_struct(&png, &info, nullptr);
    throw FormatError(name, "header", "libpng initialisation failed");
  }
  // libpng reports errors by longjmp, which skips destructors: everything that allocates after
  // setjmp lives in this state, owned from before it (and only reached through the pointer).
  struct State {
    ByteReader reader;
    std::vector<png_byte> row;
    Image image;
  };
  const auto state = std::make_unique<State>();
  state->reader = {bytes, 0};
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, &info, nullptr);
    throw FormatError(name, "data", "corrupt or truncated PNG");
  }
  png_set_read_fn(png, &state->reader, read_bytes);
  png_read_info(png, info);
  png_set_expand(png);
  png_set_strip_16(png);
  png_set_strip_alpha(png);
  png_set_gray_to_rgb(png);
  png_read_update_info(png, info);
  const int w = static_cast<int>(png_get_image_width(png, info));
  const int h = static_cast<int>(png_get_image_height(png, info));
  state->row.resize(static_cast<std::size_t>(w) * 3);
  state->image = Image(w, h);
  for (int y = 0; y < h; ++y) {
    png_read_row(png, state->row.data(), nullptr);
    const png_byte* row = state->row.data();
    for (int x = 0; x < w; ++x) state->image.set(x, y, {row[3 * x], row[3 * x + 1], row[3 * x + 2]});
  }
  png_destroy_read_struct(&png, &info, nullptr);
  return std::move(state->image);
}

void write_png16(const std::filesystem::path& path, int width, int height, std::span<const std::uint16_t> values) {
  if (width < 1 || height < 1)
    throw InvalidArgument("write_png16", "the image must be at least 1 x 1 (got " + std::to_string(width) + " x " +
                                             std::to_string(height) + ")");
  const std::size_t w = static_cast<std::size_t>(width);
  if (values.size() != w * static_cast<std::size_t>(height))
    throw InvalidArgument("write_png16", "has " + std::to_string(values.size()) + " values for " +
                                             std::to_string(width) + " x " + std::to_string(height) + " pixels");
  std::vector<png_byte> bytes(2 * w);  // PNG samples are big-endian
  write_png_rows(path, width, height, 16, PNG_COLOR_TYPE_GRAY, [&](int y) {
    const std::uint16_t* row = values.data() + static_cast<std::size_t>(y) * w;
    for (std::size_t x = 0; x < w; ++x) {
      bytes[2 * x] = static_cast<png_byte>(row[x] >> 8);
      bytes[2 * x + 1] = static_cast<png_byte>(row[x] & 0xFF);
    }
    return bytes.data();
  });
}

}  // namespace qaview::render
