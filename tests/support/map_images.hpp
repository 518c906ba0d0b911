#pragma once
// Image files for map tests, written byte by byte without the decoder under test: binary and
// ASCII PGM, PNG (stored deflate blocks), 24-bit BMP; and small file helpers.

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

namespace qaview::test::images {

using Bytes = std::vector<std::uint8_t>;

inline void write_bytes(const std::filesystem::path& path, const Bytes& bytes) {
  std::ofstream out(path, std::ios::binary);
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
}

inline void write_text(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

inline Bytes read_bytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return Bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

/// Binary PGM; 16-bit samples big-endian when maxval > 255.
inline Bytes pgm_p5(int w, int h, int maxval, const std::vector<int>& samples) {
  const std::string header =
      "P5\n# test image\n" + std::to_string(w) + " " + std::to_string(h) + "\n" + std::to_string(maxval) + "\n";
  Bytes out(header.begin(), header.end());
  for (const int s : samples) {
    if (maxval > 255) out.push_back(static_cast<std::uint8_t>(s >> 8));
    out.push_back(static_cast<std::uint8_t>(s & 0xff));
  }
  return out;
}

inline Bytes pgm_p2(int w, int h, int maxval, const std::vector<int>& samples) {
  std::string text = "P2\n" + std::to_string(w) + " " + std::to_string(h) + "\n" + std::to_string(maxval) + "\n";
  for (const int s : samples) text += std::to_string(s) + " ";
  text += "\n";
  return Bytes(text.begin(), text.end());
}

// A minimal PNG writer independent of libpng: stored (uncompressed) deflate blocks.
inline std::uint32_t crc32(const Bytes& data, std::size_t from) {
  std::uint32_t c = 0xffffffffU;
  for (std::size_t i = from; i < data.size(); ++i) {
    c ^= data[i];
    for (int k = 0; k < 8; ++k) c = (c & 1U) != 0 ? 0xedb88320U ^ (c >> 1) : c >> 1;
  }
  return c ^ 0xffffffffU;
}

inline void put32(Bytes& out, std::uint32_t v) {
  for (int s = 24; s >= 0; s -= 8) out.push_back(static_cast<std::uint8_t>(v >> s));
}

inline void chunk(Bytes& png, const char* type, const Bytes& data) {
  put32(png, static_cast<std::uint32_t>(data.size()));
  Bytes body(type, type + 4);
  body.insert(body.end(), data.begin(), data.end());
  png.insert(png.end(), body.begin(), body.end());
  put32(png, crc32(body, 0));
}

/// `rows`: the raw bytes of each scanline (without the filter byte).
inline Bytes png(int w, int h, int bit_depth, int colour_type, const std::vector<Bytes>& rows, const Bytes& plte = {},
                 const Bytes& trns = {}) {
  Bytes out = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  Bytes ihdr;
  put32(ihdr, static_cast<std::uint32_t>(w));
  put32(ihdr, static_cast<std::uint32_t>(h));
  ihdr.push_back(static_cast<std::uint8_t>(bit_depth));
  ihdr.push_back(static_cast<std::uint8_t>(colour_type));
  ihdr.push_back(0);
  ihdr.push_back(0);
  ihdr.push_back(0);
  chunk(out, "IHDR", ihdr);
  if (!plte.empty()) chunk(out, "PLTE", plte);
  if (!trns.empty()) chunk(out, "tRNS", trns);
  Bytes raw;
  for (const auto& r : rows) {
    raw.push_back(0);  // filter type None
    raw.insert(raw.end(), r.begin(), r.end());
  }
  Bytes z = {0x78, 0x01, 0x01};  // zlib header; one final stored block
  const auto len = static_cast<std::uint16_t>(raw.size());
  z.push_back(static_cast<std::uint8_t>(len & 0xff));
  z.push_back(static_cast<std::uint8_t>(len >> 8));
  z.push_back(static_cast<std::uint8_t>(~len & 0xff));
  z.push_back(static_cast<std::uint8_t>((~len >> 8) & 0xff));
  z.insert(z.end(), raw.begin(), raw.end());
  std::uint32_t a = 1, b = 0;
  for (const auto byte : raw) {
    a = (a + byte) % 65521;
    b = (b + a) % 65521;
  }
  put32(z, (b << 16) | a);
  chunk(out, "IDAT", z);
  chunk(out, "IEND", {});
  return out;
}

/// A 24-bit uncompressed BMP (BITMAPINFOHEADER, bottom-up rows padded to 4 bytes) of RGB pixels
/// given top row first, as `rgb[3 · (y · w + x) + c]`.
inline Bytes bmp24(int w, int h, const std::vector<std::uint8_t>& rgb) {
  const auto le = [](Bytes& out, std::uint32_t v, int bytes) {
    for (int i = 0; i < bytes; ++i) out.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
  };
  const std::uint32_t row = (static_cast<std::uint32_t>(w) * 3 + 3) / 4 * 4;
  const std::uint32_t data = row * static_cast<std::uint32_t>(h);
  Bytes out = {'B', 'M'};
  le(out, 54 + data, 4);
  le(out, 0, 4);
  le(out, 54, 4);
  le(out, 40, 4);  // BITMAPINFOHEADER
  le(out, static_cast<std::uint32_t>(w), 4);
  le(out, static_cast<std::uint32_t>(h), 4);  // positive: bottom-up
  le(out, 1, 2);
  le(out, 24, 2);
  le(out, 0, 4);  // no compression
  le(out, data, 4);
  le(out, 2835, 4);
  le(out, 2835, 4);
  le(out, 0, 4);
  le(out, 0, 4);
  for (int y = h - 1; y >= 0; --y) {
    for (int x = 0; x < w; ++x) {
      const auto i = 3 * (static_cast<std::size_t>(y) * static_cast<std::size_t>(w) + static_cast<std::size_t>(x));
      out.push_back(rgb[i + 2]);  // B, G, R
      out.push_back(rgb[i + 1]);
      out.push_back(rgb[i]);
    }
    for (std::uint32_t pad = static_cast<std::uint32_t>(w) * 3; pad < row; ++pad) out.push_back(0);
  }
  return out;
}

}  // namespace qaview::test::images
