// The question queue: FIFO order, its bound, cancelling, event waits and the history's bound.
#include <catch2/catch.hpp>

#include <thread>

#include "qaview/core/atomic_file.hpp"
#include "qaview/core/error.hpp"
#include "qaview/serve/question_queue.hpp"
#include "qaview/serve/question_store.hpp"
#include "test_support.hpp"

using namespace qaview;
using serve::CancelOutcome;
using serve::QuestionQueue;
using serve::QuestionStatus;

namespace {

serve::Question question(const std::string& text) {
  serve::Question q;
  q.query = base::Query::ask(text);
  return q;
}

}  // namespace

TEST_CASE("questions are taken in the order they were submitted", "[serve]") {
  QuestionQueue queue;
  const auto a = queue.submit(question("a"));
  const auto b = queue.submit(question("b"));
  REQUIRE(a);
  REQUIRE(b);
  CHECK(*b == *a + 1);
  CHECK(queue.position(*a) == 1);
  CHECK(queue.position(*b) == 2);
  const auto first = queue.take();
  REQUIRE(first);
  CHECK(first->query.question == "a");
  CHECK(first->status == QuestionStatus::Driving);
  CHECK(queue.get(*a)->status == QuestionStatus::Driving);
  CHECK(queue.driving() == a);
  CHECK(queue.position(*a) == 0);
  CHECK(queue.position(*b) == 1);
  queue.finish(*a, QuestionStatus::Answered, "", "answered", std::nullopt, nullptr, nullptr, 0);
  CHECK_FALSE(queue.driving());
  CHECK(queue.get(*a)->finished_at >= queue.get(*a)->started_at);
  CHECK(queue.take()->query.question == "b");
}

TEST_CASE("a full queue refuses more questions until one is taken", "[serve]") {
  serve::QueueOptions o;
  o.max_waiting = 2;
  o.max_kept = 10;
  QuestionQueue queue(o);
  REQUIRE(queue.submit(question("1")));
  REQUIRE(queue.submit(question("2")));
  CHECK_FALSE(queue.submit(question("3")));
  REQUIRE(queue.take());
  CHECK(queue.submit(question("3")));
}

TEST_CASE("cancelling a waiting question removes it, a driving one raises the flag", "[serve]") {
  QuestionQueue queue;
  const auto a = *queue.submit(question("a"));
  const auto b = *queue.submit(question("b"));
  CHECK(queue.cancel(b) == CancelOutcome::Cancelled);
  CHECK(queue.get(b)->status == QuestionStatus::Cancelled);
  CHECK(queue.waiting() == 1);
  REQUIRE(queue.take()->id == a);
  CHECK_FALSE(queue.cancel_flag()->load());
  CHECK(queue.cancel(a) == CancelOutcome::Cancelling);
  CHECK(queue.cancel_flag()->load());
  queue.finish(a, QuestionStatus::Cancelled, "cancelled", "cancelled", std::nullopt, nullptr, nullptr, 0);
  CHECK(queue.cancel(a) == CancelOutcome::AlreadyFinished);
  CHECK(queue.cancel(999) == CancelOutcome::NotFound);
}

TEST_CASE("an event wait returns the new events, or the end of the question", "[serve]") {
  QuestionQueue queue;
  const auto id = *queue.submit(question("a"));
  REQUIRE(queue.take());
  auto batch = queue.events_since(id, 0, std::chrono::milliseconds(10));
  CHECK(batch.events.empty());
  CHECK_FALSE(batch.finished);
  std::thread worker([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    queue.add_event(id, R"({"kind": "started"})", std::nullopt, execution::Pose2D{1, 2, 0});
  });
  batch = queue.events_since(id, 0, std::chrono::seconds(20));
  worker.join();
  REQUIRE(batch.events.size() == 1);
  CHECK(batch.events[0] == R"({"kind": "started"})");
  CHECK(queue.get(id)->pose->x == 1);
  queue.finish(id, QuestionStatus::Failed, "unreachable", "unreachable", std::nullopt, nullptr, nullptr, 0);
  batch = queue.events_since(id, 1, std::chrono::seconds(20));
  CHECK(batch.events.empty());
  CHECK(batch.finished);
  CHECK_FALSE(queue.events_since(12345, 0, std::chrono::milliseconds(1)).found);
}

