#pragma once
/// @file
/// The questions a server holds: a bounded FIFO of those waiting for the robot, the one it is
/// driving for, and the recent finished ones with their events and answer images. Thread-safe:
/// the HTTP threads submit, read, wait for events and cancel; the one worker thread takes the
/// next question and records what the robot did. Nothing here touches the robot.

#include <array>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "qaview/base/query.hpp"
#include "qaview/core/validation.hpp"
#include "qaview/execution/executor.hpp"
#include "qaview/execution/robot.hpp"
#include "qaview/execution/verdict.hpp"
#include "qaview/visibility/viewpoint_scorer.hpp"

namespace qaview::serve {

class QuestionStore;

/// Where a question is in its life.
enum class QuestionStatus {
  Queued,     ///< waiting for the robot
  Driving,    ///< the robot is working on it
  Answered,   ///< the image was taken (or a memory answered a past-tense question)
  Failed,     ///< the robot could not answer it; `reason` says why
  Cancelled,  ///< cancelled before or while the robot drove
  NoMemory,   ///< a past-tense question and no memory to answer it from
};

/// `queued`, `driving`, `answered`, `failed`, `cancelled`, `no_memory`.
std::string to_string(QuestionStatus status);
/// True for the statuses a question never leaves (answered, failed, cancelled, no_memory).
bool is_final(QuestionStatus status) noexcept;

/// A PNG file's bytes, shared between snapshots without copying.
using PngBytes = std::shared_ptr<const std::vector<std::uint8_t>>;

/// One image the robot took while looking until sure (execution::Evidence), as a server keeps it:
/// what it showed, and the picture with its detections' boxes drawn.
struct EvidenceImage {
  int viewpoint_id = -1;   ///< the viewpoint it was taken from (-1: a re-framing turn off the viewpoints)
  execution::Pose2D pose;  ///< the robot's pose then, map frame
  double time_s = 0;       ///< robot clock seconds since the start of the run
  /// The detections of the target in the location (without their masks).
  std::vector<execution::Detection> detections;
  double field_mass = 0;  ///< the fraction of the location's field mass the image saw, [0, 1]
  PngBytes image;         ///< execution::evidence_figure() as PNG; null when not kept (see question_verdict)
};

/// What the robot concluded about a question (execution::VerdictReport), as a server keeps it.
struct QuestionVerdict {
  execution::Verdict verdict = execution::Verdict::NotChecked;
  double p_present = 0;                 ///< P(present | the images) at the end
  std::string reason;                   ///< the verdict's reason (why yes, no, cannot tell, or why not checked)
  std::string answer;                   ///< the one-line answer (execution::answer_line)
  std::string target;                   ///< the target looked for
  std::vector<EvidenceImage> evidence;  ///< every image taken while looking, in order
  int decisive = -1;                    ///< index into `evidence` of the image that decides (-1: none)
};

/// The verdict of a run as a server keeps it: the report's members, answer_line() and every
/// evidence image drawn by evidence_figure() and encoded as PNG — the first `max_images` − 1 and
/// the decisive one; the others keep what they showed without their picture (a caller's robot
/// may look more often than the default budget of 12 images). `max_images` >= 1.
QuestionVerdict question_verdict(const execution::ExecutorResult& result, std::size_t max_images = 16);

/// One question and what became of it.
struct Question {
  std::uint64_t id = 0;  ///< 1, 2, … in submission order
  base::Query query;
  QuestionStatus status = QuestionStatus::Queued;
  std::string reason;   ///< why it failed / was cancelled; the executor's message when answered
  std::string outcome;  ///< execution::to_string of the run's status once it ran (`answered`, `unreachable`, …)
  std::vector<language::ScoredDescriptor> descriptors;  ///< P(z | q) of the parse (or the given descriptor)
  std::optional<visibility::ViewpointScore> best;       ///< the latest v* (the answer's viewpoint once answered)
  std::optional<execution::Pose2D> pose;                ///< the robot's pose at the latest event of this question
  std::vector<std::string> events;                      ///< every event as one JSON object, in order
  std::size_t event_count = 0;                          ///< events.size(), also in copies without the events
  PngBytes image;                                       ///< the answer image (answered only)
  PngBytes figure;                                      ///< the run's Fig. 4 (once it ran)
  double image_stamp = 0;                               ///< the image's robot clock seconds
  bool from_memory = false;                             ///< answered from the memory (past tense)
  /// The session of the client that submitted it (Api: the `qaview_session` cookie); only that
  /// client and the operator see or cancel it. Empty: the operator alone (questions stored
  /// before sessions existed).
  std::string owner;
  /// The verdict once the run ended (the robot has a detector: yes, no, cannot tell; or why it
  /// was not checked); std::nullopt before, and for questions answered without a run.
  std::optional<QuestionVerdict> verdict;
  double submitted_at = 0;  ///< when it was submitted, Unix time seconds
  double started_at = -1;   ///< when the robot took it, Unix seconds, -1 = not yet
  double finished_at = -1;  ///< when it ended, Unix seconds, -1 = not yet
};

/// Bounds of a queue.
struct QueueOptions {
  std::size_t max_waiting = 16;  ///< questions queued (not yet driving) at most; more are refused, >= 1
  /// Questions kept in memory (the oldest finished ones are dropped; a store keeps them all, and
  /// the newest this many come back after a restart), >= max_waiting + 1.
  std::size_t max_kept = 200;
  /// std::nullopt when valid, else the field at fault.
  Validation validate() const;
};

/// What cancel() did.
enum class CancelOutcome {
  NotFound,         ///< no such question
  Cancelled,        ///< it was queued and is now cancelled
  Cancelling,       ///< it is driving: the robot's run was told to stop
  AlreadyFinished,  ///< it had ended already
};

/// The questions of one server. See the file comment.
class QuestionQueue {
public:
  /// A queue in memory, or kept in `store` (which must outlive the queue): every change of a
  /// question is written there, and the questions it holds come back — a question that was
  /// driving when the last server stopped as failed (reason: the server stopped while the robot
  /// was driving for it), the waiting ones queued again in their order. Throws InvalidArgument
  /// for invalid options, the store's errors.
  explicit QuestionQueue(QueueOptions options = {}, QuestionStore* store = nullptr);

