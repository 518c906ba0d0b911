#include "world/detail/image_io.hpp"

#include <Magick++.h>

#include <algorithm>
#include <array>
#include <climits>
#include <cstring>
#include <limits>
#include <optional>

#include "qaview/core/error.hpp"

namespace qaview::world::detail {
namespace {

// ---------------------------------------------------------------- GraphicsMagick

/// Initialises GraphicsMagick once per process, without its signal handlers (the tools install
/// their own for Ctrl-C). A no-op when the embedding program has initialised it already.
void initialise_graphicsmagick() {
  static const bool initialised = [] {
    MagickLib::ExceptionInfo exception;
    MagickLib::GetExceptionInfo(&exception);
    MagickLib::InitializeMagickEx(nullptr, MAGICK_OPT_NO_SIGNAL_HANDER, &exception);
    MagickLib::DestroyExceptionInfo(&exception);
    return true;
  }();
  (void)initialised;
}

/// GraphicsMagick's coder for a format.
const char* coder(ImageFormat format) noexcept {
  switch (format) {
    case ImageFormat::Pnm:
      return "PNM";
    case ImageFormat::Png:
      return "PNG";
    case ImageFormat::Bmp:
      return "BMP";
    case ImageFormat::Jpeg:
      return "JPEG";
    case ImageFormat::Tiff:
      return "TIFF";
    case ImageFormat::Gif:
      return "GIF";
  }
  return "PNM";
}

/// GraphicsMagick's message without its "Magick: " prefix and "reported by file:line" suffix.
std::string magick_reason(const std::exception& e) {
  std::string s = e.what();
  if (s.rfind("Magick: ", 0) == 0) s.erase(0, 8);
  if (const auto at = s.find(" reported by "); at != std::string::npos) s.erase(at);
  if (s.size() >= 3 && s.compare(s.size() - 3, 3, " ()") == 0) s.erase(s.size() - 3);
  return s.empty() ? "unknown error" : s;
}

/// An image object set to read only the first frame with the format's coder.
Magick::Image magick_image(ImageFormat format) {
  initialise_graphicsmagick();
  Magick::Image img;
  img.subRange(1);
  img.magick(coder(format));
  return img;
}

// ---------------------------------------------------------------- PNM headers

struct PnmHeader {
  char kind = '5';  // '1'..'6'
  int width = 0;
  int height = 0;
  std::uint32_t maxval = 1;     // 1 for PBM
  std::size_t data_offset = 0;  // first byte of the raster (binary: after the single whitespace)
  bool binary() const noexcept { return kind >= '4'; }
  int channels() const noexcept { return kind == '3' || kind == '6' ? 3 : 1; }
};

bool is_pnm_space(std::uint8_t c) noexcept {
  return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f';
}

/// Cursor over PNM header text: skips whitespace and '#' comments, reads unsigned decimals.
class PnmCursor {
public:
  PnmCursor(std::span<const std::uint8_t> bytes, std::size_t pos) : bytes_(bytes), pos_(pos) {}

  /// Skips whitespace and comments; false at the end of the data.
  bool skip_space_and_comments() noexcept {
    while (pos_ < bytes_.size()) {
      const auto c = bytes_[pos_];
      if (is_pnm_space(c)) {
        ++pos_;
      } else if (c == '#') {
        while (pos_ < bytes_.size() && bytes_[pos_] != '\n' && bytes_[pos_] != '\r') ++pos_;
      } else {
        return true;
      }
    }
    return false;
  }

  enum class Read { Ok, End, NotANumber, TooLarge };

