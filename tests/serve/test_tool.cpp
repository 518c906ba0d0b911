// qaview-serve as a process on the example building: it says where it listens (loopback by
// default), serves the page and the API, stops on SIGTERM, and its --data keeps the questions
// (the one driving when it stopped as failed with that reason).
#include <catch2/catch.hpp>

#include <regex>

#include "example_world.hpp"
#include "http_client.hpp"
#include "process.hpp"
#include "qaview/serve/question_store.hpp"

using namespace qaview;
using nlohmann::json;

namespace {

/// Starts qaview-serve and reads its port from the line it prints once it listens.
struct ServeProcess {
  test::ChildProcess process;
  int port = 0;
  std::string address;
  explicit ServeProcess(const std::filesystem::path& data, const std::vector<std::string>& more = {})
      : process(arguments(data, more)) {
    const std::regex listening(R"(qaview-serve: listening on http://([0-9.]+):([0-9]+)/)");
    while (const auto line = process.read_line(std::chrono::seconds(120))) {
      std::smatch m;
      if (std::regex_search(*line, m, listening)) {
        address = m[1];
        port = std::stoi(m[2]);
        return;
      }
    }
  }
  static std::vector<std::string> arguments(const std::filesystem::path& data, const std::vector<std::string>& more) {
    const std::string world = (test::example_world_dir() / "world.yaml").string();
    std::vector<std::string> a{QAVIEW_SERVE_EXE, "--world",     world,    "--port", "0",
                               "--data",         data.string(), "--rate", "0"};
    a.insert(a.end(), more.begin(), more.end());
    return a;
  }
};

}  // namespace

TEST_CASE("qaview-serve listens on loopback, stops on SIGTERM and keeps its questions in --data", "[serve][tool]") {
  const test::TempDir dir;
  const auto data = dir.path() / "data";
  std::uint64_t id = 0;
  {
    ServeProcess serve(data);
    REQUIRE(serve.port > 0);
    CHECK(serve.address == "127.0.0.1");
    auto c = test::loopback_client(serve.port);
    const auto page = c.Get("/");
    REQUIRE(page);
    CHECK(page->status == 200);
    CHECK(page->body.find("app.js") != std::string::npos);
    const auto robot = c.Get("/api/robot");
    REQUIRE(robot);
    CHECK(json::parse(robot->body)["status"] == "idle");
    const auto bad = c.Post("/api/questions", "{", "application/json");
    REQUIRE(bad);
    CHECK(bad->status == 400);
    const auto r = c.Post("/api/questions", R"({"text": "Is there anyone in the robotics lab?"})", "application/json");
    REQUIRE(r);
    REQUIRE(r->status == 202);
    id = json::parse(r->body)["id"].get<std::uint64_t>();
    // Stop it while the robot drives (a whole run takes tens of seconds here).
    for (int i = 0; i < 200; ++i) {
      if (json::parse(c.Get("/api/robot")->body)["status"] == "driving") break;
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    CHECK(serve.process.stop(std::chrono::seconds(60)) == 0);
  }
  // What a restart would read (the restart itself: test_serve_http, test_serve_load).
  const serve::QuestionStore store(data / "questions.sqlite");
  const auto kept = store.load(10);
  REQUIRE(kept.size() == 1);
  CHECK(kept[0].id == id);
  CHECK(kept[0].query.question == "Is there anyone in the robotics lab?");
  CHECK(kept[0].status == serve::QuestionStatus::Failed);
  CHECK(kept[0].reason.find("server stopped") != std::string::npos);
}

TEST_CASE("qaview-serve refuses a memory that is one of its inputs before any work", "[serve][tool]") {
  const auto world = test::example_world_dir() / "world.yaml";
  const auto before = std::filesystem::last_write_time(world);
  const auto size = std::filesystem::file_size(world);
  test::ChildProcess memory({QAVIEW_SERVE_EXE, "--world", world.string(), "--memory", world.string()});
  CHECK(memory.wait(std::chrono::seconds(60)) == 1);
  CHECK(std::filesystem::last_write_time(world) == before);
  CHECK(std::filesystem::file_size(world) == size);
}

TEST_CASE("qaview-serve takes the simulated robot's options: it starts with --truth-labels and reads them",
          "[serve][tool]") {
  const test::TempDir dir;
  const auto labels = test::example_world_dir() / "truth.labels";
  REQUIRE(std::filesystem::is_regular_file(labels));
  {
    ServeProcess serve(dir.path() / "data", {"--truth-labels", labels.string()});
    REQUIRE(serve.port > 0);
    const auto robot = test::loopback_client(serve.port).Get("/api/robot");
    REQUIRE(robot);
    CHECK(json::parse(robot->body)["status"] == "idle");
    CHECK(serve.process.stop(std::chrono::seconds(60)) == 0);
  }
  // Labels that do not exist: an error reading them (1), not an unknown option (2).
  test::ChildProcess missing({QAVIEW_SERVE_EXE, "--world", (test::example_world_dir() / "world.yaml").string(),
                              "--port", "0", "--truth-labels", (dir.path() / "none.labels").string()});
  CHECK(missing.wait(std::chrono::seconds(120)) == 1);
}

TEST_CASE("qaview-serve refuses bad usage with exit code 2", "[serve][tool]") {
  test::ChildProcess missing({QAVIEW_SERVE_EXE, "--port", "8080"});
  CHECK(missing.wait(std::chrono::seconds(30)) == 2);
  test::ChildProcess port({QAVIEW_SERVE_EXE, "--world", "w.yaml", "--port", "70000"});
  CHECK(port.wait(std::chrono::seconds(30)) == 2);
  test::ChildProcess seed({QAVIEW_SERVE_EXE, "--world", "w.yaml", "--seed", "-1"});
  CHECK(seed.wait(std::chrono::seconds(30)) == 2);
}
