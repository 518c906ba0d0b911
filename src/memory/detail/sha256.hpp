#pragma once
// SHA-256 (FIPS 180-4), for naming stored images by their content and a map by its cells.
#include <array>
#include <cstdint>
#include <span>
#include <string>

namespace qaview::memory::detail {

/// Incremental SHA-256.
class Sha256 {
public:
  Sha256();
  void update(std::span<const std::uint8_t> bytes);
  void update(const void* data, std::size_t size) {
    update(std::span<const std::uint8_t>(static_cast<const std::uint8_t*>(data), size));
  }
  /// The digest as 64 lowercase hex digits; the object is spent afterwards.
  std::string hex();

private:
  void block(const std::uint8_t* p);
  std::array<std::uint32_t, 8> h_;
  std::array<std::uint8_t, 64> buffer_{};
  std::size_t buffered_ = 0;
  std::uint64_t length_ = 0;
};

}  // namespace qaview::memory::detail
