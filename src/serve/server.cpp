#include "qaview/serve/server.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <charconv>
#include <condition_variable>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <mutex>
#include <thread>

#include <httplib.h>
#include <nlohmann/json.hpp>

#include "qaview/core/error.hpp"
#include "qaview/execution/trace.hpp"
#include "qaview/render/image.hpp"
#include "qaview/serve/question_store.hpp"
#include "qaview/session/session.hpp"
#include "serve/api_json.hpp"
#include "serve/connection_gate.hpp"

namespace qaview::serve {

Validation ServerOptions::validate() const {
  if (bind.empty()) return invalid("bind", "must name an address (e.g. 127.0.0.1)");
  if (port < 0 || port > 65535) return invalid("port", "must be in [0, 65535] (got " + std::to_string(port) + ")");
  if (http_threads < 2) return invalid("http_threads", "must be >= 2 (got " + std::to_string(http_threads) + ")");
  if (max_event_streams < 0 || max_event_streams >= http_threads)
    return invalid("max_event_streams", "must be 0 or in [1, http_threads - 1] (got " +
                                            std::to_string(max_event_streams) + " with " +
                                            std::to_string(http_threads) + " threads)");
  if (listen_backlog < 1) return invalid("listen_backlog", "must be >= 1 (got " + std::to_string(listen_backlog) + ")");
  if (max_connections < 1)
    return invalid("max_connections", "must be >= 1 (got " + std::to_string(max_connections) + ")");
  if (max_connections_per_client < 0)
    return invalid("max_connections_per_client",
                   "must be >= 0 (0: no limit; got " + std::to_string(max_connections_per_client) + ")");
  if (!(head_timeout_s > 0)) return invalid("head_timeout_s", "must be > 0");
  if (!(keep_alive_s > 0)) return invalid("keep_alive_s", "must be > 0");
  if (max_head_bytes < 1024)
    return invalid("max_head_bytes", "must be >= 1024 (got " + std::to_string(max_head_bytes) + ")");
  if (!(event_keepalive_s > 0)) return invalid("event_keepalive_s", "must be > 0");
  if (!(read_timeout_s > 0)) return invalid("read_timeout_s", "must be > 0");
  if (max_evidence_images < 1) return invalid("max_evidence_images", "must be >= 1 (got 0)");
  if (auto v = nested("api", api.validate())) return v;
  return nested("queue", queue.validate());
}

std::filesystem::path default_web_dir(const std::filesystem::path& program) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (const char* env = std::getenv("QAVIEW_WEB_DIR"); env && *env) return env;
  if (!program.empty()) {
    const fs::path bin = fs::absolute(program, ec).parent_path();
    const fs::path installed = bin.parent_path() / "share" / "qaview" / "web";
    if (fs::exists(installed / "index.html", ec)) return installed;
  }
#ifdef QAVIEW_SOURCE_WEB_DIR
  if (fs::exists(fs::path(QAVIEW_SOURCE_WEB_DIR) / "index.html", ec)) return QAVIEW_SOURCE_WEB_DIR;
#endif
  return {};
}

