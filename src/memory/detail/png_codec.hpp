#pragma once
// PNG encoding to and decoding from memory (libpng), so that an image can be named by the hash
// of its bytes before it is written.
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "qaview/render/image.hpp"

namespace qaview::memory::detail {

/// The image as 8-bit RGB PNG bytes; `level` is zlib's compression level (0-9); `filter`: libpng's
/// adaptive row filters (else none).
std::vector<std::uint8_t> encode_png(const render::Image& image, int level, bool filter);
/// Decodes 8-bit RGB PNG bytes (as encode_png writes them; grey or alpha are converted).
/// Throws FormatError naming `name` for bytes that are not such a PNG.
render::Image decode_png(std::span<const std::uint8_t> bytes, const std::string& name);

}  // namespace qaview::memory::detail
