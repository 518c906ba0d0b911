#pragma once
/// @file
/// What a program that only runs questions needs of a robot, without knowing the robot: a
/// function that answers a query by driving (the signature of Session::ask), and one that
/// answers a past-tense query from what the robot recorded. The web server takes both; a
/// Session offers the first (Session::ask_function), a MemoryLink both.

#include <atomic>
#include <functional>
#include <optional>
#include <string>

#include "qaview/base/query.hpp"
#include "qaview/execution/executor.hpp"
#include "qaview/execution/robot.hpp"
#include "qaview/visibility/viewpoint_scorer.hpp"

namespace qaview::session {

/// Answers one parsed query by driving the robot: the signature of Session::ask.
using AskFunction = std::function<execution::ExecutorResult(const base::Query&, const execution::EventCallback&,
                                                            const std::atomic<bool>*)>;

/// What a memory recalls for a past-tense question.
struct RecallAnswer {
  /// False: the memory holds nothing that answers it (`message` says why; the question fails).
  bool answered = true;
  std::string message;                                  ///< for people: what was found and when, or why not
  std::optional<execution::CameraImage> image;          ///< the recorded image that answers it, if any
  std::optional<visibility::ViewpointScore> viewpoint;  ///< where that image was taken
};

/// Answers a past-tense query (parsed: query.parse is set) from a memory: the answer, or
/// std::nullopt when the memory holds nothing that answers it (the question then fails with that
/// reason). May be called from several threads at once: it must be thread-safe and must not
/// touch the robot. Errors it throws become a failed question with the error's message.
using PastAnswers = std::function<std::optional<RecallAnswer>(const base::Query&)>;

}  // namespace qaview::session
