// The API's handlers without sockets, on the example building's scene: submitting (accepted,
// refused with the parser's verdict, bounded, the queue full), reading, cancelling, past-tense
// questions with and without a memory, the robot and the map.
#include <catch2/catch.hpp>

#include <algorithm>

#include <nlohmann/json.hpp>

#include "example_scene.hpp"
#include "qaview/core/error.hpp"
#include "qaview/render/image.hpp"
#include "qaview/serve/api.hpp"
#include "scripted_robot.hpp"

using namespace qaview;
using nlohmann::json;
using serve::ApiRequest;

namespace {

ApiRequest request(std::string method, std::string path, std::string body = {}, std::string token = {}) {
  ApiRequest r;
  r.method = std::move(method);
  r.path = std::move(path);
  r.body = std::move(body);
  r.client = "127.0.0.1";
  r.token = std::move(token);
  r.session = "0123456789abcdef0123456789abcdef";  // one client throughout (privacy: test_serve_http)
  return r;
}

serve::ApiOptions unlimited() {
  serve::ApiOptions o;
  o.rate_per_minute = 0;
  return o;
}

struct Fixture {
  serve::QuestionQueue queue;
  serve::Api api;
  explicit Fixture(session::PastAnswers past = {}, serve::QueueOptions q = {}, serve::ApiOptions o = unlimited())
      : queue(q), api(test::example_scene(), queue, execution::Pose2D{1, 2, 0}, o, std::move(past)) {}
  serve::ApiResponse post(const std::string& body) const { return api.handle(request("POST", "/api/questions", body)); }
  serve::ApiResponse get(const std::string& path) const { return api.handle(request("GET", path)); }
  serve::ApiResponse del(const std::string& path) const { return api.handle(request("DELETE", path)); }
};

json body(const serve::ApiResponse& r) {
  return json::parse(r.body);
}

bool is_png(const std::string& bytes) {
  return bytes.size() > 8 && bytes.substr(1, 3) == "PNG";
}

}  // namespace

TEST_CASE("a question one viewpoint answers is queued with an id", "[serve]") {
  Fixture f;
  const auto r = f.post(R"({"text": "Is there anyone in the robotics lab?"})");
  REQUIRE(r.status == 202);
  const auto b = body(r);
  CHECK(b["status"] == "queued");
  CHECK(b["position"] == 1);
  const auto q = f.get("/api/questions/" + std::to_string(b["id"].get<int>()));
  REQUIRE(q.status == 200);
  const auto qb = body(q);
  CHECK(qb["text"] == "Is there anyone in the robotics lab?");
  CHECK(qb["status"] == "queued");
  CHECK(qb["descriptor"]["target"] == "person");
  CHECK(qb["image_url"].is_null());
  CHECK(qb["events_url"] == "/api/questions/" + std::to_string(b["id"].get<int>()) + "/events");
  const auto list = body(f.get("/api/questions"));
  REQUIRE(list["questions"].size() == 1);
}

TEST_CASE("a descriptor is queued as it is, an unknown location is refused", "[serve]") {
  Fixture f;
  const auto& loc = test::example_scene().world->semantics.locations.front().id;
  const auto r = f.post(json{{"descriptor", {{"location", loc}, {"target", "any"}}}}.dump());
  REQUIRE(r.status == 202);
  const auto q = f.queue.get(body(r)["id"].get<std::uint64_t>());
  REQUIRE(q->query.descriptor);
  CHECK(q->query.descriptor->location == loc);
  CHECK(f.post(R"({"descriptor": {"location": "no-such-room"}})").status == 422);
  CHECK(f.post(R"({"descriptor": "x"})").status == 400);
}

TEST_CASE("what is not a question gets 422 with the parser's verdict and reason", "[serve]") {
  Fixture f;
  auto r = f.post(R"({"text": "Please make me a coffee."})");
  REQUIRE(r.status == 422);
  auto b = body(r);
  CHECK(b["verdict"] != "valid");
  CHECK_FALSE(b["reason"].get<std::string>().empty());
  // Several locations: the separate questions it can ask instead, each with its descriptor.
  r = f.post(R"({"text": "Is there anyone in the robotics lab or the kitchen?"})");
  REQUIRE(r.status == 422);
  b = body(r);
  CHECK(b["verdict"] == "several-locations");
  REQUIRE(b["questions"].size() >= 2);
  for (const auto& alt : b["questions"]) {
    CHECK(alt["descriptor"]["target"] == "person");
    // Each alternative is itself a question one viewpoint answers.
    CHECK(f.post(json{{"text", alt["text"]}}.dump()).status == 202);
  }
  CHECK(f.queue.waiting() == b["questions"].size());
}

