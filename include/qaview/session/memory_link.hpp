#pragma once
/// @file
/// A session's link to an image memory (`qaview-serve --memory`): every question the robot
/// drives for is recorded into the memory (the images of the viewpoints it passes, as the
/// paper's robot kept them), and past-tense questions are answered from it at once. It wires the
/// session, a memory::Recorder and a memory::Recaller together, and offers the two hooks of
/// hooks.hpp (e.g. for serve::Server).

#include <filesystem>
#include <memory>

#include "qaview/core/progress.hpp"
#include "qaview/memory/recorder.hpp"
#include "qaview/session/hooks.hpp"
#include "qaview/session/session.hpp"

namespace qaview::session {

/// A memory written by the robot's tasks and read by the server's past-tense answers. Not
/// copyable or movable; `session` must outlive it, and it must outlive the server using it.
class MemoryLink {
public:
  /// Opens (creating when absent) the memory at `path` as its one writer, bound to the session's
  /// scene, and builds the recall scorer over every viewpoint (with `recall_index`, its
  /// visibility index: a recall then costs milliseconds instead of a scoring). Throws the memory's errors (IoError for
  /// a second writer or a folder it cannot write, FormatError, ForeignMapError for another map's memory),
  /// InvalidArgument for invalid options, Cancelled.
  MemoryLink(Session& session, const std::filesystem::path& path, memory::RecorderOptions recorder = {},
             bool recall_index = true, const Progress& progress = {});
  ~MemoryLink();
  MemoryLink(const MemoryLink&) = delete;
  MemoryLink& operator=(const MemoryLink&) = delete;

  /// session.ask with every event's pose observed by the recorder (source `task`). Call it from
  /// one thread at a time (e.g. the server's worker).
  AskFunction ask();
  /// Past-tense answers: each call opens a reader of the memory (readers run beside the writer)
  /// and recalls on the session's scene; calls are serialised. An answer that the memory cannot
  /// give (nothing recorded, no visited viewpoint sees the location) is `answered = false` with
  /// the recall's message.
  PastAnswers past();

  /// What the recorder did so far (records, failures).
  memory::RecorderStats recorder_stats() const;

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace qaview::session