namespace {

/// The value of cookie `name` in a request's Cookie headers, empty when absent.
std::string cookie(const httplib::Request& req, const std::string& name) {
  const std::size_t n = req.get_header_value_count("Cookie");
  for (std::size_t i = 0; i < n; ++i) {
    const std::string all = req.get_header_value("Cookie", i);
    std::size_t at = 0;
    while (at < all.size()) {
      const std::size_t end = std::min(all.find(';', at), all.size());
      std::size_t k = all.find_first_not_of(' ', at);
      if (k < end && all.compare(k, name.size() + 1, name + "=") == 0)
        return all.substr(k + name.size() + 1, end - k - name.size() - 1);
      at = end + 1;
    }
  }
  return {};
}

ApiRequest to_api(const httplib::Request& req) {
  ApiRequest a;
  a.method = req.method == "HEAD" ? "GET" : req.method;  // httplib drops the body of a HEAD
  a.path = req.path;
  a.body = req.body;
  a.client = req.remote_addr;
  a.session = cookie(req, "qaview_session");
  if (const std::string auth = req.get_header_value("Authorization"); auth.rfind("Bearer ", 0) == 0)
    a.token = auth.substr(7);
  if (req.has_param("limit")) {
    try {
      a.limit = static_cast<std::size_t>(std::stoul(req.get_param_value("limit")));
    } catch (const std::exception&) {  // a bad limit is the default
    }
  }
  return a;
}

void to_http(const ApiResponse& a, httplib::Response& res) {
  res.status = a.status;
  res.set_content(a.body, a.content_type.c_str());
  res.set_header("Cache-Control", "no-store");
  if (a.retry_after_s > 0) res.set_header("Retry-After", std::to_string(a.retry_after_s));
  if (!a.allow.empty()) res.set_header("Allow", a.allow);
  if (!a.new_session.empty())  // a year; the page's script never reads it
    res.set_header("Set-Cookie",
                   "qaview_session=" + a.new_session + "; Path=/; Max-Age=31536000; HttpOnly; SameSite=Strict");
}

QuestionStatus final_status(execution::ExecutorStatus s) {
  if (s == execution::ExecutorStatus::Answered) return QuestionStatus::Answered;
  if (s == execution::ExecutorStatus::Cancelled) return QuestionStatus::Cancelled;
  return QuestionStatus::Failed;
}

ApiResponse error_of(int status, const std::string& message) {
  ApiResponse r;
  r.status = status;
  r.body = nlohmann::json{{"error", message}}.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  return r;
}

/// The page's files: the paths served and the file (in web_dir) and type of each.
struct PageFile {
  const char* path;
  const char* name;
  const char* type;
};
constexpr PageFile kPageFiles[] = {{"/", "index.html", "text/html; charset=utf-8"},
                                   {"/index.html", "index.html", "text/html; charset=utf-8"},
                                   {"/app.js", "app.js", "text/javascript; charset=utf-8"},
                                   {"/style.css", "style.css", "text/css; charset=utf-8"}};

const PageFile* page_file(const std::string& path) {
  for (const PageFile& f : kPageFiles)
    if (path == f.path) return &f;
  return nullptr;
}

/// One of the page's files: a regular file directly in `dir` (no symlink followed, no FIFO
/// waited for), at most 4 MiB; std::nullopt otherwise.
std::optional<std::string> read_page_file(const std::filesystem::path& dir, const char* name) {
  const int d = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (d < 0) return std::nullopt;
  const int fd = ::openat(d, name, O_RDONLY | O_NOFOLLOW | O_NONBLOCK | O_CLOEXEC);
  ::close(d);
  if (fd < 0) return std::nullopt;
  std::optional<std::string> out;
  struct stat st {};
  if (::fstat(fd, &st) == 0 && S_ISREG(st.st_mode) && st.st_size <= 4 * 1024 * 1024) {
    std::string bytes(static_cast<std::size_t>(st.st_size), '\0');
    std::size_t got = 0;
    while (got < bytes.size()) {
      const ssize_t n = ::read(fd, bytes.data() + got, bytes.size() - got);
      if (n <= 0) break;
      got += static_cast<std::size_t>(n);
    }
    if (got == bytes.size()) out = std::move(bytes);
  }
  ::close(fd);
  return out;
}

/// `Last-Event-ID`: the index of the next event to send (after the one named); a value that is
/// not a decimal event index sends them all, one beyond any stream's length sends none.
std::size_t next_event(const std::string& last) {
  if (last.empty()) return 0;
  std::size_t seen = 0;
  const auto [end, ec] = std::from_chars(last.data(), last.data() + last.size(), seen);
  if (end != last.data() + last.size() || last.front() == '-' || last.front() == '+') return 0;
  if (ec == std::errc::result_out_of_range || (ec == std::errc{} && seen == std::numeric_limits<std::size_t>::max()))
    return std::numeric_limits<std::size_t>::max();
  return ec == std::errc{} ? seen + 1 : 0;
}

/// Whether a request has a body to read (a declared length > 0, or chunked).
bool has_body(const httplib::Request& req) {
  if (req.has_header("Transfer-Encoding")) return true;
  const std::string n = req.get_header_value("Content-Length");
  return !n.empty() && n.find_first_not_of('0') != std::string::npos;
}

/// The declared body length, std::nullopt when none or not a number.
std::optional<std::uint64_t> content_length(const httplib::Request& req) {
  if (!req.has_header("Content-Length") || req.has_header("Transfer-Encoding")) return std::nullopt;
  const std::string n = req.get_header_value("Content-Length");
  std::uint64_t v = 0;
  const auto [end, ec] = std::from_chars(n.data(), n.data() + n.size(), v);
  if (ec == std::errc::result_out_of_range) return std::numeric_limits<std::uint64_t>::max();
  if (ec != std::errc{} || end != n.data() + n.size()) return std::nullopt;
  return v;
}

PngBytes png_bytes(const render::Image& image) {
  return std::make_shared<const std::vector<std::uint8_t>>(render::encode_png(image));
}

std::unique_ptr<QuestionStore> open_store(const std::filesystem::path& data_dir) {
  if (data_dir.empty()) return nullptr;
  std::error_code ec;
  std::filesystem::create_directories(data_dir, ec);
  if (ec) throw IoError(data_dir.string(), "cannot create the data folder: " + ec.message());
  return std::make_unique<QuestionStore>(data_dir / "questions.sqlite");
}

}  // namespace