TEST_CASE("bad requests get 4xx with a message, never a crash", "[serve]") {
  Fixture f;
  CHECK(f.post("{not json").status == 400);
  CHECK(f.post("[1, 2]").status == 400);
  CHECK(f.post(R"({"text": 5})").status == 400);
  CHECK(f.post(R"({"text": "   "})").status == 400);
  CHECK(f.post(R"({"asker": 3, "text": "Is Mike in his office?"})").status == 400);
  CHECK(f.post("{\"text\": \"Is \xff\xfe there?\"}").status == 400);  // not UTF-8
  CHECK(f.post(R"({"other": 1})").status == 400);
  CHECK(f.post(json{{"text", std::string(600, 'a')}}.dump()).status == 413);
  CHECK(f.post(std::string(20000, ' ')).status == 413);
  CHECK(body(f.post("{not json"))["error"].get<std::string>().find("JSON") != std::string::npos);
  // Nested beyond the shared JSON reader's bound (64 levels), within the body limit: refused, named.
  const auto deep = f.post("{\"text\": " + std::string(100, '[') + std::string(100, ']') + "}");
  CHECK(deep.status == 400);
  CHECK(body(deep)["error"].get<std::string>().find("nest") != std::string::npos);
  CHECK(f.get("/api/questions/999").status == 404);
  CHECK(f.get("/api/questions/abc").status == 404);
  CHECK(f.get("/api/questions/0").status == 404);
  CHECK(f.get("/api/questions/1/secret.txt").status == 404);
  CHECK(f.get("/api/nothing").status == 404);
  const auto r = f.api.handle(request("PUT", "/api/questions"));
  CHECK(r.status == 405);
  CHECK(r.allow == "GET, POST");
  CHECK(f.del("/api/questions/77").status == 404);
  CHECK(f.api.handle(request("POST", "/api/robot")).status == 405);
  CHECK(f.api.handle(request("DELETE", "/api/map.png")).status == 405);
}

TEST_CASE("a full queue answers 503 with Retry-After", "[serve]") {
  serve::QueueOptions q;
  q.max_waiting = 2;
  q.max_kept = 10;
  Fixture f({}, q);
  CHECK(f.post(R"({"text": "Is there anyone in the robotics lab?"})").status == 202);
  CHECK(f.post(R"({"text": "Is there anyone in the kitchen?"})").status == 202);
  const auto r = f.post(R"({"text": "Is there anyone in the robotics lab?"})");
  CHECK(r.status == 503);
  CHECK(r.retry_after_s == 30);
  CHECK(body(r)["error"].get<std::string>().find("full") != std::string::npos);
}

TEST_CASE("a client submitting too often gets 429 with Retry-After, others do not", "[serve]") {
  serve::ApiOptions o;
  o.rate_per_minute = 6;  // one every 10 s
  o.rate_burst = 2;
  Fixture f({}, {}, o);
  const std::string q = R"({"text": "Is there anyone in the robotics lab?"})";
  CHECK(f.post(q).status == 202);
  CHECK(f.post(q).status == 202);
  const auto r = f.post(q);
  CHECK(r.status == 429);
  CHECK(r.retry_after_s >= 1);
  CHECK(r.retry_after_s <= 10);
  CHECK(f.get("/api/questions").status == 200);  // reading is not limited
  auto other = request("POST", "/api/questions", q);
  other.client = "10.0.0.2";
  CHECK(f.api.handle(other).status == 202);
  o.rate_burst = 0;
  CHECK(o.validate()->field == "rate_burst");
}

TEST_CASE("with a token, submitting and cancelling need it, reading does not", "[serve]") {
  serve::ApiOptions o = unlimited();
  o.token = "s3cret";
  Fixture f({}, {}, o);
  const std::string q = R"({"text": "Is there anyone in the robotics lab?"})";
  const auto missing = f.post(q);
  CHECK(missing.status == 401);
  CHECK(body(missing)["error"].get<std::string>().find("Bearer") != std::string::npos);
  CHECK(f.api.handle(request("POST", "/api/questions", q, "s3cre")).status == 401);
  CHECK(f.api.handle(request("POST", "/api/questions", q, "s3cretx")).status == 401);
  const auto ok = f.api.handle(request("POST", "/api/questions", q, "s3cret"));
  REQUIRE(ok.status == 202);
  const std::string path = "/api/questions/" + std::to_string(body(ok)["id"].get<int>());
  CHECK(f.get(path).status == 200);
  CHECK(body(f.get("/api/robot"))["token_required"] == true);
  CHECK(f.del(path).status == 401);
  CHECK(f.api.handle(request("DELETE", path, "", "s3cret")).status == 200);
}

