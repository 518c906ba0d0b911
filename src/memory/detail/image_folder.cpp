#include "memory/detail/image_folder.hpp"

#include <dirent.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <memory>
#include <utility>

#include "qaview/core/error.hpp"

namespace qaview::memory::detail {
namespace {

namespace fs = std::filesystem;

bool is_hex64(std::string_view s) {
  if (s.size() != 64) return false;
  for (const char c : s)
    if (!((c >= '0' && c <= '9') || (c >= 'a' && c <= 'f'))) return false;
  return true;
}

std::string reason(int e) {
  return std::strerror(e);
}

/// Reads `fd` to its end (at most `max_bytes` + 1 bytes). -1 and errno on failure.
bool read_all(int fd, std::vector<std::uint8_t>& out, std::size_t max_bytes) {
  std::uint8_t buffer[1 << 16];
  while (out.size() <= max_bytes) {
    const ssize_t n = ::read(fd, buffer, sizeof buffer);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) return false;
    if (n == 0) return true;
    out.insert(out.end(), buffer, buffer + n);
  }
  return true;
}

}  // namespace

bool is_image_name(std::string_view name) {
  return name.size() == 68 && name.substr(64) == ".png" && is_hex64(name.substr(0, 64));
}

bool is_temporary_name(std::string_view name) {
  constexpr std::string_view kPrefix = ".tmp-";
  if (name.size() < kPrefix.size() + 68 + 2 || name.substr(0, kPrefix.size()) != kPrefix) return false;
  if (!is_image_name(name.substr(kPrefix.size(), 68)) || name[kPrefix.size() + 68] != '-') return false;
  for (const char c : name.substr(kPrefix.size() + 69))
    if (c < '0' || c > '9') return false;
  return true;
}

ImageFolder::~ImageFolder() {
  if (fd_ >= 0) ::close(fd_);
}

ImageFolder::ImageFolder(ImageFolder&& other) noexcept
    : fd_(std::exchange(other.fd_, -1)), made_(other.made_), path_(std::move(other.path_)) {}

ImageFolder& ImageFolder::operator=(ImageFolder&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = std::exchange(other.fd_, -1);
    made_ = other.made_;
    path_ = std::move(other.path_);
  }
  return *this;
}

