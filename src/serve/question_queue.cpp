#include "qaview/serve/question_queue.hpp"

#include <algorithm>

#include "qaview/core/error.hpp"
#include "qaview/execution/trace.hpp"
#include "qaview/render/image.hpp"
#include "qaview/serve/question_store.hpp"

namespace qaview::serve {

std::string to_string(QuestionStatus status) {
  switch (status) {
    case QuestionStatus::Queued:
      return "queued";
    case QuestionStatus::Driving:
      return "driving";
    case QuestionStatus::Answered:
      return "answered";
    case QuestionStatus::Failed:
      return "failed";
    case QuestionStatus::Cancelled:
      return "cancelled";
    case QuestionStatus::NoMemory:
      return "no_memory";
  }
  return "unknown";
}

bool is_final(QuestionStatus status) noexcept {
  return status != QuestionStatus::Queued && status != QuestionStatus::Driving;
}

Validation QueueOptions::validate() const {
  if (max_waiting < 1) return invalid("max_waiting", "must be >= 1 (got 0)");
  if (max_kept < max_waiting + 1)
    return invalid("max_kept", "must be >= max_waiting + 1 = " + std::to_string(max_waiting + 1) + " (got " +
                                   std::to_string(max_kept) + ")");
  return std::nullopt;
}

QuestionVerdict question_verdict(const execution::ExecutorResult& result, std::size_t max_images) {
  if (max_images < 1) throw InvalidArgument("max_images", "must be >= 1 (got 0)");
  const execution::VerdictReport& v = result.verdict;
  QuestionVerdict out;
  out.verdict = v.verdict;
  out.p_present = v.p_present;
  out.reason = v.reason;
  out.answer = execution::answer_line(result);
  out.target = v.target;
  out.decisive = v.decisive;
  for (std::size_t i = 0; i < v.evidence.size(); ++i) {
    const execution::Evidence& e = v.evidence[i];
    EvidenceImage kept{e.viewpoint_id, e.pose, e.time_s, e.detections, e.field_mass, nullptr};
    for (auto& d : kept.detections) d.mask.clear();  // width x height bytes each: not kept
    if (i + 1 < max_images || static_cast<int>(i) == v.decisive)
      kept.image = std::make_shared<const std::vector<std::uint8_t>>(render::encode_png(execution::evidence_figure(e)));
    out.evidence.push_back(std::move(kept));
  }
  return out;
}

double unix_now() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

QuestionQueue::QuestionQueue(QueueOptions options, QuestionStore* store) : options_(options), store_(store) {
  throw_if_invalid(options_.validate(), "QueueOptions");
  if (store_) restore();
}

void QuestionQueue::restore() {
  std::lock_guard lock(mutex_);
  next_id_ = store_->max_id() + 1;
  for (Question& q : store_->load(options_.max_kept)) {
    q.event_count = q.events.size();
    if (q.status == QuestionStatus::Driving) {
      q.status = QuestionStatus::Failed;
      q.reason = "the server stopped while the robot was driving for it";
      q.outcome = "server_stopped";
      q.finished_at = unix_now();
      persist(q);
    } else if (q.status == QuestionStatus::Queued) {
      waiting_.push_back(q.id);
    }
    questions_.push_back(std::move(q));
  }
}

void QuestionQueue::persist(const Question& q) {
  if (!store_) return;
  try {
    store_->save(q);
  } catch (const std::exception& e) {
    store_error_ = e.what();
  }
}

std::string QuestionQueue::store_error() const {
  std::lock_guard lock(mutex_);
  return store_error_;
}

Question* QuestionQueue::find(std::uint64_t id) {
  // Ids grow with the position: binary search.
  auto it = std::lower_bound(questions_.begin(), questions_.end(), id,
                             [](const Question& q, std::uint64_t v) { return q.id < v; });
  return it != questions_.end() && it->id == id ? &*it : nullptr;
}

const Question* QuestionQueue::find(std::uint64_t id) const {
  return const_cast<QuestionQueue*>(this)->find(id);
}

void QuestionQueue::drop_old() {
  // Drop the oldest final questions beyond max_kept; waiting and driving ones stay.
  while (questions_.size() > options_.max_kept) {
    auto it = std::find_if(questions_.begin(), questions_.end(), [](const Question& q) { return is_final(q.status); });
    if (it == questions_.end()) return;
    questions_.erase(it);
  }
}

std::optional<std::uint64_t> QuestionQueue::submit(Question question) {
  std::lock_guard lock(mutex_);
  if (stopped_ || waiting_.size() >= options_.max_waiting) return std::nullopt;
  question.id = next_id_++;
  question.status = QuestionStatus::Queued;
  question.submitted_at = unix_now();
  waiting_.push_back(question.id);
  questions_.push_back(std::move(question));
  persist(questions_.back());
  drop_old();
  changed_.notify_all();
  return questions_.back().id;
}

std::uint64_t QuestionQueue::record_final(Question question) {
  if (!is_final(question.status))
    throw InvalidArgument("question.status", "must be final to be recorded (got " + to_string(question.status) + ")");
  std::lock_guard lock(mutex_);
  question.id = next_id_++;
  question.submitted_at = question.finished_at = unix_now();
  questions_.push_back(std::move(question));
  persist(questions_.back());
  const auto id = questions_.back().id;
  drop_old();
  changed_.notify_all();
  return id;
}

std::optional<Question> QuestionQueue::take() {
  std::unique_lock lock(mutex_);
  changed_.wait(lock, [&] { return stopped_ || !waiting_.empty(); });
  if (stopped_) return std::nullopt;
  const auto id = waiting_.front();
  waiting_.pop_front();
  Question* q = find(id);
  q->status = QuestionStatus::Driving;
  q->started_at = unix_now();
  persist(*q);
  driving_ = id;
  cancel_driving_ = false;
  changed_.notify_all();
  return *q;
}

void QuestionQueue::add_event(std::uint64_t id, std::string event_json,
                              const std::optional<visibility::ViewpointScore>& best,
                              const std::optional<execution::Pose2D>& pose) {
  std::lock_guard lock(mutex_);
  Question* q = find(id);
  if (!q) return;
  q->events.push_back(std::move(event_json));
  q->event_count = q->events.size();
  if (best) q->best = best;
  if (pose) q->pose = pose;
  events_changed(id);
}

void QuestionQueue::finish(std::uint64_t id, QuestionStatus status, std::string reason, std::string outcome,
                           std::optional<visibility::ViewpointScore> best, PngBytes image, PngBytes figure,
                           double image_stamp, std::optional<QuestionVerdict> verdict) {
  std::lock_guard lock(mutex_);
  if (driving_ == id) driving_.reset();
  Question* q = find(id);
  if (!q) return;
  q->status = status;
  q->reason = std::move(reason);
  q->outcome = std::move(outcome);
  if (best) q->best = std::move(best);
  q->image = std::move(image);
  q->figure = std::move(figure);
  q->image_stamp = image_stamp;
  q->verdict = std::move(verdict);
  q->finished_at = unix_now();
  persist(*q);
  drop_old();
  changed_.notify_all();
  events_changed(id);
}

CancelOutcome QuestionQueue::cancel(std::uint64_t id) {
  std::lock_guard lock(mutex_);
  Question* q = find(id);
  if (!q) return CancelOutcome::NotFound;
  if (is_final(q->status)) return CancelOutcome::AlreadyFinished;
  if (q->status == QuestionStatus::Driving) {
    cancel_driving_ = true;
    return CancelOutcome::Cancelling;
  }
  waiting_.erase(std::remove(waiting_.begin(), waiting_.end(), id), waiting_.end());
  q->status = QuestionStatus::Cancelled;
  q->reason = "cancelled before the robot started";
  q->finished_at = unix_now();
  persist(*q);
  changed_.notify_all();
  events_changed(id);
  return CancelOutcome::Cancelled;
}

std::optional<Question> QuestionQueue::get(std::uint64_t id, bool with_events) const {
  std::lock_guard lock(mutex_);
  const Question* q = find(id);
  if (!q) return std::nullopt;
  if (with_events) return *q;
  Question copy;
  std::vector<std::string> events;
  std::swap(const_cast<Question*>(q)->events, events);  // copy all but the events
  copy = *q;
  std::swap(const_cast<Question*>(q)->events, events);
  return copy;
}

std::size_t QuestionQueue::position(std::uint64_t id) const {
  std::lock_guard lock(mutex_);
  const auto it = std::find(waiting_.begin(), waiting_.end(), id);
  return it == waiting_.end() ? 0 : static_cast<std::size_t>(it - waiting_.begin()) + 1;
}

std::vector<Question> QuestionQueue::recent(std::size_t limit) const {
  std::lock_guard lock(mutex_);
  std::vector<Question> out;
  for (auto it = questions_.rbegin(); it != questions_.rend() && out.size() < limit; ++it) {
    Question copy = *it;
    copy.events.clear();
    out.push_back(std::move(copy));
  }
  return out;
}

std::optional<std::uint64_t> QuestionQueue::driving() const {
  std::lock_guard lock(mutex_);
  return driving_;
}

std::size_t QuestionQueue::waiting() const {
  std::lock_guard lock(mutex_);
  return waiting_.size();
}

QuestionQueue::EventBatch QuestionQueue::events_since(std::uint64_t id, std::size_t from,
                                                      std::chrono::milliseconds timeout) const {
  std::unique_lock lock(mutex_);
  EventBatch batch;
  auto ready = [&] {
    const Question* q = find(id);
    return stopped_ || !q || is_final(q->status) || q->events.size() > from;
  };
  event_cvs_[id % event_cvs_.size()].wait_for(lock, timeout, ready);
  const Question* q = find(id);
  if (!q) {
    batch.found = false;
    batch.finished = true;
    return batch;
  }
  if (from < q->events.size())
    batch.events.assign(q->events.begin() + static_cast<std::ptrdiff_t>(from), q->events.end());
  batch.finished = is_final(q->status) || stopped_;
  return batch;
}

void QuestionQueue::stop() {
  std::lock_guard lock(mutex_);
  stopped_ = true;
  cancel_driving_ = true;
  changed_.notify_all();
  for (auto& cv : event_cvs_) cv.notify_all();
}

bool QuestionQueue::stopped() const {
  std::lock_guard lock(mutex_);
  return stopped_;
}

}  // namespace qaview::serve