TEST_CASE("the asker resolves 'my' to the asker's own locations", "[serve]") {
  Fixture f;
  const auto& kb = test::example_scene().world->knowledge;
  const auto it = std::find_if(kb.people().begin(), kb.people().end(), [](const auto& p) { return p.office; });
  REQUIRE(it != kb.people().end());
  const auto& person = *it;
  const auto r = f.post(json{{"text", "Is there anyone in my office?"}, {"asker", person.name}}.dump());
  REQUIRE(r.status == 202);
  const auto q = body(f.get("/api/questions/" + std::to_string(body(r)["id"].get<int>())));
  CHECK(q["asker"] == person.name);
  CHECK(q["descriptor"]["target"] == "person");
  CHECK(q["descriptor"]["location"] == *person.office);
  // Without an asker "my office" is an unresolved reference.
  CHECK(f.post(R"({"text": "Is there anyone in my office?"})").status == 422);
}

TEST_CASE("deleting a queued question cancels it, an ended one is a conflict", "[serve]") {
  Fixture f;
  const auto id = body(f.post(R"({"text": "Is there anyone in the robotics lab?"})"))["id"].get<std::uint64_t>();
  const std::string path = "/api/questions/" + std::to_string(id);
  CHECK(f.del(path).status == 200);
  CHECK(body(f.get(path))["status"] == "cancelled");
  CHECK(f.del(path).status == 409);
}

TEST_CASE("past-tense questions are answered at once from the memory, or say there is none", "[serve]") {
  const std::string past = R"({"text": "Was there anyone in the robotics lab?"})";
  {
    Fixture f;
    const auto r = f.post(past);
    REQUIRE(r.status == 200);
    CHECK(body(r)["status"] == "no_memory");
    CHECK(body(r)["reason"].get<std::string>().find("no memory") != std::string::npos);
    CHECK(f.queue.waiting() == 0);
  }
  int calls = 0;
  Fixture f([&](const base::Query& q) -> std::optional<session::RecallAnswer> {
    ++calls;
    REQUIRE(q.parse);  // the API's one parse travels with the query
    CHECK(q.parse->retrospective());
    CHECK(q.question == "Was there anyone in the robotics lab?");
    session::RecallAnswer a;
    a.message = "seen at 10:02";
    a.image = execution::CameraImage{render::Image(4, 3), Eigen::Isometry3d::Identity(), 42.0};
    return a;
  });
  const auto r = f.post(past);
  REQUIRE(r.status == 200);
  const auto b = body(r);
  CHECK(calls == 1);
  CHECK(b["status"] == "answered");
  CHECK(b["from_memory"] == true);
  CHECK(b["image_stamp"] == 42.0);
  const auto image = f.get(b["image_url"].get<std::string>());
  REQUIRE(image.status == 200);
  CHECK(image.content_type == "image/png");
  CHECK(is_png(image.body));
}

TEST_CASE("the robot's pose and the map follow what the worker reports", "[serve]") {
  Fixture f;
  auto robot = body(f.get("/api/robot"));
  CHECK(robot["status"] == "idle");
  CHECK(robot["pose"]["x"] == 1.0);
  const auto before = f.get("/api/map.png");
  REQUIRE(before.status == 200);
  CHECK(is_png(before.body));
  CHECK(f.get("/api/map.png").body == before.body);  // unchanged state: the same picture
  f.api.robot_at(execution::Pose2D{3, 4, 1}, 0);
  robot = body(f.get("/api/robot"));
  CHECK(robot["pose"]["x"] == 3.0);
  CHECK(f.get("/api/map.png").body != before.body);  // the robot moved on the map
}