ImageFolder ImageFolder::open(const fs::path& path, bool create) {
  ImageFolder f;
  f.path_ = path;
  if (create) {
    if (::mkdir(path.c_str(), 0755) == 0)
      f.made_ = true;
    else if (errno != EEXIST)
      throw IoError(path.string(), "cannot create the image folder: " + reason(errno));
  }
  f.fd_ = ::open(path.c_str(), O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
  if (f.fd_ < 0) {
    const int e = errno;
    struct stat st {};
    if (::lstat(path.c_str(), &st) == 0 && S_ISLNK(st.st_mode))
      throw IoError(path.string(), "the image folder is a symbolic link: refusing to follow it");
    if (e == ENOTDIR) throw IoError(path.string(), "the image folder is not a folder");
    if (e == ENOENT) throw IoError(path.string(), "the image folder is missing");
    throw IoError(path.string(), "cannot open the image folder: " + reason(e));
  }
  return f;
}

ImageFolder::Kind ImageFolder::kind(std::string_view name) const {
  struct stat st {};
  const std::string n(name);
  if (fd_ < 0 || ::fstatat(fd_, n.c_str(), &st, AT_SYMLINK_NOFOLLOW) != 0) return Kind::absent;
  return S_ISREG(st.st_mode) ? Kind::regular : Kind::other;
}

std::vector<std::string> ImageFolder::names() const {
  std::vector<std::string> out;
  const int dup = ::openat(fd_, ".", O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dup < 0) throw IoError(path_.string(), "cannot list the images: " + reason(errno));
  const std::unique_ptr<DIR, int (*)(DIR*)> dir(::fdopendir(dup), ::closedir);
  if (!dir) {
    const int e = errno;
    ::close(dup);
    throw IoError(path_.string(), "cannot list the images: " + reason(e));
  }
  errno = 0;
  while (const dirent* d = ::readdir(dir.get())) {
    const std::string_view n = d->d_name;
    if (n != "." && n != "..") out.emplace_back(n);
    errno = 0;
  }
  if (errno != 0) throw IoError(path_.string(), "cannot list the images: " + reason(errno));
  return out;
}

std::vector<std::uint8_t> ImageFolder::read(std::string_view name, std::size_t max_bytes,
                                            const std::string& missing) const {
  const fs::path file = path_ / std::string(name);
  if (fd_ < 0) throw IoError(file.string(), missing);
  const std::string n(name);
  // Non-blocking: a FIFO in the folder is refused at once instead of waited on.
  const int fd = ::openat(fd_, n.c_str(), O_RDONLY | O_NOFOLLOW | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    const int e = errno;
    if (e == ENOENT) throw IoError(file.string(), missing);
    if (e == ELOOP) throw IoError(file.string(), "is a symbolic link: refusing to follow it");
    throw IoError(file.string(), "cannot open the image: " + reason(e));
  }
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  struct stat st {};
  if (::fstat(fd, &st) != 0) throw IoError(file.string(), "cannot read the image: " + reason(errno));
  if (!S_ISREG(st.st_mode)) throw IoError(file.string(), "not a regular file (a FIFO, device or folder)");
  if (static_cast<std::uint64_t>(st.st_size) > max_bytes)
    throw IoError(file.string(), "the image is larger than " + std::to_string(max_bytes) + " bytes");
  std::vector<std::uint8_t> bytes;
  bytes.reserve(static_cast<std::size_t>(st.st_size));
  if (!read_all(fd, bytes, max_bytes)) throw IoError(file.string(), "reading the image failed: " + reason(errno));
  if (bytes.size() > max_bytes)
    throw IoError(file.string(), "the image is larger than " + std::to_string(max_bytes) + " bytes");
  return bytes;
}

void ImageFolder::write(std::string_view temporary, std::string_view name, std::span<const std::uint8_t> bytes,
                        bool sync) const {
  const fs::path report = path_ / std::string(name);
  const std::string tmp(temporary), final_name(name);
  // A leftover of this process id is ours (a crashed process of the same id): replaced.
  if (kind(tmp) == Kind::regular) ::unlinkat(fd_, tmp.c_str(), 0);
  const int fd = ::openat(fd_, tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
  if (fd < 0) throw IoError(report.string(), "cannot create the image: " + reason(errno));
  const auto fail = [&](const std::string& what, int e) {
    ::unlinkat(fd_, tmp.c_str(), 0);
    throw IoError(report.string(), what + reason(e));
  };
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int e = n < 0 ? errno : ENOSPC;
      ::close(fd);
      fail("writing the image failed: ", e);
    }
    done += static_cast<std::size_t>(n);
  }
  if (sync && ::fsync(fd) != 0) {
    const int e = errno;
    ::close(fd);
    fail("flushing the image failed: ", e);
  }
  if (::close(fd) != 0) fail("closing the image failed: ", errno);
  if (::renameat(fd_, tmp.c_str(), fd_, final_name.c_str()) != 0) fail("renaming the image failed: ", errno);
  if (sync && ::fsync(fd_) != 0) throw IoError(path_.string(), "flushing the folder failed: " + reason(errno));
}

bool ImageFolder::remove(std::string_view name) const {
  if (kind(name) != Kind::regular) return false;
  const std::string n(name);
  return ::unlinkat(fd_, n.c_str(), 0) == 0;
}

std::optional<std::string> ImageFolder::marker() const {
  const Kind k = kind(kFolderMarker);
  if (k == Kind::absent) return std::nullopt;
  if (k != Kind::regular) return std::string();
  const auto bytes = read(kFolderMarker, 4096, "the marker is missing");
  return std::string(bytes.begin(), bytes.end());
}

void ImageFolder::write_marker(const std::string& text) const {
  const std::string tmp = std::string(kFolderMarker) + ".tmp-" + std::to_string(::getpid());
  const auto* data = reinterpret_cast<const std::uint8_t*>(text.data());
  write(tmp, kFolderMarker, std::span<const std::uint8_t>(data, text.size()), true);
}

}  // namespace qaview::memory::detail
