#include "qaview/core/output_set.hpp"

#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <random>
#include <system_error>

#include "qaview/core/error.hpp"
#include "qaview/core/strings.hpp"

namespace qaview {
namespace {

namespace fs = std::filesystem;

/// A fresh hidden name beside `path` that keeps its extension (writers that choose the format by
/// the extension see the destination's): `.<name>.<pid>-<random>.tmp<ext>`, unique per call
/// without global state (a random suffix from the OS entropy source); the process id tells a
/// later run whose temporary it is (sweep_stale_temporaries).
fs::path temporary_beside(const fs::path& path) {
  std::random_device rd;
  const std::string suffix = std::to_string(::getpid()) + "-" + std::to_string(rd()) + std::to_string(rd());
  std::string name(".");
  name += path.filename().string();
  name += '.';
  name += suffix;
  name += ".tmp";
  name += path.extension().string();
  return path.parent_path() / name;
}

/// Removes the temporaries of `dest` that a process which is gone left (killed while writing,
/// e.g. by SIGXFSZ): regular files named `.<name>.<pid>-<digits>.tmp<ext>`, nothing else.
void sweep_stale_temporaries(const fs::path& dest) {
  const std::string prefix = "." + dest.filename().string() + ".";
  const std::string suffix = ".tmp" + dest.extension().string();
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dest.parent_path(), ec)) {
    const std::string name = entry.path().filename().string();
    if (name.size() <= prefix.size() + suffix.size() || name.compare(0, prefix.size(), prefix) != 0 ||
        name.compare(name.size() - suffix.size(), suffix.size(), suffix) != 0)
      continue;
    const std::string middle = name.substr(prefix.size(), name.size() - prefix.size() - suffix.size());
    const std::size_t dash = middle.find('-');
    if (dash == 0 || dash == std::string::npos || dash > 9 || middle.find_first_not_of("0123456789") != dash ||
        middle.find_first_not_of("0123456789", dash + 1) != std::string::npos || dash + 1 == middle.size())
      continue;
    const long pid = std::stol(middle.substr(0, dash));
    std::error_code e2;
    if (::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH && entry.is_regular_file(e2) && !entry.is_symlink(e2))
      fs::remove(entry.path(), e2);
  }
}

void remove_quietly(const fs::path& p) {
  std::error_code ignored;
  fs::remove(p, ignored);
}

std::string kind_of(const fs::file_status& st) {
  switch (st.type()) {
    case fs::file_type::directory:
      return "a directory";
    case fs::file_type::fifo:
      return "a FIFO";
    case fs::file_type::block:
    case fs::file_type::character:
      return "a device";
    case fs::file_type::socket:
      return "a socket";
    default:
      return "not a regular file";
  }
}

std::string quoted(const fs::path& p) {
  return "'" + p.string() + "'";
}

/// The real path of an input for comparison (its folder's real path when it does not exist).
fs::path real_input(const fs::path& p) {
  std::error_code ec;
  fs::path r = fs::weakly_canonical(p, ec);
  return ec ? fs::absolute(p, ec).lexically_normal() : r;
}

}  // namespace

void OutputSet::add(const fs::path& path, Writer write, std::vector<std::string> extensions) {
  if (path.empty()) return;
  for (const Item& item : items_)
    if (item.path == path) throw InvalidArgument(path.string(), "given as two outputs");
  for (std::string& e : extensions) e = ascii_lower(e);
  items_.push_back({path, std::move(write), std::move(extensions)});
}

void OutputSet::add_input(const fs::path& path) {
  if (!path.empty()) inputs_.push_back(path);
}

void OutputSet::add_inputs(const std::vector<fs::path>& paths) {
  for (const auto& p : paths) add_input(p);
}

std::vector<fs::path> OutputSet::paths() const {
  std::vector<fs::path> out;
  for (const Item& item : items_) out.push_back(item.path);
  return out;
}

void OutputSet::check() const {
  (void)resolve();
}

