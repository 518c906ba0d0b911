#pragma once
// Small helpers of the serve tests over loopback: a client with bounded timeouts, polling a
// question until it ends, reading an event stream to its end.
#include <catch2/catch.hpp>

#include <chrono>
#include <string>
#include <thread>

#include <httplib.h>
#include <nlohmann/json.hpp>

#include "event_stream.hpp"

namespace qaview::test {

/// A client of 127.0.0.1:port whose every request ends within `timeout_s`, in session kSession.
inline httplib::Client loopback_client(int port, int timeout_s = 30) {
  httplib::Client c("127.0.0.1", port);
  c.set_default_headers(session_headers());
  c.set_connection_timeout(timeout_s, 0);
  c.set_read_timeout(timeout_s, 0);
  c.set_write_timeout(timeout_s, 0);
  return c;
}

/// GET /api/questions/{id} until its status is final or `timeout_s` passed; the last JSON.
inline nlohmann::json poll_until_final(httplib::Client& c, std::uint64_t id, double timeout_s) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  nlohmann::json q;
  while (std::chrono::steady_clock::now() < deadline) {
    const auto r = c.Get(("/api/questions/" + std::to_string(id)).c_str());
    REQUIRE(r);
    REQUIRE(r->status == 200);
    q = nlohmann::json::parse(r->body);
    const std::string s = q["status"];
    if (s != "queued" && s != "driving") return q;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  FAIL("question " << id << " did not end within " << timeout_s << " s: " << q.dump());
  return q;
}

/// The `data:` lines of an event stream, read until its `end` event (the client's read timeout
/// bounds it); `ended` tells whether the end event came.
struct EventStream {
  std::vector<nlohmann::json> events;
  bool ended = false;
};
inline EventStream read_events(httplib::Client& c, std::uint64_t id) {
  EventStream out;
  out.ended =
      read_event_stream(c, id, [&](const std::string& data) { out.events.push_back(nlohmann::json::parse(data)); });
  return out;
}

}  // namespace qaview::test
