#pragma once
// Reads a question's Server-Sent Events (GET /api/questions/{id}/events) until its `end` event:
// `on_data` gets the `data:` of every event; true when the end event came (the client's read
// timeout bounds the wait). For the serve tests and benchmark (no test framework here).
#include <cstdint>
#include <functional>
#include <string>

#include <httplib.h>

namespace qaview::test {

/// The session the tests' clients share (one person's browser): each sees the questions the
/// others submitted. A test of the privacy policy uses other sessions, or none.
inline const std::string kSession = "0123456789abcdef0123456789abcdef";
inline httplib::Headers session_headers(httplib::Headers more = {}) {
  more.emplace("Cookie", "qaview_session=" + kSession);
  return more;
}

inline bool read_event_stream(httplib::Client& c, std::uint64_t id,
                              const std::function<void(const std::string& data)>& on_data) {
  bool ended = false;
  std::string buffer;
  c.Get(("/api/questions/" + std::to_string(id) + "/events").c_str(), [&](const char* data, std::size_t n) {
    buffer.append(data, n);
    std::size_t at;
    while ((at = buffer.find("\n\n")) != std::string::npos) {
      const std::string block = buffer.substr(0, at);
      buffer.erase(0, at + 2);
      if (block.rfind("event: end", 0) == 0) {
        ended = true;
        return false;
      }
      if (const auto d = block.find("data: "); d != std::string::npos) on_data(block.substr(d + 6));
    }
    return true;
  });
  return ended;
}

}  // namespace qaview::test