TEST_CASE("an answer's verdict and evidence strip: the JSON, each picture, and 404 for the rest", "[serve]") {
  Fixture f;
  const auto id = body(f.post(R"({"text": "Is there anyone in the robotics lab?"})"))["id"].get<std::uint64_t>();
  const std::string path = "/api/questions/" + std::to_string(id);
  CHECK(f.get(path + "/evidence/0.png").status == 404);  // queued: no evidence yet
  CHECK(body(f.get(path))["verdict"].is_null());
  CHECK(body(f.get(path))["evidence"].empty());
  const auto q = f.queue.take();
  REQUIRE(q);
  test::ScriptedRobot robot;
  robot.look = true;
  robot.image_width = 64;
  robot.image_height = 48;
  robot.step = std::chrono::milliseconds(0);
  const execution::ExecutorResult r = robot(
      q->query, [](const execution::ExecutorEvent&) {}, nullptr);
  const auto png = std::make_shared<const std::vector<std::uint8_t>>(render::encode_png(r.image->image));
  f.queue.finish(id, serve::QuestionStatus::Answered, r.message, "answered", r.final_viewpoint, png, nullptr,
                 r.image->stamp, serve::question_verdict(r));

  const auto b = body(f.get(path));
  CHECK(b["verdict"] == "yes");
  CHECK(b["p_present"] == 1.0);
  CHECK(b["verdict_reason"] == "person detected in the location (image 2 of 2)");
  CHECK(b["answer"] == "Yes: person seen in robotics_lab (image 2 of 2)");
  CHECK(b["target"] == "person");
  CHECK(b["decisive"] == 1);
  REQUIRE(b["evidence"].size() == 2);
  const auto& first = b["evidence"][0];
  CHECK(first["index"] == 0);
  CHECK(first["viewpoint_id"] == 5);
  CHECK(first["x"] == 3.0);
  CHECK(first["theta"] == 0.5);
  CHECK(first["time_s"] == 2.5);
  CHECK(first["field_mass"] == 0.4);
  CHECK(first["decisive"] == false);
  CHECK(first["detections"].empty());
  const auto& second = b["evidence"][1];
  CHECK(second["decisive"] == true);
  REQUIRE(second["detections"].size() == 1);
  CHECK(second["detections"][0]["target"] == "person");
  CHECK(second["detections"][0]["box"] == json::array({21, 12, 42, 36}));
  CHECK(second["detections"][0]["confidence"] == 0.9);
  CHECK(second["image_url"] == path + "/evidence/1.png");

  // Each picture is a PNG of the image with its boxes drawn: the second differs from the raw image.
  const auto shown = f.get(second["image_url"].get<std::string>());
  REQUIRE(shown.status == 200);
  CHECK(shown.content_type == "image/png");
  const std::vector<std::uint8_t> bytes(shown.body.begin(), shown.body.end());
  const render::Image drawn = render::decode_png(bytes, "evidence");
  CHECK(drawn.width() == 64);
  CHECK(drawn.at(21, 12) != r.image->image.at(21, 12));  // the box's corner is green
  CHECK(f.get(first["image_url"].get<std::string>()).status == 200);
  // Anything else under evidence/ is a 404 with a message; other methods a 405.
  for (const std::string bad : {"/evidence/2.png", "/evidence/99999999999999999999999.png", "/evidence/-1.png",
                                "/evidence/01.png", "/evidence/1", "/evidence/.png", "/evidence/1.PNG",
                                "/evidence/x.png", "/evidences/1.png", "/evidence/1.png/more"}) {
    const auto miss = f.get(path + bad);
    INFO(bad);
    CHECK(miss.status == 404);
    CHECK(body(miss).contains("error"));
  }
  CHECK(f.get("/api/questions/999/evidence/0.png").status == 404);
  CHECK(f.api.handle(request("DELETE", path + "/evidence/0.png")).status == 405);
}

TEST_CASE("a verdict keeps at most max_images pictures, the decisive one always", "[serve]") {
  test::ScriptedRobot robot;
  robot.look = true;
  robot.step = std::chrono::milliseconds(0);
  execution::ExecutorResult r = robot(
      base::Query::ask("Is there anyone in the lab?"), [](const execution::ExecutorEvent&) {}, nullptr);
  const auto one = serve::question_verdict(r, 1);
  REQUIRE(one.evidence.size() == 2);
  CHECK_FALSE(one.evidence[0].image);
  CHECK(one.evidence[1].image);  // decisive
  CHECK(one.evidence[1].detections.size() == 1);
  CHECK(one.evidence[1].detections[0].mask.empty());
  const auto all = serve::question_verdict(r);
  CHECK(all.evidence[0].image);
  CHECK(all.answer == "Yes: person seen in the location (image 2 of 2)");
  CHECK_THROWS_AS(serve::question_verdict(r, 0), InvalidArgument);
  // A run without a detector: not checked, no P(present) in the JSON.
  r.verdict = {};
  r.verdict.reason = "no detector: the image of v* is the answer";
  const auto none = serve::question_verdict(r);
  CHECK(none.verdict == execution::Verdict::NotChecked);
  CHECK(none.answer.find("Image of viewpoint 7") == 0);
  serve::Question q;
  q.id = 3;
  q.verdict = none;
  const auto j = json::parse(serve::question_json(q, 0));
  CHECK(j["verdict"] == "not_checked");
  CHECK(j["p_present"].is_null());
  CHECK(j["evidence"].empty());
}