struct Server::Impl {
  const base::Scene& scene;
  session::AskFunction ask;
  ServerOptions options;
  std::unique_ptr<QuestionStore> store;
  QuestionQueue queue;
  Api api;
  detail::GatedServer http;
  std::thread worker;
  int port = 0;
  bool started = false;
  std::atomic<int> streams{0};  // event streams open now
  std::mutex mutex;
  std::condition_variable stopped_cv;
  bool stopped = false;

  Impl(const base::Scene& s, session::AskFunction a, execution::Pose2D start, ServerOptions o,
       session::PastAnswers past)
      : scene(s),
        ask(std::move(a)),
        options(std::move(o)),
        store(open_store(options.data_dir)),
        queue(options.queue, store.get()),
        api(scene, queue, start, options.api, std::move(past)) {}

  void routes();
  httplib::Server::HandlerResponse before_body(const httplib::Request& req, httplib::Response& res);
  void with_body(const httplib::Request& req, httplib::Response& res, const httplib::ContentReader& read);
  void stream_events(std::uint64_t id, const httplib::Request& req, httplib::Response& res);
  void work();
  void run_one(const Question& q);
};

void Server::Impl::routes() {
  http.set_payload_max_length(options.api.max_body_bytes);
  http.set_keep_alive_timeout(static_cast<time_t>(std::max(1.0, options.keep_alive_s)));
  http.set_keep_alive_max_count(1000);  // said in the Keep-Alive header; the gate keeps them
  http.set_exception_handler([](const httplib::Request&, httplib::Response& res, std::exception_ptr) {
    res.status = 500;
    res.set_content(R"({"error": "internal error"})", "application/json");
  });
  http.set_pre_routing_handler(
      [this](const httplib::Request& req, httplib::Response& res) { return before_body(req, res); });
  http.set_post_routing_handler([](const httplib::Request&, httplib::Response& res) {
    res.set_header("X-Content-Type-Options", "nosniff");
    if (!res.has_header("Cache-Control")) res.set_header("Cache-Control", "no-store");
  });
  http.set_error_handler([](const httplib::Request&, httplib::Response& res) {
    if (!res.body.empty()) return;
    res.set_content(nlohmann::json{{"error", "HTTP " + std::to_string(res.status)}}.dump(), "application/json");
  });
  http.Get(R"(/api/questions/(\d+)/events)", [this](const httplib::Request& req, httplib::Response& res) {
    std::uint64_t id = 0;
    try {
      id = std::stoull(req.matches[1]);
    } catch (const std::exception&) {
    }
    stream_events(id, req, res);
  });
  http.Get(R"(/api/.*)",
           [this](const httplib::Request& req, httplib::Response& res) { to_http(api.handle(to_api(req)), res); });
  const auto reading = [this](const httplib::Request& req, httplib::Response& res, const httplib::ContentReader& read) {
    with_body(req, res, read);
  };
  http.Post(R"(/api/.*)", reading);
  http.Delete(R"(/api/.*)", reading);
  // The page: exactly its files (kPageFiles), each a regular file of web_dir.
  if (!options.web_dir.empty())
    http.Get(R"(/|/index\.html|/app\.js|/style\.css)", [this](const httplib::Request& req, httplib::Response& res) {
      const PageFile* f = page_file(req.path);
      const auto bytes = f ? read_page_file(options.web_dir, f->name) : std::nullopt;
      if (!bytes) return to_http(error_of(404, "no such file: " + req.path), res);
      res.set_content(*bytes, f->type);
      res.set_header("Cache-Control", "no-cache");  // the page may change with the server: ask each time
    });
}