  /// Reads an unsigned decimal no larger than `limit`.
  Read read_unsigned(std::uint64_t limit, std::uint64_t& value) noexcept {
    if (!skip_space_and_comments()) return Read::End;
    if (bytes_[pos_] < '0' || bytes_[pos_] > '9') return Read::NotANumber;
    value = 0;
    bool too_large = false;
    while (pos_ < bytes_.size() && bytes_[pos_] >= '0' && bytes_[pos_] <= '9') {
      value = value * 10 + static_cast<std::uint64_t>(bytes_[pos_] - '0');
      if (value > limit) too_large = true;
      if (value > (std::numeric_limits<std::uint64_t>::max() - 9) / 10) value = limit + 1;
      ++pos_;
    }
    // A number must be followed by whitespace, a comment or the end.
    if (pos_ < bytes_.size() && !is_pnm_space(bytes_[pos_]) && bytes_[pos_] != '#') return Read::NotANumber;
    return too_large ? Read::TooLarge : Read::Ok;
  }

  std::size_t pos() const noexcept { return pos_; }

private:
  std::span<const std::uint8_t> bytes_;
  std::size_t pos_;
};

PnmHeader read_pnm_header(std::span<const std::uint8_t> bytes, const std::string& name) {
  PnmHeader h;
  h.kind = static_cast<char>(bytes[1]);
  if (bytes.size() > 2 && !is_pnm_space(bytes[2]) && bytes[2] != '#')
    throw FormatError(name, "header", "not a PNM file (bad magic number)");
  const bool bitmap = h.kind == '1' || h.kind == '4';
  const char* fields[] = {"width", "height", "maxval"};
  const std::uint64_t limits[] = {static_cast<std::uint64_t>(INT_MAX), static_cast<std::uint64_t>(INT_MAX), 65535};
  std::uint64_t values[3] = {0, 0, 1};
  PnmCursor cur(bytes, 2);
  for (int i = 0; i < (bitmap ? 2 : 3); ++i) {
    switch (cur.read_unsigned(limits[i], values[i])) {
      case PnmCursor::Read::Ok:
        break;
      case PnmCursor::Read::End:
        throw FormatError(name, "header", std::string("truncated PNM header: no ") + fields[i]);
      case PnmCursor::Read::NotANumber:
        throw FormatError(name, "header", std::string("PNM ") + fields[i] + " is not a decimal number");
      case PnmCursor::Read::TooLarge:
        throw FormatError(
            name, "header",
            std::string("PNM ") + fields[i] + " is too large (at most " + std::to_string(limits[i]) + ")");
    }
    if (values[i] == 0) throw FormatError(name, "header", std::string("PNM ") + fields[i] + " is 0");
  }
  h.width = static_cast<int>(values[0]);
  h.height = static_cast<int>(values[1]);
  h.maxval = static_cast<std::uint32_t>(values[2]);
  // Exactly one whitespace byte separates the header from a binary raster.
  if (h.binary()) {
    if (cur.pos() >= bytes.size()) throw FormatError(name, "header", "truncated PNM header: no pixel data");
    h.data_offset = cur.pos() + 1;
  } else {
    h.data_offset = cur.pos();
  }
  return h;
}

/// A binary raster shorter than the header says: the first incomplete row is named.
void check_binary_raster(const PnmHeader& h, std::span<const std::uint8_t> bytes, const std::string& name) {
  if (!h.binary()) return;
  const auto w = static_cast<std::uint64_t>(h.width);
  const std::uint64_t row_bytes =
      h.kind == '4' ? (w + 7) / 8 : w * static_cast<std::uint64_t>(h.channels()) * (h.maxval > 255 ? 2 : 1);
  const std::uint64_t needed = row_bytes * static_cast<std::uint64_t>(h.height);
  const std::uint64_t available = bytes.size() - std::min<std::size_t>(bytes.size(), h.data_offset);
  if (available >= needed) return;
  throw FormatError(name, "pixel row " + std::to_string(available / row_bytes),
                    "truncated PNM: " + std::to_string(needed) + " bytes of pixel data expected, " +
                        std::to_string(available) + " present");
}

// ---------------------------------------------------------------- PNG headers

constexpr std::array<std::uint8_t, 8> kPngSignature = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};

std::uint32_t be32(std::span<const std::uint8_t> b, std::size_t at) noexcept {
  return static_cast<std::uint32_t>(b[at]) << 24 | static_cast<std::uint32_t>(b[at + 1]) << 16 |
         static_cast<std::uint32_t>(b[at + 2]) << 8 | b[at + 3];
}

/// The IHDR chunk, which the PNG specification puts first. Its CRC is checked by the decoder.
ImageHeader read_png_header(std::span<const std::uint8_t> bytes, const std::string& name) {
  if (bytes.size() < 33) throw FormatError(name, "header", "truncated PNG: no complete IHDR chunk");
  if (be32(bytes, 8) != 13 || std::memcmp(bytes.data() + 12, "IHDR", 4) != 0)
    throw FormatError(name, "header", "PNG: the first chunk is not a 13-byte IHDR");
  const std::uint32_t w = be32(bytes, 16), h = be32(bytes, 20);
  if (w == 0 || h == 0 || w > static_cast<std::uint32_t>(INT_MAX) || h > static_cast<std::uint32_t>(INT_MAX))
    throw FormatError(name, "header",
                      "PNG dimensions " + std::to_string(w) + " x " + std::to_string(h) + " are out of range");
  const int depth = bytes[24], colour_type = bytes[25];
  const bool ok = (colour_type == 0 && (depth == 1 || depth == 2 || depth == 4 || depth == 8 || depth == 16)) ||
                  (colour_type == 3 && (depth == 1 || depth == 2 || depth == 4 || depth == 8)) ||
                  ((colour_type == 2 || colour_type == 4 || colour_type == 6) && (depth == 8 || depth == 16));
  if (!ok)
    throw FormatError(
        name, "header",
        "PNG: invalid bit depth " + std::to_string(depth) + " for colour type " + std::to_string(colour_type));
  ImageHeader out;
  out.format = ImageFormat::Png;
  out.width = static_cast<int>(w);
  out.height = static_cast<int>(h);
  out.source_maxval = depth == 16 ? 65535 : 255;
  out.grey = colour_type == 0 || colour_type == 4;
  return out;
}

// ---------------------------------------------------------------- other formats

ImageHeader ping(ImageFormat format, std::span<const std::uint8_t> bytes, const std::string& name) {
  ImageHeader out;
  out.format = format;
  try {
    Magick::Image img = magick_image(format);
    img.ping(Magick::Blob(bytes.data(), bytes.size()));
    if (img.columns() == 0 || img.rows() == 0) throw FormatError(name, "header", "the image has no pixels");
    if (img.columns() > static_cast<unsigned>(INT_MAX) || img.rows() > static_cast<unsigned>(INT_MAX))
      throw FormatError(name, "header", "image dimensions too large");
    out.width = static_cast<int>(img.columns());
    out.height = static_cast<int>(img.rows());
  } catch (const Magick::Exception& e) {
    throw FormatError(
        name, "header",
        std::string("GraphicsMagick cannot read the ") + format_name(format) + " header: " + magick_reason(e));
  }
  return out;
}

}  // namespace

