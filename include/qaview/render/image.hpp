#pragma once
/// @file
/// A small RGB raster with the drawing primitives the pictures need (maps,
/// potentials, viewpoint arrows) and PNG output. Pixel (0, 0) is the top-left.

#include <array>
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

namespace qaview::render {

/// An 8-bit RGB colour.
struct Rgb {
  std::uint8_t r = 0, g = 0, b = 0;
  friend bool operator==(const Rgb&, const Rgb&) = default;
};

static_assert(sizeof(Rgb) == 3, "Rgb must be tightly packed for PNG output");

/// Largest picture a map figure makes by default: 10^8 pixels (300 MB of RGB).
inline constexpr std::int64_t kMaxImagePixels = 100'000'000;
/// Largest pixels per map cell of a figure.
inline constexpr int kMaxImageScale = 64;

/// Checks a figure's size before it is drawn: `scale` (pixels per cell) in [1, 64] and
/// (width·scale) × (height·scale) at most `max_pixels`. Throws InvalidArgument naming
/// `parameter` (e.g. `--png-scale`) otherwise, with the size in pixels.
void check_image_size(const std::string& parameter, int width, int height, int scale,
                      std::int64_t max_pixels = kMaxImagePixels);

/// A width × height RGB image, row-major, top row first.
class Image {
public:
  Image() = default;
  /// Creates an image filled with `fill`.
  Image(int width, int height, Rgb fill = {255, 255, 255});

  int width() const noexcept { return width_; }
  int height() const noexcept { return height_; }
  /// True when (x, y) is inside the image.
  bool contains(int x, int y) const noexcept { return x >= 0 && y >= 0 && x < width_ && y < height_; }
  /// Pixel at column x, row y (top row is y = 0). Precondition: contains(x, y).
  Rgb at(int x, int y) const { return pixels_[static_cast<std::size_t>(y) * width_ + x]; }
  /// Sets a pixel; ignores pixels outside the image.
  void set(int x, int y, Rgb c);
  /// Blends `c` over the pixel with opacity `alpha` in [0, 1]; ignores pixels outside.
  void blend(int x, int y, Rgb c, double alpha);
  /// Draws a line from (x0, y0) to (x1, y1) in pixel coordinates, `thickness` pixels wide.
  void line(double x0, double y0, double x1, double y1, Rgb c, int thickness = 1);
  /// Draws a filled disc.
  void disc(double cx, double cy, double radius, Rgb c);
  /// Draws an arrow from (x, y) of `length` pixels at angle `angle` (radians,
  /// counter-clockwise from +x with y pointing up, i.e. the map convention).
  void arrow(double x, double y, double angle, double length, Rgb c, int thickness = 1);
  /// Returns a copy scaled by an integer factor (nearest neighbour).
  Image scaled(int factor) const;
  /// A copy resized to width × height (> 0) by bilinear interpolation (for thumbnails).
  Image resized(int width, int height) const;
  /// The pixels of the rectangle [x0, x1] × [y0, y1], clamped to the image (an empty image when
  /// nothing of it lies inside).
  Image cropped(int x0, int y0, int x1, int y1) const;
  /// Copies `other` with its top-left corner at (x, y); pixels outside this image are dropped.
  void paste(const Image& other, int x, int y);

  /// Raw pixels, row-major, top row first.
  const std::vector<Rgb>& pixels() const noexcept { return pixels_; }

private:
  int width_ = 0, height_ = 0;
  std::vector<Rgb> pixels_;
};

/// Maps v in [0, 1] to a perceptual colour map (viridis-like: dark blue → yellow).
/// Values outside [0, 1] are clamped.
Rgb colormap(double v);

/// Writes `image` as an 8-bit RGB PNG, atomically (temp file + rename).
/// Throws qaview::IoError on failure.
void write_png(const std::filesystem::path& path, const Image& image);

/// How encode_png() compresses (defaults: libpng's).
struct PngOptions {
  int level = -1;  ///< zlib's compression level, 0 (none, fastest) to 9; -1: zlib's default (6)
  /// libpng's adaptive row filters; false: none (about twice as fast to encode, and flat-shaded
  /// images such as the simulated camera's compress as well).
  bool filter = true;
};

/// `image` as the bytes of an 8-bit RGB PNG file (for sending over a network, or naming an image
/// by the hash of its bytes). Throws qaview::InvalidArgument (`level`) for a level outside
/// [-1, 9], qaview::IoError (`png`) when libpng fails.
std::vector<std::uint8_t> encode_png(const Image& image, const PngOptions& options = {});

/// Decodes the bytes of a PNG file as 8-bit RGB (grey, palette, alpha and 16-bit samples are
/// converted). Throws qaview::FormatError naming `name` for bytes that are not a PNG file or a
/// corrupt or truncated one.
Image decode_png(std::span<const std::uint8_t> bytes, const std::string& name);

/// Writes a 16-bit greyscale PNG, atomically: `values` row-major, top row first, one per pixel
/// (e.g. a depth image in millimetres with 0 = no return, or an image of label ids).
/// Throws qaview::InvalidArgument when the size is < 1 × 1 or values.size() != width · height,
/// qaview::IoError when writing fails.
void write_png16(const std::filesystem::path& path, int width, int height, std::span<const std::uint16_t> values);

}  // namespace qaview::render