std::vector<fs::path> OutputSet::resolve() const {
  std::vector<fs::path> real;
  std::vector<fs::path> inputs;
  for (const fs::path& in : inputs_) inputs.push_back(real_input(in));
  for (const Item& item : items_) {
    const fs::path& path = item.path;
    const std::string name = path.string();
    if (!item.extensions.empty()) {
      const std::string ext = ascii_lower(path.extension().string());
      bool ok = false;
      for (const auto& e : item.extensions) ok = ok || e == ext;
      if (!ok) {
        std::string list;
        for (std::size_t i = 0; i < item.extensions.size(); ++i)
          list += (i == 0 ? "" : i + 1 == item.extensions.size() ? " or " : ", ") + item.extensions[i];
        throw InvalidArgument(name, "extension must be " + list + " (got " + quoted(path.extension()) + ")");
      }
    }
    if (path.filename().empty() || path.filename() == "." || path.filename() == "..")
      throw IoError(name, "is a folder name, not a file name");
    std::error_code ec;
    fs::path dest;
    const fs::file_status link = fs::symlink_status(path, ec);
    if (fs::exists(link)) {
      const fs::file_status target = fs::status(path, ec);
      if (ec || !fs::exists(target))
        throw IoError(name, "is a dangling symbolic link or a link loop: refusing to write through it");
      if (!fs::is_regular_file(target))
        throw IoError(name, "exists and is " + kind_of(target) +
                                (fs::is_symlink(link) ? " (through a symbolic link)" : "") +
                                ", not a regular file: refusing to replace it");
      dest = fs::canonical(path, ec);
      if (ec) throw IoError(name, "cannot resolve the path: " + ec.message());
    } else {
      const fs::path parent = path.parent_path().empty() ? fs::path(".") : path.parent_path();
      const fs::file_status folder = fs::status(parent, ec);
      if (!fs::exists(folder)) throw IoError(name, "the folder " + quoted(parent) + " does not exist");
      if (!fs::is_directory(folder)) throw IoError(name, quoted(parent) + " is not a folder");
      dest = fs::canonical(parent, ec) / path.filename();
      if (ec) throw IoError(name, "cannot resolve the folder " + quoted(parent) + ": " + ec.message());
    }
    if (::access(dest.parent_path().c_str(), W_OK) != 0)
      throw IoError(name, "cannot write in the folder " + quoted(dest.parent_path()) + ": " +
                              std::error_code(errno, std::generic_category()).message());
    for (std::size_t k = 0; k < inputs.size(); ++k) {
      std::error_code eq;
      if (inputs[k] == dest || fs::equivalent(inputs[k], dest, eq))
        throw InvalidArgument(name, "is also an input (" + quoted(inputs_[k]) + "): refusing to overwrite it");
    }
    for (std::size_t k = 0; k < real.size(); ++k)
      if (real[k] == dest) throw InvalidArgument(name, "is the same file as the output " + quoted(items_[k].path));
    real.push_back(dest);
  }
  return real;
}

void OutputSet::commit() {
  const std::vector<fs::path> dests = resolve();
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
          fs::rename(s.backup, dests[i], ec);
        else
          fs::remove(dests[i], ec);
      } else if (!s.backup.empty()) {
        remove_quietly(s.backup);
      }
    }
  };
  for (const fs::path& dest : dests) sweep_stale_temporaries(dest);
  try {
    for (std::size_t i = 0; i < items_.size(); ++i) {
      staged[i].tmp = temporary_beside(dests[i]);
      items_[i].write(staged[i].tmp);
    }
    for (std::size_t i = 0; i < items_.size(); ++i) {
      Staged& s = staged[i];
      const fs::path& dest = dests[i];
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
          throw IoError(items_[i].path.string(), "cannot keep a copy of the previous file: " + ec.message());
        }
      }
      fs::rename(s.tmp, dest, ec);
      if (ec) throw IoError(items_[i].path.string(), "cannot replace file: " + ec.message());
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