std::optional<ImageFormat> sniff_format(std::span<const std::uint8_t> b) noexcept {
  const auto starts = [&](std::initializer_list<std::uint8_t> sig) {
    return b.size() >= sig.size() && std::equal(sig.begin(), sig.end(), b.begin());
  };
  if (b.size() >= 2 && b[0] == 'P' && b[1] >= '1' && b[1] <= '6') return ImageFormat::Pnm;
  if (b.size() >= kPngSignature.size() && std::equal(kPngSignature.begin(), kPngSignature.end(), b.begin()))
    return ImageFormat::Png;
  if (starts({'B', 'M'})) return ImageFormat::Bmp;
  if (starts({0xff, 0xd8, 0xff})) return ImageFormat::Jpeg;
  if (starts({'I', 'I', 42, 0}) || starts({'M', 'M', 0, 42}) || starts({'I', 'I', 43, 0}) || starts({'M', 'M', 0, 43}))
    return ImageFormat::Tiff;
  if (starts({'G', 'I', 'F', '8', '7', 'a'}) || starts({'G', 'I', 'F', '8', '9', 'a'})) return ImageFormat::Gif;
  return std::nullopt;
}

const char* format_name(ImageFormat format) noexcept {
  return coder(format);
}

void check_cells(const ImageHeader& header, std::size_t max_cells, const std::string& name) {
  const auto cells = static_cast<std::uint64_t>(header.width) * static_cast<std::uint64_t>(header.height);
  if (cells > max_cells)
    throw FormatError(name, "header",
                      "image of " + std::to_string(header.width) + " x " + std::to_string(header.height) + " = " +
                          std::to_string(cells) +
                          " cells exceeds MapLoadOptions::max_cells = " + std::to_string(max_cells));
}