  /// Adds a question waiting for the robot; its id, or std::nullopt when max_waiting are waiting.
  /// `question.id`, `status` and `submitted_s` are set here.
  std::optional<std::uint64_t> submit(Question question);
  /// Adds a question that is already final (answered from memory, no memory); its id. Throws
  /// InvalidArgument when its status is not final.
  std::uint64_t record_final(Question question);

  /// Blocks until a question is waiting (it becomes Driving and is returned) or stop() was
  /// called (std::nullopt). For the worker thread.
  std::optional<Question> take();
  /// The cancel flag of the question being driven (valid until finish() is called for it).
  const std::atomic<bool>* cancel_flag() const noexcept { return &cancel_driving_; }

  /// Appends an event (a JSON object) to a question, and updates its v* and pose when given.
  void add_event(std::uint64_t id, std::string event_json, const std::optional<visibility::ViewpointScore>& best,
                 const std::optional<execution::Pose2D>& pose);
  /// Ends the driving question with its final status, reason, the run's outcome and images, and
  /// the run's verdict (question_verdict) when it has one.
  void finish(std::uint64_t id, QuestionStatus status, std::string reason, std::string outcome,
              std::optional<visibility::ViewpointScore> best, PngBytes image, PngBytes figure, double image_stamp,
              std::optional<QuestionVerdict> verdict = std::nullopt);

  /// Cancels a question (see CancelOutcome).
  CancelOutcome cancel(std::uint64_t id);

  /// A copy of a question, std::nullopt when unknown (or dropped); without its events (only
  /// their count) unless `with_events`.
  std::optional<Question> get(std::uint64_t id, bool with_events = true) const;
  /// 1-based place among the waiting questions (1 = next), 0 when not waiting.
  std::size_t position(std::uint64_t id) const;
  /// Copies of the most recent questions, newest first, at most `limit` (without their events).
  std::vector<Question> recent(std::size_t limit) const;
  /// The question being driven, if any.
  std::optional<std::uint64_t> driving() const;
  std::size_t waiting() const;

  /// Events of a question from index `from` on, waiting up to `timeout` for one when there is
  /// none yet. `finished` tells whether the question is final (no more events will come);
  /// `found` is false for an unknown question.
  struct EventBatch {
    std::vector<std::string> events;
    bool finished = false;
    bool found = true;
  };
  EventBatch events_since(std::uint64_t id, std::size_t from, std::chrono::milliseconds timeout) const;

  /// Wakes every waiter; take() returns std::nullopt from now on.
  void stop();
  bool stopped() const;
  /// The last error of the store (empty: none). A failed write leaves the question in memory.
  std::string store_error() const;

  const QueueOptions& options() const noexcept { return options_; }

private:
  Question* find(std::uint64_t id);
  const Question* find(std::uint64_t id) const;
  void drop_old();                  // under the lock
  void persist(const Question& q);  // under the lock
  void restore();                   // from the store, in the constructor

  QueueOptions options_;
  QuestionStore* store_ = nullptr;
  std::string store_error_;
  mutable std::mutex mutex_;
  mutable std::condition_variable changed_;  // the worker waits for questions on it
  // Event streams wait on the one of their question's id % size: an event wakes its own streams.
  mutable std::array<std::condition_variable, 64> event_cvs_;
  void events_changed(std::uint64_t id) const { event_cvs_[id % event_cvs_.size()].notify_all(); }
  std::deque<Question> questions_;  // oldest first
  std::deque<std::uint64_t> waiting_;
  std::optional<std::uint64_t> driving_;
  std::atomic<bool> cancel_driving_{false};
  std::uint64_t next_id_ = 1;
  bool stopped_ = false;
};

/// Unix time, seconds.
double unix_now();

}  // namespace qaview::serve
