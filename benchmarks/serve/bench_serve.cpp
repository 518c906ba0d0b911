// The server under the issue's load: status requests while 200 clients hold event streams and
// poll (every --interval-ms) and 50 questions are submitted to a robot that answers in
// milliseconds (the scripted robot of the serve tests), against the same requests from one
// client on an idle server in the same run (the baseline, every 10 ms for 2 s). The default
// interval, 250 ms, is 8 to 12 times the rate at which the page polls (web/app.js).
// Then the slow-connection case: one well-behaved client's requests (each on a new connection)
// on an idle server, and while --slow N (300) connections from ten loopback addresses are open,
// half of them idle and half sending their request head a header at a time (target: each
// answered within 1 s).
// Run: <build>/benchmarks/serve/bench_serve [--clients N] [--questions N] [--interval-ms N] [--slow N] [--json
// OUT.json] Reference result: reference.json beside this file; figures in README.md.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "bench_support.hpp"
#include "building_generator.hpp"
#include "load_clients.hpp"
#include "qaview/base/scene.hpp"
#include "qaview/serve/server.hpp"
#include "scripted_robot.hpp"

using namespace qaview;
using nlohmann::json;
namespace fs = std::filesystem;

namespace {

json figures_json(const test::LoadFigures& f, double seconds) {
  return {{"requests", f.requests},
          {"requests_per_s", f.requests / seconds},
          {"lost", f.lost},
          {"bad", f.bad},
          {"p50_ms", f.quantile(0.5)},
          {"p95_ms", f.quantile(0.95)},
          {"p99_ms", f.quantile(0.99)},
          {"max_ms", f.quantile(1.0)},
          {"streams", f.streams},
          {"streams_ended", f.streams_ended},
          {"events", f.events}};
}

std::uint64_t submit(httplib::Client& c) {
  const auto r = c.Post("/api/questions", R"({"text": "Is there anyone in the robotics lab?"})", "application/json");
  if (!r || r->status != 202) throw std::runtime_error("submission refused");
  return json::parse(r->body)["id"].get<std::uint64_t>();
}

/// A TCP connection to 127.0.0.1:port from loopback address `from`; -1 on failure.
int connect_from(int port, const std::string& from) {
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in local{};
  local.sin_family = AF_INET;
  inet_pton(AF_INET, from.c_str(), &local.sin_addr);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<std::uint16_t>(port));
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (fd < 0 || bind(fd, reinterpret_cast<sockaddr*>(&local), sizeof local) != 0 ||
      connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
    if (fd >= 0) close(fd);
    return -1;
  }
  return fd;
}

/// `n` requests of GET /api/robot, each on a new connection: their times, milliseconds, sorted
/// (a failed one counts as 10 s).
std::vector<double> fresh_requests(int port, int n) {
  std::vector<double> ms;
  for (int i = 0; i < n; ++i) {
    Stopwatch watch;
    httplib::Client c("127.0.0.1", port);
    c.set_read_timeout(10, 0);
    c.set_keep_alive(false);
    const auto r = c.Get("/api/robot");
    ms.push_back(r && r->status == 200 ? 1000 * watch.seconds() : 10000);
  }
  std::sort(ms.begin(), ms.end());
  return ms;
}

json slow_json(const std::vector<double>& ms) {
  return {{"requests", ms.size()},
          {"p50_ms", ms[ms.size() / 2]},
          {"p99_ms", ms[std::min(ms.size() - 1, ms.size() * 99 / 100)]},
          {"max_ms", ms.back()}};
}

}  // namespace

