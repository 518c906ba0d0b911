// The server over loopback: a scripted robot for every route, every error code, cancelling and
// a small load test; then the simulated robot on the example building answering over HTTP.
#include <catch2/catch.hpp>

#include <algorithm>
#include <atomic>
#include <mutex>
#include <thread>

#include "example_scene.hpp"
#include "http_client.hpp"
#include "qaview/core/atomic_file.hpp"
#include "qaview/core/stopwatch.hpp"
#include "qaview/serve/server.hpp"
#include "qaview/session/session.hpp"
#include "scripted_robot.hpp"

using namespace qaview;
using nlohmann::json;

namespace {

serve::ServerOptions loopback_options() {
  serve::ServerOptions o;
  o.port = 0;
  o.api.rate_per_minute = 0;  // the tests submit quickly from one address
  o.web_dir = std::filesystem::path(QAVIEW_SOURCE_DIR) / "web";
  return o;
}

std::uint64_t submit(httplib::Client& c, const std::string& text) {
  const auto r = c.Post("/api/questions", json{{"text", text}}.dump(), "application/json");
  REQUIRE(r);
  REQUIRE(r->status == 202);
  return json::parse(r->body)["id"].get<std::uint64_t>();
}

bool is_png(const std::string& bytes) {
  return bytes.size() > 8 && bytes.substr(1, 3) == "PNG";
}

}  // namespace

TEST_CASE("every route over loopback with a scripted robot", "[serve][http]") {
  test::ScriptedRobot robot;
  serve::Server server(test::example_scene(), std::ref(robot), execution::Pose2D{1, 1, 0}, loopback_options());
  const int port = server.start();
  REQUIRE(port > 0);
  auto c = test::loopback_client(port);

  const auto id = submit(c, "Is there anyone in the robotics lab?");
  const auto q = test::poll_until_final(c, id, 30);
  CHECK(q["status"] == "answered");
  CHECK(q["best"]["viewpoint_id"] == 7);
  CHECK(q["score"] == 0.5);
  CHECK(q["pose"]["x"] == 4.5);
  CHECK(q["events"] == 8);
  const auto image = c.Get(q["image_url"].get<std::string>().c_str());
  REQUIRE(image);
  CHECK(image->status == 200);
  CHECK(image->get_header_value("Content-Type") == "image/png");
  CHECK(is_png(image->body));

  // The event stream replays every event of an ended question, then its end.
  const auto stream = test::read_events(c, id);
  CHECK(stream.ended);
  REQUIRE(stream.events.size() == 8);
  CHECK(stream.events.front()["kind"] == "started");
  CHECK(stream.events[5]["kind"] == "arrived");
  CHECK(stream.events.back()["kind"] == "finished");
  // A browser reconnecting with the last event id it saw gets the rest only.
  c.set_default_headers(test::session_headers({{"Last-Event-ID", "5"}}));
  const auto rest = test::read_events(c, id);
  c.set_default_headers(test::session_headers());
  CHECK(rest.ended);
  REQUIRE(rest.events.size() == 2);
  CHECK(rest.events[0]["kind"] == "image_captured");

  // A stream opened while the robot drives receives the events as they happen.
  robot.step = std::chrono::milliseconds(100);
  const auto live = submit(c, "Is there anyone in the kitchen?");
  auto c2 = test::loopback_client(port);
  const auto live_stream = test::read_events(c2, live);
  CHECK(live_stream.ended);
  CHECK(live_stream.events.size() == 8);
  robot.step = std::chrono::milliseconds(10);

  const auto list = c.Get("/api/questions");
  REQUIRE(list);
  CHECK(json::parse(list->body)["questions"].size() == 2);
  const auto r = c.Get("/api/robot");
  REQUIRE(r);
  CHECK(json::parse(r->body)["status"] == "idle");
  const auto map = c.Get("/api/map.png");
  REQUIRE(map);
  CHECK(is_png(map->body));
  const auto page = c.Get("/");
  REQUIRE(page);
  CHECK(page->status == 200);
  CHECK(page->body.find("EventSource") == std::string::npos);  // the script is a file of its own
  CHECK(page->body.find("app.js") != std::string::npos);
  const auto script = c.Get("/app.js");
  REQUIRE(script);
  CHECK(script->body.find("EventSource") != std::string::npos);
}

