#pragma once
/// @file
/// The web server of the paper's Fig. 1 a and d: people submit questions over HTTP, one worker
/// thread drives the robot for one question after the other (a bounded FIFO waits), and every
/// step of the closed loop is streamed back as Server-Sent Events. Routes: docs/design/serve.md.
/// The HTTP threads only read and write the QuestionQueue and the Api's live state; the robot is
/// touched by the worker thread alone.
///
/// ```cpp
/// auto session = session::Session::simulated({.scene = {.world = "world.yaml"}});
/// serve::Server server(session.scene(), session.ask_function(), session.robot().navigator.pose(), {.port = 0});
/// const int port = server.start();  // listening on 127.0.0.1:port
/// server.wait();                     // until stop() (e.g. from a signal handler's thread)
/// ```

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>

#include "qaview/base/scene.hpp"
#include "qaview/core/validation.hpp"
#include "qaview/execution/executor.hpp"
#include "qaview/serve/api.hpp"
#include "qaview/serve/question_queue.hpp"
#include "qaview/session/hooks.hpp"

namespace qaview::serve {

/// Options of a server. Defaults: loopback only, the paper's robot behind a small queue.
struct ServerOptions {
  std::string bind = "127.0.0.1";  ///< address to listen on (loopback unless told otherwise)
  int port = 8080;                 ///< TCP port, 0 = any free one (start() returns it), in [0, 65535]
  /// HTTP worker threads, >= 2: a request holds one while it is answered (from its complete
  /// head to the end of its response), an open event stream one while it lasts. Connections
  /// waiting for a request (idle, kept alive, or sending their head slowly) hold none: one thread
  /// waits for all of them.
  int http_threads = 64;
  /// Event streams open at once at most, in [1, http_threads - 1] (the other threads stay for
  /// requests), 0 = half the threads; more get 503 with Retry-After.
  int max_event_streams = 0;
  int listen_backlog = 1024;  ///< connections waiting to be accepted at most (the kernel may cap it), >= 1
  /// Connections open at once at most (also kept below the process's descriptor limit); more
  /// are answered 503 and closed, >= 1.
  int max_connections = 1024;
  /// Connections open at once from one client address at most (more: 503 and closed), 0 = no limit.
  int max_connections_per_client = 64;
  /// A connection must send its whole request head (request line and headers) within this long
  /// from when it connected, or from its first byte after a kept-alive response (408 and
  /// closed otherwise), > 0 seconds.
  double head_timeout_s = 5;
  double keep_alive_s = 5;                 ///< a kept-alive connection idle this long is closed, > 0 seconds
  std::size_t max_head_bytes = 16 * 1024;  ///< a longer request head gets 431 and is closed, >= 1024 bytes
  /// Folder of the page served at `/`: exactly index.html (also as `/`), app.js and style.css,
  /// each a regular file in that folder (a symlink or anything else is not served); empty: no
  /// page, API only.
  std::filesystem::path web_dir;
  /// Folder kept by the server: `questions.sqlite` with every question, its status and images,
  /// so that a restart keeps the history (see QuestionQueue). Created when missing. Empty: the
  /// questions live in memory only.
  std::filesystem::path data_dir;
  double event_keepalive_s = 10;  ///< an event stream sends a comment after this much silence, > 0 seconds
  /// A request's whole body must arrive within this long after its head (the connection is
  /// dropped otherwise); also the time a response may wait to be written, > 0 seconds.
  double read_timeout_s = 10;
  /// Evidence pictures (the images taken while looking until sure, boxes drawn) kept per
  /// question, the decisive one always (serve::question_verdict), >= 1.
  std::size_t max_evidence_images = 16;
  ApiOptions api;      ///< bounds of the API
  QueueOptions queue;  ///< bounds of the queue
  /// std::nullopt when valid, else the field at fault.
  Validation validate() const;
};

/// The server. See the file comment. Not copyable or movable; the destructor stops it.
class Server {
public:
  /// A server over any robot: `ask` runs a query (on the worker thread only; a session's
  /// Session::ask_function(), or a session::MemoryLink's ask()), `scene` is what the questions are
  /// parsed (once, by the API, with their asker) and the map is drawn on, `start` the robot's
  /// pose before the first question. `past` answers past-tense questions (empty: they end
  /// `no_memory`). `scene` must outlive the server. Throws InvalidArgument for invalid options or
  /// an empty `ask`, IoError for a data folder it cannot keep its database in.
  Server(const base::Scene& scene, session::AskFunction ask, execution::Pose2D start, ServerOptions options = {},
         session::PastAnswers past = {});
  ~Server();
  Server(const Server&) = delete;
  Server& operator=(const Server&) = delete;

  /// Binds and starts the HTTP threads and the worker; returns the port it listens on. Throws
  /// IoError (`bind:port`) when it cannot bind, InvalidArgument when it was started already.
  int start();
  /// Blocks until stop() was called (from another thread).
  void wait();
  /// Stops listening, ends the event streams, cancels the question being driven and joins the
  /// threads. Idempotent; called by the destructor.
  void stop();
  /// The port it listens on (0 before start()).
  int port() const noexcept;

  /// The routes without HTTP (for tests and embedding).
  const Api& api() const noexcept;
  const QuestionQueue& queue() const noexcept;
  const ServerOptions& options() const noexcept;

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Where the page's files are: `$QAVIEW_WEB_DIR` when set, else `<prefix>/share/qaview/web`
/// beside the running program (installed), else the source tree's web/ (the build tree); empty
/// when none exists. `program` is argv[0] (or empty).
std::filesystem::path default_web_dir(const std::filesystem::path& program);

}  // namespace qaview::serve
