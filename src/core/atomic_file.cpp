#include "qaview/core/atomic_file.hpp"

#include <fstream>
#include <string>

#include "qaview/core/error.hpp"
#include "qaview/core/output_set.hpp"

namespace qaview {

void write_atomically(const std::filesystem::path& path,
                      const std::function<void(const std::filesystem::path& tmp)>& write) {
  OutputSet outputs;
  outputs.add(path, write);
  outputs.commit();
}

void write_text_file(const std::filesystem::path& path, std::string_view contents) {
  std::ofstream out(path, std::ios::binary);
  if (!out) throw IoError(path.string(), "cannot open for writing");
  out.write(contents.data(), static_cast<std::streamsize>(contents.size()));
  out.close();
  if (!out) throw IoError(path.string(), "write failed");
}

void write_text_atomically(const std::filesystem::path& path, std::string_view contents) {
  write_atomically(path, [&](const std::filesystem::path& tmp) { write_text_file(tmp, contents); });
}

}  // namespace qaview
