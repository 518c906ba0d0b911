// The server against hostile clients over loopback (raw sockets, every wait bounded): bodies
// refused as soon as they pass the limit (chunked too) and the token checked before any body;
// slow and idle connections that hold no worker (300 of them, from ten loopback addresses, and
// a well-behaved request answered within 1 s), the per-client cap, heads that come too slowly;
// the page's files and nothing else under the folder; Last-Event-ID beyond any stream; 405 with
// Allow for the methods a path does not take.
#include <catch2/catch.hpp>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <fstream>

#include "example_scene.hpp"
#include "http_client.hpp"
#include "qaview/core/atomic_file.hpp"
#include "qaview/serve/server.hpp"
#include "scripted_robot.hpp"
#include "test_support.hpp"

using namespace qaview;
using nlohmann::json;
using Clock = std::chrono::steady_clock;

namespace {

/// A TCP connection to 127.0.0.1:port from the loopback address `from` (127.0.0.x).
class Raw {
public:
  Raw(int port, const std::string& from = "127.0.0.1") {
    fd_ = socket(AF_INET, SOCK_STREAM, 0);
    REQUIRE(fd_ >= 0);
    sockaddr_in local{};
    local.sin_family = AF_INET;
    inet_pton(AF_INET, from.c_str(), &local.sin_addr);
    REQUIRE(bind(fd_, reinterpret_cast<sockaddr*>(&local), sizeof local) == 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(static_cast<std::uint16_t>(port));
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    REQUIRE(connect(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0);
  }
  ~Raw() {
    if (fd_ >= 0) close(fd_);
  }
  Raw(const Raw&) = delete;
  Raw& operator=(const Raw&) = delete;
  Raw(Raw&& o) noexcept : fd_(o.fd_) { o.fd_ = -1; }

  /// Sends everything (false when the server closed or reset meanwhile).
  bool send_all(const std::string& data) {
    std::size_t sent = 0;
    while (sent < data.size()) {
      const ssize_t n = ::send(fd_, data.data() + sent, data.size() - sent, MSG_NOSIGNAL);
      if (n <= 0) return false;
      sent += static_cast<std::size_t>(n);
    }
    return true;
  }
  /// What arrives within `timeout_s` (until the server closes, or a whole response with its
  /// Content-Length is there).
  std::string receive(double timeout_s) {
    std::string out;
    const auto deadline = Clock::now() + std::chrono::duration<double>(timeout_s);
    while (Clock::now() < deadline) {
      pollfd p{fd_, POLLIN, 0};
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()).count();
      if (poll(&p, 1, static_cast<int>(std::max<long long>(1, left))) <= 0) continue;
      char buf[4096];
      const ssize_t n = ::recv(fd_, buf, sizeof buf, 0);
      if (n <= 0) {
        closed_ = true;
        break;
      }
      out.append(buf, static_cast<std::size_t>(n));
      if (complete(out)) break;
    }
    return out;
  }
  bool closed() const { return closed_; }

private:
  static bool complete(const std::string& r) {
    const auto head = r.find("\r\n\r\n");
    if (head == std::string::npos) return false;
    const auto cl = r.find("Content-Length: ");
    if (cl == std::string::npos || cl > head) return false;
    return r.size() >= head + 4 + std::stoul(r.substr(cl + 16));
  }
  int fd_ = -1;
  bool closed_ = false;
};

int status_of(const std::string& response) {
  if (response.rfind("HTTP/1.1 ", 0) != 0) return 0;
  return std::stoi(response.substr(9, 3));
}

serve::ServerOptions options() {
  serve::ServerOptions o;
  o.port = 0;
  o.api.rate_per_minute = 0;
  o.web_dir = std::filesystem::path(QAVIEW_SOURCE_DIR) / "web";
  return o;
}

const std::string kQuestion = R"({"text": "Is there anyone in the robotics lab?"})";

}  // namespace

TEST_CASE("a body is refused as soon as it passes the limit (chunked too) and the token comes before any body",
          "[serve][hostile]") {
  test::ScriptedRobot robot;
  auto o = options();
  o.api.max_body_bytes = 1024;
  serve::Server server(test::example_scene(), std::ref(robot), execution::Pose2D{1, 1, 0}, o);
  const int port = server.start();

  SECTION("chunked: 413 once 1 KiB passed without waiting for the rest") {
    Raw c(port);
    std::string chunks;
    for (int i = 0; i < 8; ++i) chunks += "200\r\n" + std::string(512, 'a') + "\r\n";  // 4 KiB, never ended
    REQUIRE(
        c.send_all("POST /api/questions HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\n"
                   "Transfer-Encoding: chunked\r\n\r\n" +
                   chunks));
    const auto r = c.receive(2);
    CHECK(status_of(r) == 413);
    c.receive(2);
    CHECK(c.closed());  // the connection is not read on
  }
  SECTION("a declared length beyond the limit gets 413 before the body is read") {
    Raw c(port);
    REQUIRE(
        c.send_all("POST /api/questions HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\n"
                   "Content-Length: 300000000\r\n\r\n" +
                   std::string(1000, 'a')));
    CHECK(status_of(c.receive(2)) == 413);
  }
  SECTION("a chunked body within the limit is read and answered") {
    Raw c(port);
    char size[16];
    std::snprintf(size, sizeof size, "%zx", kQuestion.size());
    REQUIRE(
        c.send_all("POST /api/questions HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\n"
                   "Transfer-Encoding: chunked\r\n\r\n" +
                   std::string(size) + "\r\n" + kQuestion + "\r\n0\r\n\r\n"));
    CHECK(status_of(c.receive(5)) == 202);
  }
  SECTION("with a token 401 comes before any of a body is read (declared or chunked)") {
    server.stop();
    o.api.token = "t0ken";
    serve::Server guarded(test::example_scene(), std::ref(robot), execution::Pose2D{1, 1, 0}, o);
    const int p = guarded.start();
    Raw declared(p);
    REQUIRE(declared.send_all("POST /api/questions HTTP/1.1\r\nHost: x\r\nContent-Length: 200000000\r\n\r\n{"));
    CHECK(status_of(declared.receive(2)) == 401);
    Raw chunked(p);
    REQUIRE(chunked.send_all("POST /api/questions HTTP/1.1\r\nHost: x\r\nTransfer-Encoding: chunked\r\n\r\n10\r\n"));
    CHECK(status_of(chunked.receive(2)) == 401);
    Raw wrong(p);
    REQUIRE(
        wrong.send_all("DELETE /api/questions/1 HTTP/1.1\r\nHost: x\r\nAuthorization: Bearer t0ke\r\n"
                       "Content-Length: 100000\r\n\r\n"));
    CHECK(status_of(wrong.receive(2)) == 401);
  }
}

TEST_CASE("300 slow or idle connections hold no worker and a well-behaved request is answered within 1 s",
          "[serve][hostile]") {
  test::ScriptedRobot robot;
  auto o = options();
  o.http_threads = 8;  // far fewer than the connections
  o.max_connections_per_client = 40;
  o.head_timeout_s = 1.5;
  serve::Server server(test::example_scene(), std::ref(robot), execution::Pose2D{1, 1, 0}, o);
  const int port = server.start();
  std::vector<Raw> hostile;
  for (int i = 0; i < 300; ++i) {  // 30 from each of 127.0.0.2 ... 127.0.0.11, half of them sending a head slowly
    hostile.emplace_back(port, "127.0.0." + std::to_string(2 + i % 10));
    if (i % 2) REQUIRE(hostile.back().send_all("GET /api/robot HTTP/1.1\r\nHost: x\r\n"));
  }
  for (int k = 0; k < 3; ++k)
    for (int i = 1; i < 300; i += 2) hostile[static_cast<std::size_t>(i)].send_all("X-Slow: 1\r\n");
  double worst_ms = 0;
  for (int k = 0; k < 5; ++k) {
    const auto t0 = Clock::now();
    Raw good(port);
    REQUIRE(good.send_all("GET /api/robot HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n"));
    const auto r = good.receive(3);
    worst_ms = std::max(worst_ms, std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
    CHECK(status_of(r) == 200);
  }
  INFO("the slowest of 5 well-behaved requests beside 300 slow or idle connections: " << worst_ms << " ms");
  CHECK(worst_ms <= 1000);
  // 30 open from 127.0.0.2: 10 more are let in, the 41st is refused.
  std::vector<Raw> more;
  for (int i = 0; i < 10; ++i) more.emplace_back(port, "127.0.0.2");
  Raw one_too_many(port, "127.0.0.2");
  const auto refused = one_too_many.receive(2);
  CHECK(status_of(refused) == 503);
  one_too_many.receive(2);
  CHECK(one_too_many.closed());
  // A head that does not come whole within head_timeout_s is dropped (408 for a partial one).
  const auto slow = hostile[1].receive(3);
  CHECK(status_of(slow) == 408);
  hostile[1].receive(1);
  CHECK(hostile[1].closed());
  hostile[0].receive(1);
  CHECK(hostile[0].closed());
}

TEST_CASE("the page's files are served and nothing else of the folder", "[serve][hostile]") {
  const test::TempDir dir;
  const auto web = dir / "web";
  std::filesystem::create_directories(web / "sub");
  const auto source = std::filesystem::path(QAVIEW_SOURCE_DIR) / "web";
  std::filesystem::copy_file(source / "index.html", web / "index.html");
  std::filesystem::copy_file(source / "app.js", web / "app.js");
  write_text_file(web / ".secret", "secret");
  write_text_file(web / "sub" / "x.txt", "x");
  write_text_file(dir / "outside.css", "outside");
  std::filesystem::create_symlink("/etc/passwd", web / "passwd");
  std::filesystem::create_symlink(dir / "outside.css", web / "style.css");  // a page file, but a symlink
  test::ScriptedRobot robot;
  auto o = options();
  o.web_dir = web;
  serve::Server server(test::example_scene(), std::ref(robot), execution::Pose2D{1, 1, 0}, o);
  auto c = test::loopback_client(server.start());
  for (const char* path : {"/", "/index.html", "/app.js"}) {
    const auto r = c.Get(path);
    REQUIRE(r);
    CHECK(r->status == 200);
    CHECK(r->get_header_value("Cache-Control") == "no-cache");
    CHECK(r->get_header_value("X-Content-Type-Options") == "nosniff");
  }
  CHECK(c.Get("/app.js")->get_header_value("Content-Type").rfind("text/javascript", 0) == 0);
  for (const char* path : {"/.secret", "/sub/x.txt", "/sub/", "/passwd", "/style.css", "/web/app.js", "/%2esecret"}) {
    const auto r = c.Get(path);
    REQUIRE(r);
    INFO(path);
    CHECK(r->status == 404);
    CHECK(r->body.find("secret") == std::string::npos);
    CHECK(r->body.find("root:") == std::string::npos);
    CHECK(r->get_header_value("Cache-Control") == "no-store");
  }
}

TEST_CASE("Last-Event-ID beyond any stream replays nothing and other methods get 405 with Allow", "[serve][hostile]") {
  test::ScriptedRobot robot;
  serve::Server server(test::example_scene(), std::ref(robot), execution::Pose2D{1, 1, 0}, options());
  const int port = server.start();
  auto c = test::loopback_client(port);
  const auto posted = c.Post("/api/questions", kQuestion, "application/json");
  REQUIRE(posted);
  REQUIRE(posted->status == 202);
  const auto id = json::parse(posted->body)["id"].get<std::uint64_t>();
  test::poll_until_final(c, id, 30);
  for (const char* last : {"18446744073709551615", "18446744073709551616", "99999999999999999999999"}) {
    c.set_default_headers(test::session_headers({{"Last-Event-ID", last}}));
    const auto rest = test::read_events(c, id);
    INFO(last);
    CHECK(rest.ended);
    CHECK(rest.events.empty());
  }
  c.set_default_headers(test::session_headers());
  struct Case {
    const char* method;
    std::string path;
    const char* allow;
  };
  const std::string q = "/api/questions/" + std::to_string(id);
  for (const Case& k :
       {Case{"TRACE", "/api/questions", "GET, POST"}, Case{"OPTIONS", "/api/questions", "GET, POST"},
        Case{"PUT", q, "GET, DELETE"}, Case{"PATCH", q, "GET, DELETE"}, Case{"OPTIONS", q + "/image.png", "GET"},
        Case{"PUT", q + "/events", "GET"}, Case{"TRACE", "/api/robot", "GET"}, Case{"PUT", "/api/map.png", "GET"},
        Case{"TRACE", "/", "GET, HEAD"}, Case{"PUT", "/app.js", "GET, HEAD"},
        Case{"POST", "/style.css", "GET, HEAD"}}) {
    Raw raw(port);
    REQUIRE(raw.send_all(std::string(k.method) + " " + k.path + " HTTP/1.1\r\nHost: x\r\nCookie: qaview_session=" +
                         test::kSession + "\r\nContent-Length: 0\r\n\r\n"));
    const auto r = raw.receive(3);
    INFO(k.method << " " << k.path << ": " << r.substr(0, 300));
    CHECK(status_of(r) == 405);
    CHECK(r.find("\r\nAllow: " + std::string(k.allow) + "\r\n") != std::string::npos);
    CHECK(r.find("\r\nCache-Control: no-store\r\n") != std::string::npos);
  }
  // A method httplib does not know is a bad request; the connection closes after it.
  Raw unknown(port);
  REQUIRE(unknown.send_all("FOO /api/robot HTTP/1.1\r\nHost: x\r\nX-A: 1\r\nX-B: 2\r\n\r\n"));
  CHECK(status_of(unknown.receive(3)) == 400);
  CHECK(unknown.receive(2).empty());
  CHECK(unknown.closed());
}
