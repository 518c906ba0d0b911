// The server with an image memory (qaview-serve --memory): the robot's tasks record what it
// passes, and past-tense questions are answered at once from the memory, as memory::recall
// answers them from the same records.
#include <catch2/catch.hpp>

#include <numbers>

#include <nlohmann/json.hpp>

#include "example_scene.hpp"
#include "http_client.hpp"
#include "qaview/memory/image_memory.hpp"
#include "qaview/memory/recall.hpp"
#include "qaview/serve/server.hpp"
#include "qaview/session/memory_link.hpp"
#include "qaview/session/session.hpp"

using namespace qaview;
using nlohmann::json;

namespace {

/// A past-tense question over HTTP: answered (or not) at once, the final question in the body.
json ask_past(httplib::Client& c, const std::string& text) {
  const auto r = c.Post("/api/questions", json{{"text", text}}.dump(), "application/json");
  REQUIRE(r);
  INFO(r->body);
  REQUIRE(r->status == 200);
  return json::parse(r->body);
}

/// What memory::recall answers from the memory at `path` now.
memory::RecallResult recall_now(const session::Session& s, const std::filesystem::path& path,
                                const std::string& question) {
  const auto reader = memory::ImageMemory::open_reader(path, memory::map_identity(s.scene()).hash);
  return memory::recall(s.scene(), reader, base::Query::ask(question));
}

}  // namespace

TEST_CASE("the server records its tasks into the memory and answers past-tense questions from it", "[serve][memory]") {
  const test::TempDir dir;
  const auto path = dir / "memory.sqlite";
  session::SimulatedSources in;
  in.scene.world = test::example_world_dir() / "world.yaml";
  session::SessionOptions so;
  so.start = execution::Pose2D{19.1, 5.5, std::numbers::pi / 2};  // the central corridor, facing north
  so.executor.max_time_s = 15;  // some 7 m along the corridor toward the breakout area
  auto session = session::Session::simulated(in, so);
  session::MemoryLink link(session, path, {}, false);
  serve::ServerOptions o;
  o.port = 0;
  o.api.rate_per_minute = 0;
  serve::Server server(session.scene(), link.ask(), session.robot().navigator.pose(), o, link.past());
  auto c = test::loopback_client(server.start());
  const std::string past = "Was there anyone in the breakout area?";

  // Nothing recorded yet: the question fails at once with the memory's reason.
  const json empty = ask_past(c, past);
  CHECK(empty["status"] == "failed");
  CHECK(empty["from_memory"] == true);
  CHECK(empty["reason"] == recall_now(session, path, past).message);

  // A task: the robot drives toward the breakout area and records the viewpoints it passes.
  const auto r =
      c.Post("/api/questions", json{{"text", "Is there anyone in the breakout area?"}}.dump(), "application/json");
  REQUIRE(r);
  REQUIRE(r->status == 202);
  const json task = test::poll_until_final(c, json::parse(r->body)["id"].get<std::uint64_t>(), 120);
  INFO(task.dump());
  CHECK(link.recorder_stats().recorded > 0);
  CHECK(link.recorder_stats().failures == 0);

  // Now the memory answers as recall() does on the same records.
  const memory::RecallResult expected = recall_now(session, path, past);
  const json q = ask_past(c, past);
  INFO(q.dump());
  if (expected.answered()) {
    CHECK(q["status"] == "answered");
    REQUIRE(q["best"].is_object());
    CHECK(q["best"]["viewpoint_id"] == expected.best->viewpoint_id);
    REQUIRE(q["image_url"].is_string());
    const auto image = c.Get(q["image_url"].get<std::string>().c_str());
    REQUIRE(image);
    CHECK(image->status == 200);
    CHECK(image->body.substr(1, 3) == "PNG");
  } else {
    CHECK(q["status"] == "failed");
    CHECK(q["reason"] == expected.message);
  }
  CHECK(expected.status != memory::RecallStatus::MemoryEmpty);
  server.stop();
}
