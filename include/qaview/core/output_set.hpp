#pragma once
/// @file
/// Several output files that are written together or not at all: each is written to a temporary
/// file beside it, and only when every one succeeded are they renamed into place. A failure or a
/// cancel leaves none of them and deletes nothing that was there before (the temporaries have
/// unique names, so a user's `X.partial` is never touched).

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
  /// Throws InvalidArgument naming the path when it was added already.
  void add(const std::filesystem::path& path, Writer write);
  /// The destinations added so far, in order.
  std::vector<std::filesystem::path> paths() const;
  /// True when no output was added.
  bool empty() const noexcept { return items_.empty(); }

  /// Writes every output to its temporary, then renames them all. On any error (thrown by a
  /// writer, or IoError for a rename, with the system's reason) every temporary is removed, the
  /// outputs already renamed are put back as they were (an output that did not exist before is
  /// removed again), and the error propagates.
  void commit();

private:
  struct Item {
    std::filesystem::path path;
    Writer write;
  };
  std::vector<Item> items_;
};

}  // namespace qaview
