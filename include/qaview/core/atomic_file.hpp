#pragma once
/// @file
/// Write-then-rename output so that a failed or cancelled run never leaves a
/// half-written file where a good one (or none) was.

#include <filesystem>
#include <functional>
#include <string_view>

namespace qaview {

/// Writes `path` atomically: `write` is called with a temporary path in the
/// same directory; when it returns normally the temporary file is renamed to
/// `path`, and when it throws the temporary file is removed and the exception
/// propagates. Throws qaview::IoError when the rename fails.
void write_atomically(const std::filesystem::path& path,
                      const std::function<void(const std::filesystem::path& tmp)>& write);

/// Writes `contents` to `path` (not atomically: for a writer of write_atomically() or OutputSet,
/// which give it a temporary path). Throws IoError naming `path` when it cannot be written.
void write_text_file(const std::filesystem::path& path, std::string_view contents);

/// Writes `contents` to `path` atomically (see write_atomically).
void write_text_atomically(const std::filesystem::path& path, std::string_view contents);

}  // namespace qaview
