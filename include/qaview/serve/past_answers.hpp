#pragma once
/// @file
/// The server's hook for past-tense questions ("Was Mike in his office this morning?"): they are
/// answered at once from what the robot has already seen, not by driving. The server does not
/// know how that record is kept; a memory (e.g. the memory module) plugs in through this hook.

#include <functional>
#include <optional>
#include <string>

#include "qaview/execution/robot.hpp"
#include "qaview/language/question_parser.hpp"
#include "qaview/pipeline/answer.hpp"
#include "qaview/visibility/viewpoint_scorer.hpp"

namespace qaview::serve {

/// What a memory recalls for a past-tense question.
struct RecallAnswer {
  /// False: the memory holds nothing that answers it (`message` says why; the question fails).
  bool answered = true;
  std::string message;                                  ///< for people: what was found and when, or why not
  std::optional<execution::CameraImage> image;          ///< the recorded image that answers it, if any
  std::optional<visibility::ViewpointScore> viewpoint;  ///< where that image was taken
};

/// Answers a past-tense query (its parse given) from a memory: the answer, or std::nullopt when
/// the memory holds nothing that answers it (the question then fails with that reason). Called
/// from the server's HTTP threads, possibly several at once: it must be thread-safe and must not
/// touch the robot. Errors it throws become a failed question with the error's message.
using PastAnswers = std::function<std::optional<RecallAnswer>(const pipeline::Query&, const language::ParseResult&)>;

}  // namespace qaview::serve
