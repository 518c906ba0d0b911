// The server under load (functional part; the timing is benchmarks/serve): 200 clients on
// loopback each hold an event stream and poll status while 50 questions are submitted, with a
// restart of the server (same data folder) in the middle. Nothing may be lost: every status
// request answered, every stream ended by its `end` event, every question ending answered or
// with a reason, and every question answered before the restart still answered after it.
#include <catch2/catch.hpp>

#include <map>

#include "example_scene.hpp"
#include "http_client.hpp"
#include "load_clients.hpp"
#include "qaview/serve/server.hpp"
#include "scripted_robot.hpp"
#include "test_support.hpp"

using namespace qaview;
using nlohmann::json;

namespace {

constexpr int kClients = 200;
constexpr int kQuestions = 50;

serve::ServerOptions load_options(const std::filesystem::path& data) {
  serve::ServerOptions o;
  o.port = 0;
  o.http_threads = kClients + 64;    // a thread per stream (pollers wait at the gate between requests)
  o.max_event_streams = kClients;    // a stream per client
  o.api.rate_per_minute = 0;         // every client is 127.0.0.1
  o.max_connections_per_client = 0;  // likewise
  o.queue.max_waiting = kQuestions;
  o.data_dir = data;
  return o;
}

/// The submitted ids, shared with the clients (client k follows question k % count).
struct Submitted {
  std::mutex mutex;
  std::vector<std::uint64_t> ids;
  std::size_t from = 0;  // the clients of a phase follow ids[from ...]
  std::optional<std::uint64_t> of(int k) {
    std::lock_guard lock(mutex);
    if (ids.size() <= from) return std::nullopt;
    return ids[from + static_cast<std::size_t>(k) % (ids.size() - from)];
  }
};

void submit(httplib::Client& c, Submitted& s, int n) {
  for (int i = 0; i < n; ++i) {
    const auto r = c.Post("/api/questions", R"({"text": "Is there anyone in the robotics lab?"})", "application/json");
    REQUIRE(r);
    REQUIRE(r->status == 202);
    std::lock_guard lock(s.mutex);
    s.ids.push_back(json::parse(r->body)["id"].get<std::uint64_t>());
  }
}

std::string status_of(httplib::Client& c, std::uint64_t id) {
  const auto r = c.Get(("/api/questions/" + std::to_string(id)).c_str());
  REQUIRE(r);
  return json::parse(r->body)["status"];
}

void check_nothing_lost(const test::LoadFigures& f, const char* phase) {
  INFO(phase << ": " << f.requests << " status requests, " << f.streams << " streams");
  CHECK(f.requests > kClients);
  CHECK(f.lost == 0);
  CHECK(f.bad == 0);
  CHECK(f.streams == kClients);
  CHECK(f.streams_ended == f.streams);
}

}  // namespace

TEST_CASE("200 clients, 50 questions and a restart: nothing lost, every question ends", "[serve][load]") {
  const test::TempDir dir;
  test::ScriptedRobot robot;
  robot.step = std::chrono::milliseconds(5);
  Submitted submitted;
  std::map<std::uint64_t, std::string> answered_before;  // id -> its image
  test::LoadFigures first;
  {
    serve::Server server(test::example_scene(), std::ref(robot), execution::Pose2D{1, 1, 0},
                         load_options(dir / "data"));
    const int port = server.start();
    test::LoadClients clients(port, kClients, std::chrono::milliseconds(200), [&](int k) { return submitted.of(k); });
    auto c = test::loopback_client(port);
    submit(c, submitted, kQuestions / 2);
    // Restart once some are answered and some still wait.
    for (int i = 0; i < 3000 && server.queue().waiting() > kQuestions / 4; ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    clients.stop_polling();
    for (const auto id : submitted.ids)
      if (status_of(c, id) == "answered")
        answered_before[id] = c.Get(("/api/questions/" + std::to_string(id) + "/image.png").c_str())->body;
    server.stop();  // the streams still open end with the server
    first = clients.stop();
  }
  check_nothing_lost(first, "before the restart");
  REQUIRE_FALSE(answered_before.empty());
  REQUIRE(answered_before.size() < submitted.ids.size());

  serve::Server server(test::example_scene(), std::ref(robot), execution::Pose2D{1, 1, 0}, load_options(dir / "data"));
  const int port = server.start();
  auto c = test::loopback_client(port);
  for (const auto& [id, image] : answered_before) {
    CHECK(status_of(c, id) == "answered");
    CHECK(c.Get(("/api/questions/" + std::to_string(id) + "/image.png").c_str())->body == image);
  }
  {
    std::lock_guard lock(submitted.mutex);
    submitted.from = submitted.ids.size();
  }
  test::LoadClients clients(port, kClients, std::chrono::milliseconds(200), [&](int k) { return submitted.of(k); });
  submit(c, submitted, kQuestions - kQuestions / 2);
  // Every question ends (the ones waiting at the restart were queued again).
  std::map<std::string, int> statuses;
  for (const auto id : submitted.ids) {
    const auto q = test::poll_until_final(c, id, 60);
    ++statuses[q["status"].get<std::string>()];
    if (q["status"] != "answered") CHECK(q["reason"].get<std::string>().find("server stopped") != std::string::npos);
  }
  const auto second = clients.stop();
  check_nothing_lost(second, "after the restart");
  CHECK(submitted.ids.size() == static_cast<std::size_t>(kQuestions));
  CHECK(statuses["answered"] >= kQuestions - 1);  // at most the one driving at the restart failed
  CHECK(statuses["answered"] + statuses["failed"] == kQuestions);
  WARN("load test: " << first.requests + second.requests << " status requests, p50 " << second.quantile(0.5)
                     << " ms, p99 " << second.quantile(0.99)
                     << " ms after the restart (not asserted: benchmarks/serve); " << answered_before.size()
                     << " answered before the restart, " << statuses["answered"] << " answered in all");
}
