#pragma once
/// @file
/// Write-then-rename output so that a failed or cancelled run never leaves a
/// half-written file where a good one (or none) was.

#include <filesystem>
#include <functional>
#include <string_view>
#include <vector>

namespace qaview {

/// Writes `path` atomically: `write` is called with a temporary path in the
/// same directory; when it returns normally the temporary file is renamed to
/// `path`, and when it throws the temporary file is removed and the exception
/// propagates. Throws qaview::IoError when the rename fails.
void write_atomically(const std::filesystem::path& path,
                      const std::function<void(const std::filesystem::path& tmp)>& write);

/// Writes `contents` to `path` atomically (see write_atomically).
void write_text_atomically(const std::filesystem::path& path, std::string_view contents);

/// One output of write_all_atomically(): its destination and the function that writes it to the
/// temporary path it is given.
struct PendingFile {
  std::filesystem::path path;
  std::function<void(const std::filesystem::path& tmp)> write;
};

/// Writes several outputs so that a failure leaves none of them: each is written to a temporary
/// beside its destination, and only when all succeeded are they renamed into place. When a write
/// throws, every temporary is removed and the exception propagates; a failed rename throws
/// qaview::IoError.
void write_all_atomically(const std::vector<PendingFile>& files);

}  // namespace qaview
