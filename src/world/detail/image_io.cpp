#include "world/detail/image_io.hpp"

#include <png.h>

#include <algorithm>
#include <climits>
#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <limits>
#include <optional>

#include "qaview/core/error.hpp"

namespace qaview::world::detail {
namespace {

constexpr std::size_t kPngSignatureBytes = 8;

// ---------------------------------------------------------------- PGM

struct PgmHeader {
  bool binary = true;
  int width = 0;
  int height = 0;
  std::uint32_t maxval = 0;
  std::size_t data_offset = 0;  // first byte after the header (P5: after the single whitespace)
};

bool is_pnm_space(std::uint8_t c) noexcept {
  return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f';
}

/// Cursor over PGM text: skips whitespace and '#' comments, reads unsigned decimals.
class PgmCursor {
public:
  PgmCursor(std::span<const std::uint8_t> bytes, std::size_t pos) : bytes_(bytes), pos_(pos) {}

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

bool looks_like_pgm(std::span<const std::uint8_t> bytes) noexcept {
  return bytes.size() >= 2 && bytes[0] == 'P' && (bytes[1] == '5' || bytes[1] == '2');
}

PgmHeader read_pgm_header(std::span<const std::uint8_t> bytes, const std::string& name) {
  PgmHeader h;
  h.binary = bytes[1] == '5';
  PgmCursor cur(bytes, 2);
  if (bytes.size() > 2 && !is_pnm_space(bytes[2]) && bytes[2] != '#')
    throw FormatError(name, "header", "not a PGM file (bad magic number)");
  const char* fields[] = {"width", "height", "maxval"};
  const std::uint64_t limits[] = {static_cast<std::uint64_t>(INT_MAX), static_cast<std::uint64_t>(INT_MAX), 65535};
  std::uint64_t values[3] = {0, 0, 0};
  for (int i = 0; i < 3; ++i) {
    switch (cur.read_unsigned(limits[i], values[i])) {
      case PgmCursor::Read::Ok:
        break;
      case PgmCursor::Read::End:
        throw FormatError(name, "header", std::string("truncated PGM header: no ") + fields[i]);
      case PgmCursor::Read::NotANumber:
        throw FormatError(name, "header", std::string("PGM ") + fields[i] + " is not a decimal number");
      case PgmCursor::Read::TooLarge:
        throw FormatError(
            name, "header",
            std::string("PGM ") + fields[i] + " is too large (at most " + std::to_string(limits[i]) + ")");
    }
    if (values[i] == 0) throw FormatError(name, "header", std::string("PGM ") + fields[i] + " is 0");
  }
  h.width = static_cast<int>(values[0]);
  h.height = static_cast<int>(values[1]);
  h.maxval = static_cast<std::uint32_t>(values[2]);
  // Exactly one whitespace byte separates maxval from the binary raster.
  if (h.binary) {
    if (cur.pos() >= bytes.size()) throw FormatError(name, "header", "truncated PGM header: no pixel data");
    h.data_offset = cur.pos() + 1;
  } else {
    h.data_offset = cur.pos();
  }
  return h;
}

DecodedImage decode_pgm(std::span<const std::uint8_t> bytes, const std::string& name, std::size_t max_cells) {
  const auto h = read_pgm_header(bytes, name);
  check_cells({h.width, h.height}, max_cells, name);
  DecodedImage img;
  img.width = h.width;
  img.height = h.height;
  img.colour_channels = 1;
  img.has_alpha = false;
  img.maxval = h.maxval;
  const auto w = static_cast<std::size_t>(h.width);
  const auto n = w * static_cast<std::size_t>(h.height);
  if (h.binary) {
    const std::size_t bytes_per_sample = h.maxval > 255 ? 2 : 1;
    const std::size_t available = bytes.size() - std::min(bytes.size(), h.data_offset);
    if (available < n * bytes_per_sample) {
      const std::size_t complete_rows = available / (w * bytes_per_sample);
      throw FormatError(name, "pixel row " + std::to_string(complete_rows),
                        "truncated PGM: " + std::to_string(n * bytes_per_sample) + " bytes of pixel data expected, " +
                            std::to_string(available) + " present");
    }
    img.samples.resize(n);
    const std::uint8_t* p = bytes.data() + h.data_offset;
    for (std::size_t i = 0; i < n; ++i) {
      std::uint32_t v = bytes_per_sample == 2 ? (static_cast<std::uint32_t>(p[2 * i]) << 8) | p[2 * i + 1] : p[i];
      if (v > h.maxval)
        throw FormatError(name, "pixel row " + std::to_string(i / w),
                          "sample " + std::to_string(v) + " exceeds maxval " + std::to_string(h.maxval));
      img.samples[i] = static_cast<std::uint16_t>(v);
    }
  } else {
    // P2: the raster is whitespace-separated decimals; never more than one sample per 2 bytes.
    if (n > bytes.size()) {
      throw FormatError(
          name, "pixel row " + std::to_string(bytes.size() / 2 / w),
          "truncated PGM: " + std::to_string(n) + " samples expected in " + std::to_string(bytes.size()) + " bytes");
    }
    img.samples.resize(n);
    PgmCursor cur(bytes, h.data_offset);
    for (std::size_t i = 0; i < n; ++i) {
      std::uint64_t v = 0;
      const auto r = cur.read_unsigned(h.maxval, v);
      const std::string where = "pixel row " + std::to_string(i / w);
      if (r == PgmCursor::Read::End)
        throw FormatError(
            name, where,
            "truncated PGM: " + std::to_string(n) + " samples expected, " + std::to_string(i) + " present");
      if (r == PgmCursor::Read::NotANumber) throw FormatError(name, where, "PGM sample is not a decimal number");
      if (r == PgmCursor::Read::TooLarge)
        throw FormatError(name, where, "sample exceeds maxval " + std::to_string(h.maxval));
      img.samples[i] = static_cast<std::uint16_t>(v);
    }
  }
  return img;
}

// ---------------------------------------------------------------- PNG

struct PngSource {
  const std::uint8_t* data = nullptr;
  std::size_t size = 0;
  std::size_t pos = 0;
};

struct PngErrorText {
  char text[256] = {};
};

void png_read_from_memory(png_structp png, png_bytep out, png_size_t count) {
  auto* src = static_cast<PngSource*>(png_get_io_ptr(png));
  if (src->size - src->pos < count) png_error(png, "truncated PNG data");
  std::memcpy(out, src->data + src->pos, count);
  src->pos += count;
}

void png_on_error(png_structp png, png_const_charp message) {
  auto* err = static_cast<PngErrorText*>(png_get_error_ptr(png));
  std::snprintf(err->text, sizeof err->text, "%s", message != nullptr ? message : "libpng error");
  png_longjmp(png, 1);
}

void png_on_warning(png_structp, png_const_charp) {}  // the library never prints

/// Owns the libpng read structures.
class PngReader {
public:
  explicit PngReader(std::span<const std::uint8_t> bytes) {
    source_.data = bytes.data();
    source_.size = bytes.size();
    png_ = png_create_read_struct(PNG_LIBPNG_VER_STRING, &error_, png_on_error, png_on_warning);
    if (png_ != nullptr) info_ = png_create_info_struct(png_);
  }
  ~PngReader() {
    png_destroy_read_struct(png_ != nullptr ? &png_ : nullptr, info_ != nullptr ? &info_ : nullptr, nullptr);
  }
  PngReader(const PngReader&) = delete;
  PngReader& operator=(const PngReader&) = delete;

