#pragma once
/// @file
/// The questions of a server kept in SQLite (`questions.sqlite` in the server's data folder), so
/// that a restart keeps the history: every question with its status, reason, descriptors, v*,
/// events and answer images. QuestionQueue writes a question each time it changes and reads them
/// all back when it is made. Tables: docs/design/serve.md.

#include <cstddef>
#include <filesystem>
#include <memory>
#include <mutex>
#include <vector>

#include "qaview/serve/question_queue.hpp"

namespace qaview::serve {

/// A SQLite file of questions. Thread-safe (one connection, one lock).
class QuestionStore {
public:
  /// Opens `file`, creating it (and its folder) when missing. Throws IoError naming the file when
  /// it cannot be opened or is not a question database of this version.
  explicit QuestionStore(const std::filesystem::path& file);
  ~QuestionStore();
  QuestionStore(const QuestionStore&) = delete;
  QuestionStore& operator=(const QuestionStore&) = delete;

  /// The newest `limit` questions, oldest first, with their events and images. Throws
  /// FormatError naming the file and the question for a row it cannot read.
  std::vector<Question> load(std::size_t limit) const;
  /// Writes a question (replacing the row of its id) with its events and images. Throws IoError.
  void save(const Question& question);
  /// The largest id ever saved, 0 for none.
  std::uint64_t max_id() const;

  const std::filesystem::path& file() const noexcept;

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace qaview::serve
