#include "qaview/core/output_set.hpp"

#include <random>
#include <system_error>

#include "qaview/core/error.hpp"

namespace qaview {
namespace {

namespace fs = std::filesystem;

/// A fresh hidden name beside `path` that keeps its extension (writers that choose the format by
/// the extension see the destination's): `.<name>.<random>.tmp<ext>`, unique per call without
/// global state (a random suffix from the OS entropy source).
fs::path temporary_beside(const fs::path& path) {
  std::random_device rd;
  const std::string suffix = std::to_string(rd()) + std::to_string(rd());
  std::string name(".");
  name += path.filename().string();
  name += '.';
  name += suffix;
  name += ".tmp";
  name += path.extension().string();
  return path.parent_path() / name;
}

void remove_quietly(const fs::path& p) {
  std::error_code ignored;
  fs::remove(p, ignored);
}

}  // namespace

void OutputSet::add(const fs::path& path, Writer write) {
  if (path.empty()) return;
  for (const Item& item : items_)
    if (item.path == path) throw InvalidArgument(path.string(), "given as two outputs");
  items_.push_back({path, std::move(write)});
}

std::vector<fs::path> OutputSet::paths() const {
  std::vector<fs::path> out;
  for (const Item& item : items_) out.push_back(item.path);
  return out;
}

void OutputSet::commit() {
  struct Staged {
    fs::path tmp;
    fs::path backup;  // a hard link to the previous file, when there was one and it was replaced
    bool renamed = false;
  };
  std::vector<Staged> staged(items_.size());
  const auto roll_back = [&] {
    for (std::size_t i = 0; i < items_.size(); ++i) {
      Staged& s = staged[i];
      if (!s.tmp.empty() && !s.renamed) remove_quietly(s.tmp);
      if (s.renamed) {
        std::error_code ec;
        if (!s.backup.empty())
          fs::rename(s.backup, items_[i].path, ec);
        else
          fs::remove(items_[i].path, ec);
      } else if (!s.backup.empty()) {
        remove_quietly(s.backup);
      }
    }
  };
  try {
    for (std::size_t i = 0; i < items_.size(); ++i) {
      staged[i].tmp = temporary_beside(items_[i].path);
      items_[i].write(staged[i].tmp);
    }
    for (std::size_t i = 0; i < items_.size(); ++i) {
      Staged& s = staged[i];
      const fs::path& dest = items_[i].path;
      std::error_code ec;
      if (items_.size() > 1 && fs::is_regular_file(dest, ec)) {
        // Keep the previous file reachable so that a later failure can put it back.
        s.backup = temporary_beside(dest);
        fs::create_hard_link(dest, s.backup, ec);
        if (ec) {
          ec.clear();
          fs::copy_file(dest, s.backup, ec);
        }
        if (ec) {
          s.backup.clear();
          throw IoError(dest.string(), "cannot keep a copy of the previous file: " + ec.message());
        }
      }
      fs::rename(s.tmp, dest, ec);
      if (ec) throw IoError(dest.string(), "cannot replace file: " + ec.message());
      s.renamed = true;
    }
  } catch (...) {
    roll_back();
    throw;
  }
  for (Staged& s : staged)
    if (!s.backup.empty()) remove_quietly(s.backup);
}

}  // namespace qaview
