#pragma once
// Helpers shared by the tests: paths to test data and temporary folders.

#include <cstdlib>
#include <filesystem>
#include <optional>
#include <random>
#include <string>

namespace qaview::test {

/// Where the real building data is expected: <project>/../shared/data/uw-cse.
inline std::filesystem::path expected_shared_data_dir() {
  return std::filesystem::path(QAVIEW_SOURCE_DIR).parent_path() / "shared" / "data" / "uw-cse";
}

/// The real building data folder, or nullopt when absent.
inline std::optional<std::filesystem::path> shared_data_dir() {
  const auto dir = expected_shared_data_dir();
  if (std::filesystem::is_directory(dir)) return dir;
  return std::nullopt;
}

/// The real-data folder; only call from tests built with qaview_add_real_data_test.
inline std::filesystem::path uw_cse() {
  return expected_shared_data_dir();
}

/// A fresh temporary folder, removed when the object goes out of scope.
class TempDir {
public:
  TempDir() {
    std::random_device rd;
    path_ = std::filesystem::temp_directory_path() / ("qaview-test-" + std::to_string(rd()) + std::to_string(rd()));
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const noexcept { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

private:
  std::filesystem::path path_;
};

}  // namespace qaview::test
