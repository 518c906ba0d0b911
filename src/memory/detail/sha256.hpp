#pragma once
// SHA-256, for naming stored images by their content and a map by its cells: OpenSSL's EVP digest
// (libcrypto), behind a small class so that no OpenSSL header leaves this module's sources.
#include <cstdint>
#include <memory>
#include <span>
#include <string>

namespace qaview::memory::detail {

/// Incremental SHA-256.
class Sha256 {
public:
  Sha256();
  ~Sha256();
  Sha256(const Sha256&) = delete;
  Sha256& operator=(const Sha256&) = delete;
  void update(std::span<const std::uint8_t> bytes);
  void update(const void* data, std::size_t size) {
    update(std::span<const std::uint8_t>(static_cast<const std::uint8_t*>(data), size));
  }
  /// The digest as 64 lowercase hex digits; the object is spent afterwards.
  std::string hex();

private:
  struct Context;
  std::unique_ptr<Context> ctx_;
};

}  // namespace qaview::memory::detail