ImageHeader read_image_header(std::span<const std::uint8_t> bytes, const std::string& name) {
  const auto format = sniff_format(bytes);
  if (!format) throw FormatError(name, "header", "not an image qaview reads (PNM, PNG, BMP, JPEG, TIFF or GIF)");
  switch (*format) {
    case ImageFormat::Pnm: {
      const auto h = read_pnm_header(bytes, name);
      ImageHeader out;
      out.width = h.width;
      out.height = h.height;
      out.source_maxval = h.maxval;
      out.grey = h.channels() == 1;
      return out;
    }
    case ImageFormat::Png:
      return read_png_header(bytes, name);
    default:
      return ping(*format, bytes, name);
  }
}

DecodedImage decode_image(std::span<const std::uint8_t> bytes, const std::string& name, std::size_t max_cells) {
  const ImageHeader header = read_image_header(bytes, name);
  check_cells(header, max_cells, name);
  if (header.format == ImageFormat::Pnm) check_binary_raster(read_pnm_header(bytes, name), bytes, name);

  DecodedImage img;
  try {
    Magick::Image image = magick_image(header.format);
    image.read(Magick::Blob(bytes.data(), bytes.size()));
    if (image.columns() != static_cast<unsigned>(header.width) || image.rows() != static_cast<unsigned>(header.height))
      throw FormatError(name, "header",
                        "GraphicsMagick decoded " + std::to_string(image.columns()) + " x " +
                            std::to_string(image.rows()) + " pixels, the header says " + std::to_string(header.width) +
                            " x " + std::to_string(header.height));
    const bool grey = header.grey ? *header.grey
                                  : image.type() == Magick::BilevelType || image.type() == Magick::GrayscaleType ||
                                        image.type() == Magick::GrayscaleMatteType;
    img.width = header.width;
    img.height = header.height;
    img.colour_channels = grey ? 1 : 3;
    img.has_alpha = image.matte();
    img.maxval = MaxRGB;
    img.source_maxval = header.source_maxval != 0 ? header.source_maxval : (image.depth() <= 8 ? 255 : 65535);
    const auto w = static_cast<std::size_t>(img.width);
    const auto h = static_cast<std::size_t>(img.height);
    const auto spp = static_cast<std::size_t>(img.samples_per_pixel());
    img.samples.resize(w * h * spp);
    const MagickLib::PixelPacket* px = image.getConstPixels(0, 0, w, h);
    if (px == nullptr) throw FormatError(name, "pixel data", "GraphicsMagick returned no pixels");
    std::uint16_t* out = img.samples.data();
    for (std::size_t i = 0; i < w * h; ++i, ++px) {
      *out++ = px->red;
      if (!grey) {
        *out++ = px->green;
        *out++ = px->blue;
      }
      if (img.has_alpha) *out++ = static_cast<std::uint16_t>(MaxRGB - px->opacity);
    }
  } catch (const Magick::Exception& e) {
    throw FormatError(
        name, "pixel data",
        std::string("GraphicsMagick cannot decode the ") + format_name(header.format) + " image: " + magick_reason(e));
  }
  return img;
}

std::vector<std::uint8_t> encode_pgm(int width, int height, std::span<const std::uint8_t> grey_top_row_first) {
  const std::string header = "P5\n" + std::to_string(width) + " " + std::to_string(height) + "\n255\n";
  std::vector<std::uint8_t> out(header.begin(), header.end());
  out.insert(out.end(), grey_top_row_first.begin(), grey_top_row_first.end());
  return out;
}

}  // namespace qaview::world::detail
