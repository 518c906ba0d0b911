#include "qaview/core/atomic_file.hpp"

#include <fstream>
#include <random>
#include <string>
#include <system_error>

#include "qaview/core/error.hpp"

namespace qaview {
namespace {

std::filesystem::path temporary_sibling(const std::filesystem::path& path) {
  // Unique per call without global state: a random suffix from the OS entropy source.
  std::random_device rd;
  const auto suffix = std::to_string(rd()) + std::to_string(rd());
  auto tmp = path;
  tmp += ".tmp-" + suffix;
  return tmp;
}

}  // namespace

void write_atomically(const std::filesystem::path& path,
                      const std::function<void(const std::filesystem::path& tmp)>& write) {
  const auto tmp = temporary_sibling(path);
  try {
    write(tmp);
  } catch (...) {
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    throw;
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    throw IoError(path.string(), "cannot replace file: " + ec.message());
  }
}

void write_all_atomically(const std::vector<PendingFile>& files) {
  std::vector<std::filesystem::path> staged;
  try {
    for (const auto& f : files) {
      staged.push_back(temporary_sibling(f.path));
      f.write(staged.back());
    }
  } catch (...) {
    std::error_code ec;
    for (const auto& p : staged) std::filesystem::remove(p, ec);
    throw;
  }
  for (std::size_t i = 0; i < files.size(); ++i) {
    std::error_code ec;
    std::filesystem::rename(staged[i], files[i].path, ec);
    if (ec) {
      for (std::size_t j = i; j < staged.size(); ++j) std::filesystem::remove(staged[j], ec);
      throw IoError(files[i].path.string(), "cannot replace file: " + ec.message());
    }
  }
}

void write_text_atomically(const std::filesystem::path& path, std::string_view contents) {
  write_atomically(path, [&](const std::filesystem::path& tmp) {
    std::ofstream out(tmp, std::ios::binary);
    if (!out) throw IoError(path.string(), "cannot open for writing");
    out.write(contents.data(), static_cast<std::streamsize>(contents.size()));
    out.close();
    if (!out) throw IoError(path.string(), "write failed");
  });
}

}  // namespace qaview
