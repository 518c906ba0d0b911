#pragma once
// Private: the image memory's folder of PNG files, held open as a directory descriptor. Every
// file is reached relative to it (openat, unlinkat, renameat with O_NOFOLLOW), never through a
// path, so that no symbolic link, `..` or absolute name leads outside it; only names of the
// memory's own forms (is_image_name, is_temporary_name) are ever created or removed, and only
// regular files are read or removed (a FIFO or device is never opened for reading blocked).
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace qaview::memory::detail {

/// Whether `name` is an image name the memory generates: 64 lowercase hex digits and `.png`.
bool is_image_name(std::string_view name);
/// Whether `name` is one of the memory's image temporaries: `.tmp-` + an image name + `-` + digits.
bool is_temporary_name(std::string_view name);

/// The marker file a memory writes into the image folder it made (`.qaview-memory`).
inline constexpr const char* kFolderMarker = ".qaview-memory";

/// The image folder, open. Move-only.
class ImageFolder {
public:
  ImageFolder() = default;
  ~ImageFolder();
  ImageFolder(ImageFolder&& other) noexcept;
  ImageFolder& operator=(ImageFolder&& other) noexcept;
  ImageFolder(const ImageFolder&) = delete;
  ImageFolder& operator=(const ImageFolder&) = delete;

  /// Opens the folder at `path` without following a symbolic link, making it first when absent
  /// and `create` (made() says so). Throws IoError naming `path` for a symbolic link, a file that
  /// is not a folder, an absent folder (without `create`) or any other failure.
  static ImageFolder open(const std::filesystem::path& path, bool create);

  bool is_open() const noexcept { return fd_ >= 0; }
  bool made() const noexcept { return made_; }
  const std::filesystem::path& path() const noexcept { return path_; }

  /// What `name` is in the folder (symbolic links not followed).
  enum class Kind { absent, regular, other };
  Kind kind(std::string_view name) const;
  /// The names in the folder (`.` and `..` left out).
  std::vector<std::string> names() const;

  /// The bytes of the regular file `name`. Throws IoError naming the file: `missing` when it is
  /// absent, a symbolic link, not a regular file (never waited on: opened non-blocking), larger
  /// than `max_bytes`, unreadable.
  std::vector<std::uint8_t> read(std::string_view name, std::size_t max_bytes, const std::string& missing) const;
  /// Writes `bytes` to the new file `temporary`, flushes it when `sync`, renames it to `name`
  /// (replacing what was there) and flushes the folder when `sync`. The temporary is removed on
  /// failure. Throws IoError naming `name`'s path with the system's reason.
  void write(std::string_view temporary, std::string_view name, std::span<const std::uint8_t> bytes, bool sync) const;
  /// Removes the regular file `name` (never a link, folder, FIFO or device): false when nothing
  /// was removed.
  bool remove(std::string_view name) const;

  /// The marker's text, nullopt when there is none (a symbolic link or other non-regular file
  /// counts as a marker that matches nothing: "").
  std::optional<std::string> marker() const;
  /// Writes the marker (through a temporary and a rename). Throws IoError.
  void write_marker(const std::string& text) const;

private:
  int fd_ = -1;
  bool made_ = false;
  std::filesystem::path path_;
};

}  // namespace qaview::memory::detail