  bool ok() const noexcept { return png_ != nullptr && info_ != nullptr; }
  png_structp png() const noexcept { return png_; }
  png_infop info() const noexcept { return info_; }
  PngSource* source() noexcept { return &source_; }
  const char* error() const noexcept { return error_.text; }

private:
  PngSource source_;
  PngErrorText error_;
  png_structp png_ = nullptr;
  png_infop info_ = nullptr;
};

struct PngLayout {
  std::uint32_t width = 0;
  std::uint32_t height = 0;
  int channels = 0;   // after the transformations: 1..4
  int bit_depth = 0;  // after the transformations: 8 or 16
  std::size_t rowbytes = 0;
};

// The two functions below call setjmp: they hold no object with a destructor.
bool png_read_layout(PngReader& r, bool header_only, PngLayout& out) {
  png_structp png = r.png();
  png_infop info = r.info();
  if (setjmp(png_jmpbuf(png))) return false;
  png_set_read_fn(png, r.source(), png_read_from_memory);
  png_set_user_limits(png, 0x7fffffffU, 0x7fffffffU);  // qaview applies its own cell limit
  png_read_info(png, info);
  out.width = png_get_image_width(png, info);
  out.height = png_get_image_height(png, info);
  if (header_only) return true;
  const int colour_type = png_get_color_type(png, info);
  const int bit_depth = png_get_bit_depth(png, info);
  if (colour_type == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(png);
  if (colour_type == PNG_COLOR_TYPE_GRAY && bit_depth < 8) png_set_expand_gray_1_2_4_to_8(png);
  if (png_get_valid(png, info, PNG_INFO_tRNS) != 0) png_set_tRNS_to_alpha(png);
  png_set_interlace_handling(png);
  png_read_update_info(png, info);
  out.channels = png_get_channels(png, info);
  out.bit_depth = png_get_bit_depth(png, info);
  out.rowbytes = png_get_rowbytes(png, info);
  return true;
}

bool png_read_pixels(PngReader& r, png_bytepp rows) {
  if (setjmp(png_jmpbuf(r.png()))) return false;
  png_read_image(r.png(), rows);
  return true;
}

ImageHeader read_png_header(std::span<const std::uint8_t> bytes, const std::string& name) {
  PngReader reader(bytes);
  if (!reader.ok()) throw FormatError(name, "header", "libpng could not be initialised");
  PngLayout layout;
  if (!png_read_layout(reader, true, layout)) throw FormatError(name, "header", std::string("PNG: ") + reader.error());
  if (layout.width > static_cast<std::uint32_t>(INT_MAX) || layout.height > static_cast<std::uint32_t>(INT_MAX))
    throw FormatError(name, "header", "PNG dimensions too large");
  return {static_cast<int>(layout.width), static_cast<int>(layout.height)};
}

DecodedImage decode_png(std::span<const std::uint8_t> bytes, const std::string& name, std::size_t max_cells) {
  // First the header alone, to refuse oversized images before libpng allocates anything big.
  const auto header = read_png_header(bytes, name);
  check_cells(header, max_cells, name);

  PngReader reader(bytes);
  if (!reader.ok()) throw FormatError(name, "header", "libpng could not be initialised");
  PngLayout layout;
  if (!png_read_layout(reader, false, layout)) throw FormatError(name, "header", std::string("PNG: ") + reader.error());
  if (layout.channels < 1 || layout.channels > 4 || (layout.bit_depth != 8 && layout.bit_depth != 16))
    throw FormatError(name, "header", "unsupported PNG layout");
  const std::size_t w = layout.width;
  const std::size_t h = layout.height;
  const std::size_t bytes_per_sample = layout.bit_depth == 16 ? 2 : 1;
  const auto spp = static_cast<std::size_t>(layout.channels);
  if (layout.rowbytes != w * spp * bytes_per_sample) throw FormatError(name, "header", "unexpected PNG row size");

  std::vector<std::uint8_t> raster(layout.rowbytes * h);
  std::vector<png_bytep> rows(h);
  for (std::size_t y = 0; y < h; ++y) rows[y] = raster.data() + y * layout.rowbytes;
  if (!png_read_pixels(reader, rows.data())) {
    // libpng reads row by row: the row it stopped in is the first incomplete one.
    throw FormatError(name, "PNG data", std::string("PNG: ") + reader.error());
  }

  DecodedImage img;
  img.width = static_cast<int>(w);
  img.height = static_cast<int>(h);
  img.has_alpha = layout.channels == 2 || layout.channels == 4;
  img.colour_channels = layout.channels - (img.has_alpha ? 1 : 0);
  img.maxval = layout.bit_depth == 16 ? 65535 : 255;
  img.samples.resize(w * h * spp);
  if (bytes_per_sample == 1) {
    std::copy(raster.begin(), raster.end(), img.samples.begin());
  } else {
    for (std::size_t i = 0; i < img.samples.size(); ++i)
      img.samples[i] = static_cast<std::uint16_t>((raster[2 * i] << 8) | raster[2 * i + 1]);
  }
  return img;
}

}  // namespace

void check_cells(const ImageHeader& header, std::size_t max_cells, const std::string& name) {
  const auto cells = static_cast<std::uint64_t>(header.width) * static_cast<std::uint64_t>(header.height);
  if (cells > max_cells)
    throw FormatError(name, "header",
                      "image of " + std::to_string(header.width) + " x " + std::to_string(header.height) + " = " +
                          std::to_string(cells) +
                          " cells exceeds MapLoadOptions::max_cells = " + std::to_string(max_cells));
}

bool looks_like_png(std::span<const std::uint8_t> bytes) noexcept {
  return bytes.size() >= kPngSignatureBytes && png_sig_cmp(bytes.data(), 0, kPngSignatureBytes) == 0;
}

ImageHeader read_image_header(std::span<const std::uint8_t> bytes, const std::string& name) {
  if (looks_like_png(bytes)) return read_png_header(bytes, name);
  if (looks_like_pgm(bytes)) {
    const auto h = read_pgm_header(bytes, name);
    return {h.width, h.height};
  }
  throw FormatError(name, "header", "not a PGM (P5/P2) or PNG image");
}

DecodedImage decode_image(std::span<const std::uint8_t> bytes, const std::string& name, std::size_t max_cells) {
  if (looks_like_png(bytes)) return decode_png(bytes, name, max_cells);
  if (looks_like_pgm(bytes)) return decode_pgm(bytes, name, max_cells);
  throw FormatError(name, "header", "not a PGM (P5/P2) or PNG image");
}

std::vector<std::uint8_t> encode_pgm(int width, int height, std::span<const std::uint8_t> grey_top_row_first) {
  const std::string header = "P5\n" + std::to_string(width) + " " + std::to_string(height) + "\n255\n";
  std::vector<std::uint8_t> out(header.begin(), header.end());
  out.insert(out.end(), grey_top_row_first.begin(), grey_top_row_first.end());
  return out;
}

}  // namespace qaview::world::detail