TEST_CASE("cancelling over HTTP stops the robot's run, errors are 4xx", "[serve][http]") {
  test::ScriptedRobot robot;
  auto o = loopback_options();
  o.queue.max_waiting = 1;
  o.api.max_body_bytes = 1024;
  serve::Server server(test::example_scene(), std::ref(robot), execution::Pose2D{1, 1, 0}, o);
  auto c = test::loopback_client(server.start());

  const auto held = submit(c, "Is there anyone in the robotics lab? hold");
  for (int i = 0; i < 300 && server.queue().driving() != held; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  REQUIRE(server.queue().driving() == held);
  const auto waiting = submit(c, "Is there anyone in the kitchen?");
  const auto full = c.Post("/api/questions", R"({"text": "Is there anyone in the kitchen?"})", "application/json");
  REQUIRE(full);
  CHECK(full->status == 503);
  CHECK(full->get_header_value("Retry-After") == "30");
  auto d = c.Delete(("/api/questions/" + std::to_string(held)).c_str());
  REQUIRE(d);
  CHECK(d->status == 202);
  auto q = test::poll_until_final(c, held, 30);
  CHECK(q["status"] == "cancelled");
  CHECK(test::poll_until_final(c, waiting, 30)["status"] == "answered");

  // clang-format off
  const std::vector<std::pair<std::string, int>> bad = {
      {"{not json", 400}, {R"({"text": 3})", 400}, {"{\"text\": \"\xc3\x28\"}", 400},
      {R"({"text": "Please make me a coffee."})", 422}, {std::string(2048, ' '), 413},
      {json{{"text", std::string(600, 'a')}}.dump(), 413}, {R"({"text": "Is there anyone in my office?"})", 422}};
  // clang-format on
  for (const auto& [body, code] : bad) {
    const auto r = c.Post("/api/questions", body, "application/json");
    REQUIRE(r);
    CHECK(r->status == code);
    CHECK(r->get_header_value("Content-Type").find("json") != std::string::npos);
  }
  for (const std::string path : {"/api/questions/12345", "/api/questions/12345/events", "/api/questions/1/x.png",
                                 "/api/nothing", "/no-such-file.html"}) {
    const auto r = c.Get(path.c_str());
    REQUIRE(r);
    CHECK(r->status == 404);
  }
  const auto traversal = c.Get("/../CMakeLists.txt");
  REQUIRE(traversal);
  CHECK(traversal->status >= 400);
  CHECK(traversal->body.find("project(") == std::string::npos);
  const auto put = c.Put("/api/robot", "", "text/plain");
  REQUIRE(put);
  CHECK(put->status == 405);
}

TEST_CASE("a restarted server on the same data folder keeps every question and image", "[serve][http]") {
  const test::TempDir dir;
  test::ScriptedRobot robot;
  auto o = loopback_options();
  o.data_dir = dir.path() / "data";
  std::uint64_t answered = 0, cancelled = 0;
  std::string image;
  {
    serve::Server server(test::example_scene(), std::ref(robot), execution::Pose2D{1, 1, 0}, o);
    auto c = test::loopback_client(server.start());
    answered = submit(c, "Is there anyone in the robotics lab?");
    REQUIRE(test::poll_until_final(c, answered, 30)["status"] == "answered");
    image = c.Get(("/api/questions/" + std::to_string(answered) + "/image.png").c_str())->body;
    const auto held = submit(c, "Is there anyone in the kitchen? hold");
    cancelled = submit(c, "Is there anyone in the robotics lab?");
    for (int i = 0; i < 300 && server.queue().driving() != held; ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    REQUIRE(server.queue().driving() == held);
    const auto d = c.Delete(("/api/questions/" + std::to_string(cancelled)).c_str());
    REQUIRE(d);
    CHECK(d->status == 200);
    const auto again = c.Delete(("/api/questions/" + std::to_string(cancelled)).c_str());
    REQUIRE(again);
    CHECK(again->status == 409);
    // The server stops while the robot drives for `held`.
  }
  serve::Server server(test::example_scene(), std::ref(robot), execution::Pose2D{1, 1, 0}, o);
  auto c = test::loopback_client(server.start());
  const auto list = json::parse(c.Get("/api/questions")->body)["questions"];
  REQUIRE(list.size() == 3);
  CHECK(list[0]["status"] == "cancelled");
  CHECK(list[1]["status"] == "failed");
  CHECK(list[1]["reason"].get<std::string>().find("server stopped") != std::string::npos);
  CHECK(list[2]["status"] == "answered");
  CHECK(list[2]["id"] == answered);
  const auto kept = c.Get(list[2]["image_url"].get<std::string>().c_str());
  REQUIRE(kept);
  CHECK(kept->body == image);
  CHECK(test::read_events(c, answered).events.size() == 8);
  CHECK(submit(c, "Is there anyone in the kitchen?") == cancelled + 1);
}

TEST_CASE("a verdict with its evidence strip over loopback, kept by a restarted server", "[serve][http]") {
  const test::TempDir dir;
  test::ScriptedRobot robot;
  robot.look = true;
  robot.image_width = 96;
  robot.image_height = 72;
  auto o = loopback_options();
  o.data_dir = dir.path() / "data";
  std::uint64_t id = 0;
  std::vector<std::string> pictures;
  {
    serve::Server server(test::example_scene(), std::ref(robot), execution::Pose2D{1, 1, 0}, o);
    auto c = test::loopback_client(server.start());
    id = submit(c, "Is there anyone in the robotics lab?");
    const auto q = test::poll_until_final(c, id, 30);
    INFO(q.dump());
    CHECK(q["status"] == "answered");
    CHECK(q["verdict"] == "yes");
    CHECK(q["p_present"] == 1.0);
    CHECK(q["answer"] == "Yes: person seen in robotics_lab (image 2 of 2)");
    CHECK(q["verdict_reason"].get<std::string>().find("detected") != std::string::npos);
    CHECK(q["decisive"] == 1);
    REQUIRE(q["evidence"].size() == 2);
    for (const auto& e : q["evidence"]) {
      const auto r = c.Get(e["image_url"].get<std::string>().c_str());
      REQUIRE(r);
      CHECK(r->status == 200);
      CHECK(r->get_header_value("Content-Type") == "image/png");
      CHECK(is_png(r->body));
      pictures.push_back(r->body);
    }
    CHECK(pictures[0] != pictures[1]);
    const auto past = c.Get(("/api/questions/" + std::to_string(id) + "/evidence/2.png").c_str());
    REQUIRE(past);
    CHECK(past->status == 404);
    CHECK(past->get_header_value("Content-Type").find("json") != std::string::npos);
  }
  serve::Server server(test::example_scene(), std::ref(robot), execution::Pose2D{1, 1, 0}, o);
  auto c = test::loopback_client(server.start());
  const auto q = json::parse(c.Get(("/api/questions/" + std::to_string(id)).c_str())->body);
  CHECK(q["verdict"] == "yes");
  CHECK(q["evidence"][1]["detections"][0]["target"] == "person");
  REQUIRE(q["evidence"].size() == 2);
  for (std::size_t i = 0; i < 2; ++i) {
    const auto r = c.Get(q["evidence"][i]["image_url"].get<std::string>().c_str());
    REQUIRE(r);
    CHECK(r->body == pictures[i]);
  }
}

TEST_CASE("the token and the rate limit over HTTP", "[serve][http]") {
  test::ScriptedRobot robot;
  auto o = loopback_options();
  o.api.token = "t0ken";
  o.api.rate_per_minute = 2;
  o.api.rate_burst = 2;
  serve::Server server(test::example_scene(), std::ref(robot), execution::Pose2D{1, 1, 0}, o);
  auto c = test::loopback_client(server.start());
  const std::string q = R"({"text": "Is there anyone in the robotics lab?"})";
  const auto none = c.Post("/api/questions", q, "application/json");
  REQUIRE(none);
  CHECK(none->status == 401);
  c.set_bearer_token_auth("t0ken");
  const auto ok = c.Post("/api/questions", q, "application/json");
  REQUIRE(ok);
  CHECK(ok->status == 202);
  const auto limited = c.Post("/api/questions", q, "application/json");  // the 401 took one of the two
  REQUIRE(limited);
  CHECK(limited->status == 429);
  CHECK(std::stoi(limited->get_header_value("Retry-After")) >= 1);
  CHECK(c.Get("/api/robot")->status == 200);  // reading is never limited
  const auto long_question = c.Post("/api/questions", json{{"text", std::string(600, 'a')}}.dump(), "application/json");
  REQUIRE(long_question);
  CHECK(long_question->status == 429);  // the limit comes before reading the body
}

TEST_CASE("under load every response is well-formed and a full queue says 503", "[serve][http][load]") {
  test::ScriptedRobot robot;
  robot.step = std::chrono::milliseconds(5);
  auto o = loopback_options();
  o.http_threads = 24;
  o.queue.max_waiting = 4;
  serve::Server server(test::example_scene(), std::ref(robot), execution::Pose2D{1, 1, 0}, o);
  const int port = server.start();
  // The question the clients read exists before they start (a GET of a question not yet
  // submitted is a 404, which would be a race of the test, not of the server).
  std::vector<std::uint64_t> accepted;
  {
    auto c = test::loopback_client(port);
    accepted.push_back(submit(c, "Is there anyone in the robotics lab?"));
  }
  const std::string read_path = "/api/questions/" + std::to_string(accepted.front());
  constexpr int kClients = 16, kRequests = 40;
  std::mutex mutex;
  std::vector<double> status_ms;
  std::vector<std::string> unexpected_what;
  std::atomic<int> refused{0}, malformed{0}, unexpected{0}, lost{0};
  const auto note_unexpected = [&](const std::string& what, int status) {
    ++unexpected;
    std::lock_guard lock(mutex);
    unexpected_what.push_back(what + " -> " + std::to_string(status));
  };
  std::vector<std::thread> clients;
  for (int k = 0; k < kClients; ++k)
    clients.emplace_back([&, k] {
      auto c = test::loopback_client(port, 20);
      for (int i = 0; i < kRequests; ++i) {
        if ((i + k) % 4 == 0) {
          const auto r =
              c.Post("/api/questions", R"({"text": "Is there anyone in the robotics lab?"})", "application/json");
          if (!r) {
            ++lost;
            continue;
          }
          const auto b = json::parse(r->body, nullptr, false);
          if (b.is_discarded()) ++malformed;
          if (r->status == 202) {
            std::lock_guard lock(mutex);
            accepted.push_back(b["id"].get<std::uint64_t>());
          } else if (r->status == 503) {
            ++refused;
            if (r->get_header_value("Retry-After").empty()) ++malformed;
          } else {
            note_unexpected("POST /api/questions", r->status);
          }
        } else {
          const std::string path = i % 3 == 0 ? "/api/robot" : i % 3 == 1 ? "/api/questions" : read_path;
          Stopwatch watch;
          const auto r = c.Get(path.c_str());
          const double ms = 1000 * watch.seconds();
          if (!r) {
            ++lost;
            continue;
          }
          if (r->status != 200) note_unexpected("GET " + path, r->status);
          if (json::parse(r->body, nullptr, false).is_discarded()) ++malformed;
          std::lock_guard lock(mutex);
          status_ms.push_back(ms);
        }
      }
    });
  for (auto& t : clients) t.join();
  CHECK(lost == 0);
  CHECK(malformed == 0);
  for (const auto& what : unexpected_what) UNSCOPED_INFO(what);
  CHECK(unexpected == 0);
  CHECK(refused > 0);  // 160 submissions to a queue of 4 served by a robot taking ~50 ms each
  REQUIRE_FALSE(accepted.empty());
  // Every accepted question ends answered.
  auto c = test::loopback_client(port);
  for (const auto id : accepted) CHECK(test::poll_until_final(c, id, 120)["status"] == "answered");
  CHECK(robot.runs == static_cast<int>(accepted.size()));
  std::sort(status_ms.begin(), status_ms.end());
  const double p99 = status_ms[static_cast<std::size_t>(0.99 * (status_ms.size() - 1))];
  WARN("load: " << kClients << " clients x " << kRequests << " requests, " << accepted.size() << " accepted, "
                << refused << " refused (503); GET p50 " << status_ms[status_ms.size() / 2] << " ms, p99 " << p99
                << " ms (not asserted: a loaded CI machine)");
}

TEST_CASE("an asker's question keeps its asker from the API to the robot's loop", "[serve][http][sim]") {
  session::SimulatedSources in;
  in.scene.world = test::example_world_dir() / "world.yaml";
  session::SessionOptions so;
  so.executor.max_time_s = 2;  // the wiring is checked, not the drive: the first goal and a few frames
  auto session = session::Session::simulated(in, so);
  serve::Server server(session.scene(), session.ask_function(), session.robot().navigator.pose(), loopback_options());
  auto c = test::loopback_client(server.start());
  const auto r = c.Post("/api/questions", json{{"text", "Is my office empty?"}, {"asker", "Michael Chung"}}.dump(),
                        "application/json");
  REQUIRE(r);
  INFO(r->body);
  REQUIRE(r->status == 202);
  const auto q = test::poll_until_final(c, json::parse(r->body)["id"].get<std::uint64_t>(), 120);
  INFO(q.dump());
  // The loop drove for (cse101, empty) until its time budget: it did not parse the text again
  // without the asker ("unresolved-pronoun").
  CHECK(q["outcome"] == "time_budget");
  CHECK(q["reason"].get<std::string>().find("unresolved-pronoun") == std::string::npos);
  REQUIRE(q["descriptors"].size() >= 1);
  CHECK(q["descriptors"][0]["location"] == "cse101");
  CHECK(q["best"].is_object());
}

TEST_CASE("the simulated robot drives for a question over HTTP", "[serve][http][sim]") {
  session::SimulatedSources in;
  in.scene.world = test::example_world_dir() / "world.yaml";
  // A whole run takes tens of seconds on the example building: a short time budget ends it after
  // the first goal and a few frames, which is what the wiring needs (answers: the scripted robot).
  session::SessionOptions so;
  so.executor.max_time_s = 2;
  auto session = session::Session::simulated(in, so);
  const auto start = session.robot().navigator.pose();
  serve::Server server(session.scene(), session.ask_function(), start, loopback_options());
  auto c = test::loopback_client(server.start());
  CHECK(json::parse(c.Get("/api/robot")->body)["pose"]["x"] == start.x);
  const auto id = submit(c, "Is there anyone in the robotics lab?");
  const auto q = test::poll_until_final(c, id, 120);
  CHECK(q["status"] == "failed");
  CHECK(q["outcome"] == "time_budget");
  CHECK_FALSE(q["reason"].get<std::string>().empty());
  CHECK(q["best"].is_object());
  REQUIRE(q["figure_url"].is_string());
  const auto figure = c.Get(q["figure_url"].get<std::string>().c_str());
  REQUIRE(figure);
  CHECK(is_png(figure->body));
  const auto stream = test::read_events(c, id);
  CHECK(stream.ended);
  REQUIRE(stream.events.size() == q["events"].get<std::size_t>());
  const auto has = [&](const std::string& kind) {
    return std::any_of(stream.events.begin(), stream.events.end(), [&](const json& e) { return e["kind"] == kind; });
  };
  CHECK(has("started"));
  CHECK(has("goal_sent"));
  CHECK(has("finished"));
  // The robot moved, and the server reports where it is now.
  const auto robot = json::parse(c.Get("/api/robot")->body);
  CHECK(robot["status"] == "idle");
  CHECK(robot["pose"]["x"] == q["pose"]["x"]);
  CHECK((robot["pose"]["x"] != start.x || robot["pose"]["y"] != start.y || robot["pose"]["theta"] != start.theta));
  const auto map = c.Get("/api/map.png");
  REQUIRE(map);
  CHECK(is_png(map->body));
  write_text_file(std::filesystem::path(QAVIEW_BINARY_DIR) / "serve-map.png", map->body);
}

TEST_CASE("privacy: a client sees and cancels only its own questions and the operator sees all", "[serve][http]") {
  const test::TempDir dir;
  test::ScriptedRobot robot;
  robot.step = std::chrono::milliseconds(200);  // still driving while the others look
  auto o = loopback_options();
  o.data_dir = dir / "data";
  o.api.token = "op3rator";
  const auto& kb = test::example_scene().world->knowledge;
  const auto person = std::find_if(kb.people().begin(), kb.people().end(), [](const auto& p) { return p.office; });
  REQUIRE(person != kb.people().end());
  std::optional<serve::Server> server;
  server.emplace(test::example_scene(), std::ref(robot), execution::Pose2D{1, 1, 0}, o);
  int port = server->start();
  // A asks (with the token, which this server needs to submit) and gets a session cookie.
  httplib::Client a("127.0.0.1", port);
  a.set_read_timeout(30, 0);
  const auto posted =
      a.Post("/api/questions", {{"Authorization", "Bearer op3rator"}},
             json{{"text", "Is there anyone in my office?"}, {"asker", person->name}}.dump(), "application/json");
  REQUIRE(posted);
  REQUIRE(posted->status == 202);
  const std::string set_cookie = posted->get_header_value("Set-Cookie");
  INFO("Set-Cookie: " << set_cookie);
  REQUIRE(set_cookie.rfind("qaview_session=", 0) == 0);
  CHECK(set_cookie.find("HttpOnly") != std::string::npos);
  CHECK(set_cookie.find("SameSite=Strict") != std::string::npos);
  const std::string session = set_cookie.substr(0, set_cookie.find(';'));
  const auto id = json::parse(posted->body)["id"].get<std::uint64_t>();
  const std::string path = "/api/questions/" + std::to_string(id);
  a.set_default_headers({{"Cookie", session}});
  for (int i = 0; i < 300 && server->queue().driving() != id; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));

  // B (another browser, no cookie or another one) sees none of it, cannot cancel it.
  for (const httplib::Headers& b_headers :
       {httplib::Headers{}, httplib::Headers{{"Cookie", "qaview_session=ffffffffffffffffffffffffffffffff"}},
        httplib::Headers{{"Cookie", "qaview_session=x"}}}) {
    httplib::Client b("127.0.0.1", port);
    b.set_read_timeout(30, 0);
    b.set_default_headers(b_headers);
    const auto list = b.Get("/api/questions");
    REQUIRE(list);
    CHECK(json::parse(list->body)["questions"].empty());
    for (const std::string& p : {path, path + "/image.png", path + "/figure.png", path + "/evidence/0.png"}) {
      const auto r = b.Get(p.c_str());
      REQUIRE(r);
      CHECK(r->status == 404);
      CHECK(r->body.find(person->name) == std::string::npos);
    }
    const auto events = b.Get((path + "/events").c_str());
    REQUIRE(events);
    CHECK(events->status == 404);
    const auto robot_state = b.Get("/api/robot");
    REQUIRE(robot_state);
    CHECK(robot_state->body.find("office") == std::string::npos);
    CHECK(json::parse(robot_state->body)["question"].is_null());
    const auto cancel = b.Delete(path.c_str(), {{"Authorization", "Bearer wrong"}});
    REQUIRE(cancel);
    CHECK(cancel->status == 401);
  }
  // A sees its own question, asker included, and its events; the robot says what it drives for A.
  const auto own = a.Get("/api/questions");
  REQUIRE(own);
  REQUIRE(json::parse(own->body)["questions"].size() == 1);
  CHECK(json::parse(own->body)["questions"][0]["asker"] == person->name);
  CHECK(json::parse(a.Get("/api/robot")->body)["question"]["id"] == id);
  const auto stream = test::read_events(a, id);
  CHECK(stream.ended);
  CHECK(test::poll_until_final(a, id, 30)["status"] == "answered");
  CHECK(a.Get((path + "/image.png").c_str())->status == 200);

  // The operator's token sees everything, askers included.
  httplib::Client op("127.0.0.1", port);
  op.set_read_timeout(30, 0);
  op.set_bearer_token_auth("op3rator");
  const auto all = op.Get("/api/questions");
  REQUIRE(all);
  REQUIRE(json::parse(all->body)["questions"].size() == 1);
  CHECK(json::parse(all->body)["questions"][0]["asker"] == person->name);
  CHECK(op.Get((path + "/image.png").c_str())->status == 200);

  // A restarted server keeps whose question it is.
  server.reset();
  server.emplace(test::example_scene(), std::ref(robot), execution::Pose2D{1, 1, 0}, o);
  port = server->start();
  httplib::Client a2("127.0.0.1", port);
  a2.set_default_headers({{"Cookie", session}});
  const auto again = a2.Get(path.c_str());
  REQUIRE(again);
  CHECK(again->status == 200);
  httplib::Client b2("127.0.0.1", port);
  CHECK(b2.Get(path.c_str())->status == 404);
}