int main(int argc, char** argv) {
  int clients = 200, questions = 50, interval_ms = 250, slow = 300;
  std::string json_path;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--clients") && i + 1 < argc)
      clients = std::max(1, std::atoi(argv[++i]));
    else if (!std::strcmp(argv[i], "--questions") && i + 1 < argc)
      questions = std::max(1, std::atoi(argv[++i]));
    else if (!std::strcmp(argv[i], "--interval-ms") && i + 1 < argc)
      interval_ms = std::max(1, std::atoi(argv[++i]));
    else if (!std::strcmp(argv[i], "--slow") && i + 1 < argc)
      slow = std::max(0, std::atoi(argv[++i]));
    else if (!std::strcmp(argv[i], "--json") && i + 1 < argc)
      json_path = argv[++i];
    else {
      std::fprintf(stderr,
                   "usage: bench_serve [--clients N] [--questions N] [--interval-ms N] [--slow N] [--json OUT.json]\n");
      return 2;
    }
  }
  const fs::path tmp = fs::temp_directory_path() / ("qaview-bench-serve-" + std::to_string(::getpid()));
  fs::create_directories(tmp);
  const fs::path data = QAVIEW_EXAMPLE_DATA_DIR;
  const auto tables = world::read_knowledge_base_csv(data / "people.csv", data / "locations.csv", data / "targets.csv");
  examples::write_building(examples::generate_building(tables), tmp / "building");
  base::SceneSources in;
  in.world = tmp / "building" / "world.yaml";
  const base::Scene scene = base::load_scene(in);

  test::ScriptedRobot robot;
  robot.step = std::chrono::milliseconds(5);
  serve::ServerOptions o;
  o.port = 0;
  o.http_threads = clients + 64;  // a thread per stream; pollers wait at the gate between requests
  o.max_event_streams = clients;
  o.max_connections_per_client = 0;  // every client is 127.0.0.1
  o.api.rate_per_minute = 0;
  o.queue.max_waiting = static_cast<std::size_t>(questions);
  o.data_dir = tmp / "data";
  serve::Server server(scene, std::ref(robot), execution::Pose2D{1, 1, 0}, o);
  const int port = server.start();
  httplib::Client c("127.0.0.1", port);
  c.set_read_timeout(30, 0);
  c.set_default_headers(test::session_headers());
  const std::uint64_t first = submit(c);
  while (!server.queue().get(first) || !is_final(server.queue().get(first)->status))
    std::this_thread::sleep_for(std::chrono::milliseconds(10));

  // Baseline: one client on the idle server, the same requests every 10 ms for 2 s.
  Stopwatch baseline_watch;
  test::LoadClients one(port, 1, std::chrono::milliseconds(10), [&](int) { return first; });
  std::this_thread::sleep_for(std::chrono::seconds(2));
  const test::LoadFigures baseline = one.stop();
  const double baseline_s = baseline_watch.seconds();

  // The load: every client follows one of the questions, submitted 20 ms apart.
  std::mutex mutex;
  std::vector<std::uint64_t> ids;
  const double cpu0 = bench::cpu_now();
  Stopwatch load_watch;
  test::LoadClients load(port, clients, std::chrono::milliseconds(interval_ms),
                         [&](int k) -> std::optional<std::uint64_t> {
                           std::lock_guard lock(mutex);
                           if (ids.empty()) return std::nullopt;
                           return ids[static_cast<std::size_t>(k) % ids.size()];
                         });
  for (int i = 0; i < questions; ++i) {
    const auto id = submit(c);
    std::lock_guard lock(mutex);
    ids.push_back(id);
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  int answered = 0;
  for (const auto id : ids) {
    while (!is_final(server.queue().get(id)->status)) std::this_thread::sleep_for(std::chrono::milliseconds(10));
    answered += server.queue().get(id)->status == serve::QuestionStatus::Answered;
  }
  std::this_thread::sleep_for(std::chrono::seconds(2));  // the streams of the last ones end, polling goes on
  const test::LoadFigures loaded = load.stop();
  const double load_s = load_watch.seconds();
  const double cpu_s = bench::cpu_now() - cpu0;
  server.stop();

  // Slow and idle connections against a server with the default options.
  serve::ServerOptions so;
  so.port = 0;
  serve::Server slow_server(scene, std::ref(robot), execution::Pose2D{1, 1, 0}, so);
  const int slow_port = slow_server.start();
  const auto slow_baseline = fresh_requests(slow_port, 50);
  std::vector<int> held;
  for (int i = 0; i < slow; ++i) {
    const int fd = connect_from(slow_port, "127.0.0." + std::to_string(2 + i % 10));
    if (fd < 0) continue;
    if (i % 2) {
      const char head[] = "GET /api/robot HTTP/1.1\r\nHost: x\r\n";
      [[maybe_unused]] const auto n = ::send(fd, head, sizeof head - 1, MSG_NOSIGNAL);
    }
    held.push_back(fd);
  }
  const auto slowed = fresh_requests(slow_port, 50);
  for (const int fd : held) close(fd);
  slow_server.stop();

  const double p99 = loaded.quantile(0.99);
  json out;
  out["machine"] = {{"cores", std::thread::hardware_concurrency()}, {"load_average", bench::load_average()}};
  out["settings"] = {{"clients", clients}, {"questions", questions}, {"interval_ms", interval_ms}};
  out["baseline"] = figures_json(baseline, baseline_s);
  out["loaded"] = figures_json(loaded, load_s);
  out["loaded"]["wall_s"] = load_s;
  out["loaded"]["cpu_s"] = cpu_s;
  out["questions_answered"] = answered;
  out["p99_ratio_to_baseline"] = baseline.quantile(0.99) > 0 ? p99 / baseline.quantile(0.99) : 0;
  out["target_p99_ms"] = 50;
  out["target_met"] = p99 <= 50 && loaded.lost == 0 && answered == questions;
  out["slow"] = {{"connections", held.size()},
                 {"baseline", slow_json(slow_baseline)},
                 {"with_slow_connections", slow_json(slowed)},
                 {"max_ratio_to_baseline", slow_baseline.back() > 0 ? slowed.back() / slow_baseline.back() : 0},
                 {"target_max_ms", 1000},
                 {"target_met", slowed.back() <= 1000}};
  out["peak_rss_mb"] = bench::peak_rss_mb();
  std::printf("baseline (1 client, idle server): %d status requests, p50 %.2f ms, p99 %.2f ms\n", baseline.requests,
              baseline.quantile(0.5), baseline.quantile(0.99));
  std::printf(
      "load (%d clients holding streams and polling every %d ms, %d questions): %d status requests in %.1f s "
      "(%.0f/s), p50 %.2f ms, p95 %.2f ms, p99 %.2f ms (%.1fx the baseline), max %.1f ms; lost %d, bad %d; "
      "streams %d, ended %d; answered %d/%d; CPU %.1f s; peak RSS %.0f MB; load average %.2f\n",
      clients, interval_ms, questions, loaded.requests, load_s, loaded.requests / load_s, loaded.quantile(0.5),
      loaded.quantile(0.95), p99, out["p99_ratio_to_baseline"].get<double>(), loaded.quantile(1.0), loaded.lost,
      loaded.bad, loaded.streams, loaded.streams_ended, answered, questions, cpu_s, bench::peak_rss_mb(),
      bench::load_average());
  std::printf("target p99 <= 50 ms, nothing lost, all answered: %s\n",
              out["target_met"].get<bool>() ? "met" : "NOT met");
  std::printf(
      "slow connections: a new connection's GET /api/robot on the idle server p50 %.2f ms, max %.2f ms; with %zu "
      "slow or idle connections open p50 %.2f ms, max %.2f ms (%.1fx the baseline's max); target max <= 1000 ms: "
      "%s\n",
      slow_baseline[slow_baseline.size() / 2], slow_baseline.back(), held.size(), slowed[slowed.size() / 2],
      slowed.back(), out["slow"]["max_ratio_to_baseline"].get<double>(),
      out["slow"]["target_met"].get<bool>() ? "met" : "NOT met");
  if (!json_path.empty()) std::ofstream(json_path) << out.dump(1) << "\n";
  std::error_code ec;
  fs::remove_all(tmp, ec);
  return 0;
}