TEST_CASE("the history keeps the newest questions and never drops a waiting one", "[serve]") {
  serve::QueueOptions o;
  o.max_waiting = 3;
  o.max_kept = 4;
  QuestionQueue queue(o);
  std::vector<std::uint64_t> ids;
  for (int i = 0; i < 6; ++i) {
    serve::Question q = question(std::to_string(i));
    q.status = QuestionStatus::NoMemory;
    ids.push_back(queue.record_final(q));
  }
  CHECK_FALSE(queue.get(ids[0]));
  CHECK_FALSE(queue.get(ids[1]));
  CHECK(queue.get(ids[5]));
  const auto w = *queue.submit(question("waiting"));
  for (int i = 0; i < 6; ++i) {
    serve::Question q = question("more");
    q.status = QuestionStatus::Answered;
    queue.record_final(q);
  }
  CHECK_THROWS_AS(queue.record_final(question("not final")), InvalidArgument);
  CHECK(queue.get(w));
  const auto recent = queue.recent(10);
  CHECK(recent.size() == 4);
  CHECK(recent.front().id > recent.back().id);
}

TEST_CASE("stop wakes the worker and bad bounds are refused", "[serve]") {
  QuestionQueue queue;
  std::thread worker([&] { CHECK_FALSE(queue.take()); });
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  queue.stop();
  worker.join();
  CHECK_FALSE(queue.submit(question("late")));
  serve::QueueOptions o;
  o.max_waiting = 0;
  CHECK(o.validate()->field == "max_waiting");
  o.max_waiting = 5;
  o.max_kept = 5;
  CHECK(o.validate()->field == "max_kept");
  CHECK_THROWS_AS(QuestionQueue(o), InvalidArgument);
}

TEST_CASE("a stored queue comes back after a restart: the driving question failed, the waiting queued", "[serve]") {
  const test::TempDir dir;
  const auto file = dir.path() / "data" / "questions.sqlite";
  std::uint64_t answered = 0, driving = 0, waiting = 0, cancelled = 0;
  {
    serve::QuestionStore store(file);
    QuestionQueue queue({}, &store);
    answered = *queue.submit(question("answered"));
    driving = *queue.submit(question("driving"));
    serve::Question w = question("waiting");
    language::ParseResult parse;  // the API's one parse travels with a stored question
    parse.valid = true;
    parse.verdict = language::Verdict::Valid;
    parse.asker = "Michael Chung";
    parse.descriptors.push_back({"cse101", "empty", 1.0, 2.0});
    w.query.parse = parse;
    waiting = *queue.submit(std::move(w));
    cancelled = *queue.submit(question("cancelled"));
    REQUIRE(queue.take()->id == answered);
    queue.add_event(answered, R"({"kind": "started"})", std::nullopt, execution::Pose2D{1, 2, 3});
    visibility::ViewpointScore v;
    v.viewpoint_id = 4;
    v.score = 0.25;
    auto png = std::make_shared<const std::vector<std::uint8_t>>(std::vector<std::uint8_t>{1, 2, 3});
    queue.finish(answered, QuestionStatus::Answered, "answered", "answered", v, png, nullptr, 7.5);
    REQUIRE(queue.cancel(cancelled) == CancelOutcome::Cancelled);
    REQUIRE(queue.take()->id == driving);
    // The server dies here: nothing else is written.
  }
  serve::QuestionStore store(file);
  QuestionQueue queue({}, &store);
  const auto a = queue.get(answered);
  REQUIRE(a);
  CHECK(a->status == QuestionStatus::Answered);
  CHECK(a->query.question == "answered");
  REQUIRE(a->best);
  CHECK(a->best->viewpoint_id == 4);
  CHECK(a->best->score == 0.25);
  CHECK(a->pose->theta == 3);
  REQUIRE(a->events.size() == 1);
  CHECK(a->events[0] == R"({"kind": "started"})");
  REQUIRE(a->image);
  CHECK(*a->image == std::vector<std::uint8_t>{1, 2, 3});
  CHECK_FALSE(a->figure);
  CHECK(a->image_stamp == 7.5);
  const auto d = queue.get(driving);
  CHECK(d->status == QuestionStatus::Failed);
  CHECK(d->reason.find("server stopped") != std::string::npos);
  CHECK(queue.get(cancelled)->status == QuestionStatus::Cancelled);
  CHECK(queue.get(waiting)->status == QuestionStatus::Queued);
  REQUIRE(queue.get(waiting)->query.parse);  // not parsed again (its asker kept) when it is driven
  CHECK(queue.get(waiting)->query.parse->asker == "Michael Chung");
  CHECK(queue.get(waiting)->query.parse->descriptors.front().location == "cse101");
  CHECK(queue.position(waiting) == 1);
  // New questions get new ids; the waiting one is driven first.
  const auto next = *queue.submit(question("new"));
  CHECK(next == cancelled + 1);
  CHECK(queue.take()->id == waiting);
  // A third start sees the failure written by the second.
  serve::QuestionStore again(file);
  CHECK(again.load(100).size() == 5);
  CHECK(again.load(2).front().id == cancelled);
}

