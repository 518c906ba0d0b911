#pragma once
/// @file
/// Private image decoding and encoding for map_server maps: PGM (P5 binary and P2 ASCII,
/// 8 or 16 bit) and PNG (through libpng: grey, grey+alpha, RGB, RGBA, palette, 1..16 bit).
/// Decoding works on bytes in memory so that the loader and the fuzz target share it.

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace qaview::world::detail {

/// Size of an image, read from its header only.
struct ImageHeader {
  int width = 0;
  int height = 0;
};

/// A decoded image, top row first, as the file stores it.
struct DecodedImage {
  int width = 0;
  int height = 0;
  int colour_channels = 1;     ///< 1 (grey) or 3 (RGB); palettes are expanded to RGB
  bool has_alpha = false;      ///< an alpha sample follows the colour samples of each pixel
  std::uint32_t maxval = 255;  ///< the largest sample value (255 for 8 bit, 65535 for 16 bit PNG; PGM's maxval)
  /// colour_channels (+1 with alpha) samples per pixel, row-major, image row 0 (the top) first.
  std::vector<std::uint16_t> samples;

  int samples_per_pixel() const noexcept { return colour_channels + (has_alpha ? 1 : 0); }
};

/// True when `bytes` starts like a PNG file (signature), false for anything else.
bool looks_like_png(std::span<const std::uint8_t> bytes) noexcept;

/// Reads only the header of a PGM or PNG image (a prefix of the file suffices: PNG needs 24
/// bytes, PGM its text header). Throws FormatError(name, "header", ...) when it is not a
/// valid PGM/PNG header or when a dimension is zero.
ImageHeader read_image_header(std::span<const std::uint8_t> bytes, const std::string& name);

/// Throws FormatError(name, "header", ...) when `header` has more than `max_cells` pixels.
void check_cells(const ImageHeader& header, std::size_t max_cells, const std::string& name);

/// Decodes a whole PGM or PNG image. Refuses, before allocating the pixels, an image with more
/// than `max_cells` pixels. Throws FormatError(name, where, what) for malformed or truncated
/// data (where = "header", "pixel row N", "PNG data").
DecodedImage decode_image(std::span<const std::uint8_t> bytes, const std::string& name, std::size_t max_cells);

/// A binary PGM (P5, maxval 255) of `width` × `height` grey values given top row first.
std::vector<std::uint8_t> encode_pgm(int width, int height, std::span<const std::uint8_t> grey_top_row_first);

}  // namespace qaview::world::detail
