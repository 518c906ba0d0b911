#pragma once
/// @file
/// Several output files that are written together or not at all, under one policy for every tool:
///
/// - before any work (check()): every output and every declared input is resolved to its real
///   path; an output that is an input (the same file, also through a link) or another output is
///   refused, as is an existing output that is not a regular file (a directory, FIFO, device,
///   socket, or a symbolic link to one, or a dangling link), an output whose folder is missing or
///   not writable, and an output whose extension is not one its writer accepts;
/// - an output that is a symbolic link to a regular file is written through: the link stays and
///   its target is replaced;
/// - each output is written to a hidden temporary beside its (resolved) destination, and only
///   when every one succeeded are they renamed into place. A failure or a cancel leaves none of
///   them and deletes nothing that was there before (the temporaries have unique names, so a
///   user's `X.partial` is never touched); errors carry the system's reason (errno);
/// - a temporary of a process that is gone (killed while writing, e.g. by SIGXFSZ) is removed by
///   the next commit() of the same output (the temporaries carry their process id).

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace qaview {

/// A group of outputs committed together (see the file comment).
class OutputSet {
public:
  /// Writes a file given the path to write to: a hidden temporary beside the destination with the
  /// destination's extension.
  using Writer = std::function<void(const std::filesystem::path& tmp)>;

  /// Adds an output; an empty `path` is ignored (an optional output that was not asked for).
  /// `extensions` are the extensions the writer accepts (e.g. `{".bt", ".ot"}`, compared without
  /// case); empty accepts any. Throws InvalidArgument naming the path when it was added already.
  void add(const std::filesystem::path& path, Writer write, std::vector<std::string> extensions = {});
  /// Declares a file the command reads: no output may be it. An empty `path` is ignored.
  void add_input(const std::filesystem::path& path);
  /// The same for several inputs.
  void add_inputs(const std::vector<std::filesystem::path>& paths);
  /// The destinations added so far, in order.
  std::vector<std::filesystem::path> paths() const;
  /// True when no output was added.
  bool empty() const noexcept { return items_.empty(); }

  /// Checks every output against the policy (see the file comment) without writing anything.
  /// Throws InvalidArgument naming the output for an output that is an input or another output,
  /// or has an extension its writer does not accept; IoError naming the output for a non-regular
  /// existing output or a missing or read-only folder. Call it before the work starts; commit()
  /// checks again.
  void check() const;

  /// check(), then writes every output to its temporary, then renames them all. On any error
  /// (thrown by a writer, or IoError for a rename, with the system's reason) every temporary is
  /// removed, the outputs already renamed are put back as they were (an output that did not exist
  /// before is removed again), and the error propagates.
  void commit();

private:
  struct Item {
    std::filesystem::path path;
    Writer write;
    std::vector<std::string> extensions;
  };
  /// The real destination of each output (symbolic links followed), checked.
  std::vector<std::filesystem::path> resolve() const;
  std::vector<Item> items_;
  std::vector<std::filesystem::path> inputs_;
};

}  // namespace qaview