TEST_CASE("a file that is not a question database is refused with its name", "[serve]") {
  const test::TempDir dir;
  const auto file = dir.path() / "questions.sqlite";
  write_text_file(file, "not a database at all, just text that is long enough to be read as a header.....");
  CHECK_THROWS_WITH(serve::QuestionStore(file), Catch::Contains(file.string()));
}

TEST_CASE("a stored verdict comes back with its evidence pictures after a restart", "[serve]") {
  const test::TempDir dir;
  const auto file = dir.path() / "questions.sqlite";
  const auto png = [](std::uint8_t b) {
    return std::make_shared<const std::vector<std::uint8_t>>(std::vector<std::uint8_t>{b, 2, 3});
  };
  std::uint64_t id = 0, plain = 0;
  {
    serve::QuestionStore store(file);
    QuestionQueue queue({}, &store);
    id = *queue.submit(question("Is there food in the kitchen?"));
    plain = *queue.submit(question("Is there anyone in the lab?"));
    REQUIRE(queue.take()->id == id);
    serve::QuestionVerdict v;
    v.verdict = execution::Verdict::No;
    v.p_present = 0.042;
    v.reason = "not detected: P(present) = 0.042 after 3 images (threshold 0.050)";
    v.answer = "No: no food seen in kitchen (P(present) = 0.042 after 3 images)";
    v.target = "food";
    v.decisive = 2;
    for (int i = 0; i < 3; ++i)
      v.evidence.push_back({10 + i,
                            execution::Pose2D{1.0 * i, 2, 0.5},
                            3.0 * i,
                            {},
                            0.25 * i,
                            i == 1 ? nullptr : png(static_cast<std::uint8_t>(i))});
    v.evidence[2].detections.push_back({"stapler", {1, 2, 30, 40}, {}, 0.4});
    queue.finish(id, QuestionStatus::Answered, v.reason, "answered", std::nullopt, png(9), nullptr, 9.0, v);
    REQUIRE(queue.take()->id == plain);
    queue.finish(plain, QuestionStatus::Answered, "answered", "answered", std::nullopt, nullptr, nullptr, 0);
  }
  serve::QuestionStore store(file);
  QuestionQueue queue({}, &store);
  const auto q = queue.get(id);
  REQUIRE(q);
  REQUIRE(q->verdict);
  const auto& v = *q->verdict;
  CHECK(v.verdict == execution::Verdict::No);
  CHECK(v.p_present == 0.042);
  CHECK(v.answer.rfind("No: no food", 0) == 0);
  CHECK(v.target == "food");
  CHECK(v.decisive == 2);
  REQUIRE(v.evidence.size() == 3);
  CHECK(v.evidence[1].viewpoint_id == 11);
  CHECK(v.evidence[2].pose.x == 2.0);
  CHECK(v.evidence[2].time_s == 6.0);
  CHECK(v.evidence[2].field_mass == 0.5);
  REQUIRE(v.evidence[0].image);
  CHECK(*v.evidence[0].image == std::vector<std::uint8_t>{0, 2, 3});
  CHECK_FALSE(v.evidence[1].image);  // not kept: still not there
  REQUIRE(v.evidence[2].image);
  CHECK(*v.evidence[2].image == std::vector<std::uint8_t>{2, 2, 3});
  REQUIRE(v.evidence[2].detections.size() == 1);
  CHECK(v.evidence[2].detections[0].target == "stapler");
  CHECK(v.evidence[2].detections[0].box == execution::PixelBox{1, 2, 30, 40});
  CHECK(v.evidence[2].detections[0].confidence == 0.4);
  CHECK_FALSE(queue.get(plain)->verdict);
}