/// Before the body is read: methods and paths that take none (405 with Allow, 404), then the
/// token and a declared length beyond the limit. A request answered here with its body unread
/// closes its connection after the answer.
httplib::Server::HandlerResponse Server::Impl::before_body(const httplib::Request& req, httplib::Response& res) {
  const bool api_path = req.path.rfind("/api/", 0) == 0;
  const bool known = req.method == "GET" || req.method == "HEAD" || req.method == "POST" || req.method == "DELETE";
  std::optional<ApiResponse> answer;
  if (api_path && !known) {
    ApiRequest head = to_api(req);
    head.body.clear();
    answer = api.handle(head);  // 405 with the methods of the path, or 404
  } else if (!api_path && (!known || req.method == "POST" || req.method == "DELETE")) {
    if (!options.web_dir.empty() && page_file(req.path)) {
      answer = error_of(405, "method not allowed; this path takes GET, HEAD");
      answer->allow = "GET, HEAD";
    } else {
      answer = error_of(404, "no such path: " + req.path);
    }
  } else if (req.method == "POST" || req.method == "DELETE") {
    answer = api.refuse_before_body(to_api(req), content_length(req));  // the rate limit and the token
  }
  if (!answer) return httplib::Server::HandlerResponse::Unhandled;
  to_http(*answer, res);
  if (has_body(req)) {
    res.set_header("Connection", "close");
    detail::GatedServer::close_after_response();
  }
  return httplib::Server::HandlerResponse::Handled;
}

/// POST and DELETE: the body read through a bound (413 as soon as it passes max_body_bytes,
/// chunked or not), then the API.
void Server::Impl::with_body(const httplib::Request& req, httplib::Response& res, const httplib::ContentReader& read) {
  ApiRequest a = to_api(req);
  a.checked_before_body = true;  // before_body() applied the rate limit and the token
  if (has_body(req)) {
    const std::size_t limit = options.api.max_body_bytes;
    bool too_long = false;
    const bool ok = read([&](const char* data, std::size_t n) {
      if (a.body.size() + n > limit) {
        too_long = true;
        return false;
      }
      a.body.append(data, n);
      return true;
    });
    if (too_long || !ok) {
      to_http(too_long
                  ? error_of(413, "the request body is longer than the " + std::to_string(limit) + " bytes allowed")
                  : error_of(400, "the request body could not be read"),
              res);
      res.set_header("Connection", "close");
      detail::GatedServer::close_after_response();
      return;
    }
  }
  to_http(api.handle(a), res);
}

void Server::Impl::stream_events(std::uint64_t id, const httplib::Request& req, httplib::Response& res) {
  if (!api.can_see(id, to_api(req))) {
    ApiResponse missing;
    missing.status = 404;
    missing.body = R"({"error": "no such question"})";
    to_http(missing, res);
    return;
  }
  // Each open stream holds an HTTP thread: beyond max_event_streams, come back later.
  const int max_streams = options.max_event_streams > 0 ? options.max_event_streams : options.http_threads / 2;
  if (++streams > max_streams) {
    --streams;
    ApiResponse busy = error_of(503, "too many event streams are open; try again later");
    busy.retry_after_s = 5;
    to_http(busy, res);
    return;
  }
  auto slot = std::shared_ptr<void>(nullptr, [this](void*) { --streams; });  // freed with the provider
  res.set_header("Cache-Control", "no-store");
  res.set_header("X-Accel-Buffering", "no");
  // A browser reconnecting sends the id of the last event it saw: go on after it.
  auto next = std::make_shared<std::size_t>(next_event(req.get_header_value("Last-Event-ID")));
  const auto keepalive = std::chrono::duration<double>(options.event_keepalive_s);
  auto last_write = std::make_shared<std::chrono::steady_clock::time_point>(std::chrono::steady_clock::now());
  res.set_chunked_content_provider("text/event-stream", [this, id, next, keepalive, last_write, slot](
                                                            std::size_t, httplib::DataSink& sink) {
    // Short waits so that stop() ends the stream promptly; httplib calls again when nothing is written.
    auto batch = queue.events_since(id, *next, std::chrono::milliseconds(500));
    std::string out;
    for (const auto& e : batch.events) out += "id: " + std::to_string((*next)++) + "\ndata: " + e + "\n\n";
    if (batch.finished) {
      const auto q = queue.get(id, false);
      out += "event: end\ndata: " +
             nlohmann::json{{"id", id}, {"status", q ? to_string(q->status) : std::string("unknown")}}.dump() + "\n\n";
    } else if (out.empty()) {
      if (std::chrono::steady_clock::now() - *last_write < keepalive) return true;
      out = ": keepalive\n\n";
    }
    if (!sink.write(out.data(), out.size())) return false;
    *last_write = std::chrono::steady_clock::now();
    if (batch.finished) sink.done();
    return true;
  });
}

