#pragma once
/// @file
/// Private image decoding and encoding for map_server maps. Images are decoded by GraphicsMagick
/// (Q16), the library nav2_map_server reads them with, so every format it reads loads with its
/// quanta: PNM (PBM, PGM, PPM; ASCII or binary, 1..16 bit), PNG, BMP, JPEG, TIFF and GIF (the
/// first frame). The format is recognised from the first bytes, never from the file name, and
/// only these coders are ever run (GraphicsMagick has others that call external programs).
///
/// What qaview does itself, and why:
/// - the size check before anything is allocated: PNM and PNG headers are parsed here (a prefix
///   of the file suffices, so an oversized image is refused before the file is read), the other
///   formats are pinged (GraphicsMagick reads their header only);
/// - the binary PNM raster's length, so that a truncated P5/P6 names the first incomplete row
///   (GraphicsMagick only says "unexpected end-of-file");
/// - the source's sample range and whether it is grey, which ROS 1 map_server (SDL surfaces of
///   8-bit channels) depends on;
/// - writing: a binary PGM of 8-bit greys needs no library.
/// Decoding works on bytes in memory so that the loader and the fuzz target share it.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace qaview::world::detail {

/// The image formats the loader reads.
enum class ImageFormat : std::uint8_t { Pnm, Png, Bmp, Jpeg, Tiff, Gif };

/// The format whose signature `bytes` starts with (PNM: `P1`..`P6`), or nullopt.
std::optional<ImageFormat> sniff_format(std::span<const std::uint8_t> bytes) noexcept;

/// `PNM`, `PNG`, `BMP`, `JPEG`, `TIFF` or `GIF`.
const char* format_name(ImageFormat format) noexcept;

/// Size of an image and what its samples are, read from its header only.
struct ImageHeader {
  ImageFormat format = ImageFormat::Pnm;
  int width = 0;
  int height = 0;
  /// The largest sample value the file stores (PNM maxval; 255 or 65535 for PNG by bit depth,
  /// palettes and 1..4-bit greys counting as 8 bit); 0 when only the decoder knows it.
  std::uint32_t source_maxval = 0;
  /// True for grey-only sources (PBM, PGM, grey PNG), false for colour ones; nullopt when only
  /// the decoder knows it.
  std::optional<bool> grey;
};

/// A decoded image, top row first, as the file stores it.
struct DecodedImage {
  int width = 0;
  int height = 0;
  int colour_channels = 1;     ///< 1 (grey) or 3 (RGB); palettes are expanded to RGB
  bool has_alpha = false;      ///< an alpha sample follows the colour samples of each pixel
  std::uint32_t maxval = 255;  ///< the largest sample value (decode_image: 65535, GraphicsMagick's quanta)
  /// The largest sample value of the file (0: maxval). ROS 1 reads 8-bit channels of the file's
  /// samples, so interpret() maps samples back to this range for it.
  std::uint32_t source_maxval = 0;
  /// colour_channels (+1 with alpha) samples per pixel, row-major, image row 0 (the top) first.
  /// Alpha is MaxRGB − opacity (65535 = opaque).
  std::vector<std::uint16_t> samples;

  int samples_per_pixel() const noexcept { return colour_channels + (has_alpha ? 1 : 0); }
};

/// Reads the header of an image: PNM and PNG are parsed directly (a prefix of the file suffices:
/// PNG needs 33 bytes, PNM its text header), the other formats pinged with GraphicsMagick (which
/// needs the bytes up to the header). Throws FormatError(name, "header", ...) for bytes that are
/// not one of the formats, a header that cannot be read, or a zero dimension.
ImageHeader read_image_header(std::span<const std::uint8_t> bytes, const std::string& name);

/// Throws FormatError(name, "header", ...) when `header` has more than `max_cells` pixels.
void check_cells(const ImageHeader& header, std::size_t max_cells, const std::string& name);

/// Decodes a whole image with GraphicsMagick (its first frame). Refuses, from the header and
/// before anything is decoded, an image with more than `max_cells` pixels. Throws
/// FormatError(name, where, what): where = "header" (not an image qaview reads, a bad header),
/// "pixel row N" (a truncated binary PNM: row N is the first incomplete one) or "pixel data"
/// (GraphicsMagick cannot decode it; its reason follows).
DecodedImage decode_image(std::span<const std::uint8_t> bytes, const std::string& name, std::size_t max_cells);

/// A binary PGM (P5, maxval 255) of `width` × `height` grey values given top row first.
std::vector<std::uint8_t> encode_pgm(int width, int height, std::span<const std::uint8_t> grey_top_row_first);

}  // namespace qaview::world::detail
