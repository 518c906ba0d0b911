#include "qaview/serve/server.hpp"

#include <charconv>
#include <condition_variable>
#include <cstdlib>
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

namespace qaview::serve {

Validation ServerOptions::validate() const {
  if (bind.empty()) return invalid("bind", "must name an address (e.g. 127.0.0.1)");
  if (port < 0 || port > 65535) return invalid("port", "must be in [0, 65535] (got " + std::to_string(port) + ")");
  if (http_threads < 2) return invalid("http_threads", "must be >= 2 (got " + std::to_string(http_threads) + ")");
  if (listen_backlog < 1) return invalid("listen_backlog", "must be >= 1 (got " + std::to_string(listen_backlog) + ")");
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

ApiRequest to_api(const httplib::Request& req) {
  ApiRequest a;
  a.method = req.method;
  a.path = req.path;
  a.body = req.body;
  a.client = req.remote_addr;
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
}

QuestionStatus final_status(execution::ExecutorStatus s) {
  if (s == execution::ExecutorStatus::Answered) return QuestionStatus::Answered;
  if (s == execution::ExecutorStatus::Cancelled) return QuestionStatus::Cancelled;
  return QuestionStatus::Failed;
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
  httplib::Server http;
  std::thread http_thread;
  std::thread worker;
  int port = 0;
  socket_t listen_socket = INVALID_SOCKET;
  bool started = false;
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
  void stream_events(std::uint64_t id, const httplib::Request& req, httplib::Response& res);
  void work();
  void run_one(const Question& q);
};

void Server::Impl::routes() {
  http.new_task_queue = [n = options.http_threads] { return new httplib::ThreadPool(static_cast<std::size_t>(n)); };
  http.set_payload_max_length(options.api.max_body_bytes);
  const auto seconds = static_cast<time_t>(options.read_timeout_s);
  http.set_read_timeout(std::max<time_t>(1, seconds));
  http.set_tcp_nodelay(true);  // headers and body go in two writes: Nagle + delayed ACK would add 40 ms
  http.set_keep_alive_timeout(5);
  http.set_keep_alive_max_count(1000);  // pollers keep their connection (each holds a thread meanwhile)
  http.set_exception_handler([](const httplib::Request&, httplib::Response& res, std::exception_ptr) {
    res.status = 500;
    res.set_content(R"({"error": "internal error"})", "application/json");
  });
  // The listening socket, seen before bind: the default options (reuse the address) and its
  // descriptor, so that start() can widen httplib's short listen backlog.
  http.set_socket_options([this](socket_t sock) {
    int yes = 1;
    setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof(yes));
    listen_socket = sock;
  });
  http.set_post_routing_handler(
      [](const httplib::Request&, httplib::Response& res) { res.set_header("X-Content-Type-Options", "nosniff"); });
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
  const auto handler = [this](const httplib::Request& req, httplib::Response& res) {
    to_http(api.handle(to_api(req)), res);
  };
  http.Get(R"(/api/.*)", handler);
  http.Post(R"(/api/.*)", handler);
  http.Delete(R"(/api/.*)", handler);
  http.Put(R"(/api/.*)", handler);
  http.Patch(R"(/api/.*)", handler);
  // The page: static files only from web_dir (httplib refuses paths with '..').
  if (!options.web_dir.empty()) http.set_mount_point("/", options.web_dir.string());
}

void Server::Impl::stream_events(std::uint64_t id, const httplib::Request& req, httplib::Response& res) {
  if (!queue.get(id, false)) {
    ApiResponse missing;
    missing.status = 404;
    missing.body = R"({"error": "no such question"})";
    to_http(missing, res);
    return;
  }
  res.set_header("Cache-Control", "no-store");
  res.set_header("X-Accel-Buffering", "no");
  // A browser reconnecting sends the id of the last event it saw: go on after it.
  auto next = std::make_shared<std::size_t>(0);
  if (const std::string last = req.get_header_value("Last-Event-ID"); !last.empty()) {
    std::size_t seen = 0;
    const auto [end, ec] = std::from_chars(last.data(), last.data() + last.size(), seen);
    if (ec == std::errc{} && end == last.data() + last.size()) *next = seen + 1;
  }
  const auto keepalive = std::chrono::duration<double>(options.event_keepalive_s);
  auto last_write = std::make_shared<std::chrono::steady_clock::time_point>(std::chrono::steady_clock::now());
  res.set_chunked_content_provider("text/event-stream", [this, id, next, keepalive, last_write](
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
  const std::string where = m.options.bind + ":" + std::to_string(m.options.port);
  if (m.options.port == 0) {
    m.port = m.http.bind_to_any_port(m.options.bind);
    if (m.port <= 0) throw IoError(where, "cannot bind (no free port on that address?)");
  } else {
    if (!m.http.bind_to_port(m.options.bind, m.options.port))
      throw IoError(where, "cannot bind (address in use, or not an address of this host)");
    m.port = m.options.port;
  }
  // httplib listens with a backlog of 5: a burst of connections would wait for SYN retries (1 s).
  if (m.listen_socket != INVALID_SOCKET) ::listen(m.listen_socket, m.options.listen_backlog);
  m.started = true;
  m.worker = std::thread([&m] { m.work(); });
  m.http_thread = std::thread([&m] { m.http.listen_after_bind(); });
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
  if (m.started) m.http.stop();
  if (m.http_thread.joinable()) m.http_thread.join();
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
