// libFuzzer target for the server's request path without sockets: any bytes become an
// ApiRequest (method, path, session, token and body from the input) answered by Api::handle and
// Api::refuse_before_body on the example building's scene, with a queue that no worker drains.
// Every answer has a status in [200, 599]; a JSON answer parses; a 405 says what the path
// allows; a client never sees another session's question (question 1, with its asker). A crash, hang,
// sanitizer report or broken invariant is a bug. The scene, queue and API are built once
// (static state is fine in a fuzzer, not in the library).
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include <nlohmann/json.hpp>

#include "example_scene.hpp"
#include "qaview/serve/api.hpp"

namespace {

using qaview::serve::ApiRequest;

constexpr const char* kMethods[] = {"GET", "POST", "DELETE", "PUT", "PATCH", "OPTIONS", "TRACE", "HEAD"};
constexpr const char* kSessions[] = {"", "0123456789abcdef0123456789abcdef", "ffffffffffffffffffffffffffffffff", "x"};
const std::string kOwner = "0123456789abcdef0123456789abcdef";

struct Fixture {
  qaview::serve::QuestionQueue queue;
  qaview::serve::Api api;
  Fixture() : queue(queue_options()), api(qaview::test::example_scene(), queue, {1, 2, 0}, api_options()) {
    // One question of session kOwner, with an asker no other session may see.
    ApiRequest r;
    r.method = "POST";
    r.path = "/api/questions";
    r.session = kOwner;
    r.client = "127.0.0.1";
    r.body = R"({"descriptor": {"location": "robotics_lab", "target": "person"}, "asker": "Fuzz Asker"})";
    api.handle(r);
  }
  static qaview::serve::QueueOptions queue_options() {
    qaview::serve::QueueOptions o;
    o.max_waiting = 8;
    o.max_kept = 64;
    return o;
  }
  static qaview::serve::ApiOptions api_options() {
    qaview::serve::ApiOptions o;
    o.rate_per_minute = 0;
    o.token = "operator-token";
    return o;
  }
};

Fixture& fixture() {
  static Fixture f;
  return f;
}

/// Input: byte 0 the method, byte 1 the session (low 2 bits) and the token (bit 2), then the
/// path up to a newline, then the body.
ApiRequest request_of(const std::uint8_t* data, std::size_t size) {
  ApiRequest r;
  r.client = "10.0.0.1";
  if (size < 2) return r;
  r.method = kMethods[data[0] % 8];
  r.session = kSessions[data[1] % 4];
  if (data[1] & 4) r.token = "operator-token";
  if (data[1] & 8) r.token = "operator-tokeN";
  const std::string rest(reinterpret_cast<const char*>(data + 2), size - 2);
  const auto nl = rest.find('\n');
  r.path = rest.substr(0, nl);
  if (nl != std::string::npos) r.body = rest.substr(nl + 1);
  r.limit = data[1] >> 4;
  return r;
}

}  // namespace

// The scene is loaded before the first input (it takes longer than an input may under ASan).
extern "C" int LLVMFuzzerInitialize(int*, char***) {
  fixture();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Fixture& f = fixture();
  const ApiRequest r = request_of(data, size);
  const auto before =
      f.api.refuse_before_body(r, size % 3 == 0 ? std::optional<std::uint64_t>(size * 1000) : std::nullopt);
  if (before && (before->status < 400 || before->status > 599)) std::abort();
  const qaview::serve::ApiResponse a = f.api.handle(r);
  if (a.status < 200 || a.status > 599) std::abort();
  if (a.status == 405 && a.allow.empty()) std::abort();
  if (a.content_type == "application/json" && !nlohmann::json::accept(a.body)) std::abort();
  const bool operator_ = r.token == "operator-token";
  if (!operator_ && r.session != kOwner && a.content_type == "application/json") {
    // Question 1 (kOwner's, asker "Fuzz Asker") never shows: not in a list, not as the question, not
    // as the robot's.
    const auto j = nlohmann::json::parse(a.body);
    const auto is_first = [](const nlohmann::json& q) { return q.is_object() && q.value("id", 0) == 1; };
    if (j.is_object()) {
      if (is_first(j) && j.contains("asker")) std::abort();
      if (j.contains("question") && is_first(j["question"])) std::abort();
      if (j.contains("questions") && j["questions"].is_array())
        for (const auto& q : j["questions"])
          if (is_first(q)) std::abort();
    }
  }
  if (!operator_ && r.session != kOwner && f.api.can_see(1, r)) std::abort();
  return 0;
}