void Server::Impl::run_one(const Question& q) {
  execution::Pose2D last_pose;
  const execution::EventCallback on_event = [&](const execution::ExecutorEvent& e) {
    using execution::EventKind;
    const bool new_best =
        e.kind == EventKind::Started || e.kind == EventKind::BestChanged || e.kind == EventKind::ImageCaptured;
    std::optional<visibility::ViewpointScore> best;
    if (new_best && e.viewpoint) best = e.viewpoint;
    queue.add_event(q.id, detail::event_object(e).dump(), best, e.pose);
    api.robot_at(e.pose, q.id);
    if (best) api.best_changed(best);
    last_pose = e.pose;
  };
  try {
    const execution::ExecutorResult r = ask(q.query, on_event, queue.cancel_flag());
    PngBytes image, figure;
    if (r.image) image = png_bytes(r.image->image);
    try {
      if (r.status != execution::ExecutorStatus::NotAQuestion) figure = png_bytes(execution::run_figure(scene, r));
    } catch (const std::exception&) {  // no figure for a run that scored nothing
    }
    QuestionStatus status = final_status(r.status);
    std::string reason = r.message;
    std::string outcome = execution::to_string(r.status);
    if (status == QuestionStatus::Cancelled && queue.stopped()) {  // as after a restart (QuestionQueue)
      status = QuestionStatus::Failed;
      reason = "the server stopped while the robot was driving for it";
      outcome = "server_stopped";
    }
    queue.finish(q.id, status, std::move(reason), std::move(outcome), r.final_viewpoint, image, figure,
                 r.image ? r.image->stamp : 0.0, question_verdict(r, options.max_evidence_images));
    if (!r.final_scores.ranked.empty()) api.scores_changed(r.final_scores);
  } catch (const std::exception& e) {
    queue.finish(q.id, QuestionStatus::Failed, std::string("error: ") + e.what(), "error", std::nullopt, nullptr,
                 nullptr, 0);
  }
  api.robot_at(last_pose, 0);
}

void Server::Impl::work() {
  while (auto q = queue.take()) run_one(*q);
}

Server::Server(const base::Scene& scene, session::AskFunction ask, execution::Pose2D start, ServerOptions options,
               session::PastAnswers past) {
  throw_if_invalid(options.validate(), "ServerOptions");
  if (!ask) throw InvalidArgument("ask", "must be set");
  impl_ = std::make_unique<Impl>(scene, std::move(ask), start, std::move(options), std::move(past));
  impl_->routes();
}

Server::~Server() {
  stop();
}

int Server::start() {
  Impl& m = *impl_;
  if (m.started) throw InvalidArgument("start", "the server was started already");
  detail::GateOptions g;
  g.bind = m.options.bind;
  g.port = m.options.port;
  g.backlog = m.options.listen_backlog;
  g.workers = m.options.http_threads;
  g.max_connections = static_cast<std::size_t>(m.options.max_connections);
  g.max_per_client = static_cast<std::size_t>(m.options.max_connections_per_client);
  g.head_timeout_s = m.options.head_timeout_s;
  g.body_timeout_s = m.options.read_timeout_s;
  g.write_timeout_s = m.options.read_timeout_s;
  g.keep_alive_s = m.options.keep_alive_s;
  g.max_head_bytes = m.options.max_head_bytes;
  g.max_request_bytes = m.options.max_head_bytes + 2 * m.options.api.max_body_bytes + 64 * 1024;
  m.port = m.http.bind_and_listen(g);
  m.started = true;
  m.worker = std::thread([&m] { m.work(); });
  m.http.start();
  return m.port;
}

void Server::wait() {
  std::unique_lock lock(impl_->mutex);
  impl_->stopped_cv.wait(lock, [&] { return impl_->stopped; });
}

void Server::stop() {
  if (!impl_) return;
  Impl& m = *impl_;
  {
    std::lock_guard lock(m.mutex);
    if (m.stopped) return;
    m.stopped = true;
  }
  m.queue.stop();
  if (m.started) m.http.stop_gate();
  if (m.worker.joinable()) m.worker.join();
  m.stopped_cv.notify_all();
}

int Server::port() const noexcept {
  return impl_->port;
}
const Api& Server::api() const noexcept {
  return impl_->api;
}
const QuestionQueue& Server::queue() const noexcept {
  return impl_->queue;
}
const ServerOptions& Server::options() const noexcept {
  return impl_->options;
}

}  // namespace qaview::serve
