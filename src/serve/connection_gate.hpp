#pragma once
// The server's own accept loop in front of cpp-httplib (private to serve). Debian's cpp-httplib
// 0.11.4 gives every connection a thread from accept to close, times out only single reads (a
// client sending one byte every few seconds keeps its thread for ever), grows a header line
// without bound and has no hook at accept. So the gate accepts itself: one thread waits (epoll)
// on every connection until its request head is complete — no worker is held meanwhile — caps
// the connections in total and per client address, drops heads that are slow or too long, and
// hands a complete head to a fixed pool of workers that run httplib's request parsing, routing
// and response writing (Server::process_request) over a stream with a deadline for the body. A
// kept-alive connection goes back to the gate between requests.
#include <atomic>
#include <cstddef>
#include <memory>
#include <string>

#include <httplib.h>

namespace qaview::serve::detail {

/// Bounds of the gate (see ServerOptions for the documented defaults).
struct GateOptions {
  std::string bind = "127.0.0.1";
  int port = 0;
  int backlog = 1024;
  int workers = 64;                    ///< threads that answer requests, >= 1
  std::size_t max_connections = 1024;  ///< open connections at most (more are answered 503 and closed)
  std::size_t max_per_client = 64;     ///< per remote address, 0 = no limit
  double head_timeout_s = 5;    ///< from accept (or the first byte after a kept-alive response) to the whole head
  double body_timeout_s = 10;   ///< from the complete head to the whole body
  double keep_alive_s = 5;      ///< a kept-alive connection idle this long is closed
  double write_timeout_s = 10;  ///< a response that cannot be written for this long is dropped
  std::size_t max_head_bytes = 16 * 1024;  ///< a longer request line + headers gets 431
  /// A request may read this much (head, body and chunk framing) at most; the connection is
  /// dropped beyond (a handler refuses a long body before).
  std::size_t max_request_bytes = 1024 * 1024;
};

class GatedServer : public httplib::Server {
public:
  GatedServer();
  ~GatedServer() override;
  GatedServer(const GatedServer&) = delete;
  GatedServer& operator=(const GatedServer&) = delete;

  /// Binds and listens; the port. Throws IoError.
  int bind_and_listen(const GateOptions& options);
  /// Starts the gate thread and the workers.
  void start();
  /// Closes the listening socket and every connection, ends the streams, joins the threads.
  void stop_gate();
  /// For a handler: the connection closes after this response (its body was not read).
  static void close_after_response();
  /// Connections open now (waiting for a head, or at a worker).
  std::size_t open_connections() const;

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  friend struct Impl;
  bool serve_request(httplib::Stream& stream, bool& connection_closed);
};

}  // namespace qaview::serve::detail
