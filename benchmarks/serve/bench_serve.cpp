// The server under the issue's load: status requests while 200 clients hold event streams and
// poll (every --interval-ms) and 50 questions are submitted to a robot that answers in
// milliseconds (the scripted robot of the serve tests), against the same requests from one
// client on an idle server in the same run (the baseline, every 10 ms for 2 s). The default
// interval, 250 ms, is 8 to 12 times the rate at which the page polls (web/app.js).
// Run: <build>/benchmarks/serve/bench_serve [--clients N] [--questions N] [--interval-ms N] [--json OUT.json]
// Reference result: reference.json beside this file; figures in README.md.
#include <unistd.h>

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

}  // namespace

int main(int argc, char** argv) {
  int clients = 200, questions = 50, interval_ms = 250;
  std::string json_path;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--clients") && i + 1 < argc)
      clients = std::max(1, std::atoi(argv[++i]));
    else if (!std::strcmp(argv[i], "--questions") && i + 1 < argc)
      questions = std::max(1, std::atoi(argv[++i]));
    else if (!std::strcmp(argv[i], "--interval-ms") && i + 1 < argc)
      interval_ms = std::max(1, std::atoi(argv[++i]));
    else if (!std::strcmp(argv[i], "--json") && i + 1 < argc)
      json_path = argv[++i];
    else {
      std::fprintf(stderr, "usage: bench_serve [--clients N] [--questions N] [--interval-ms N] [--json OUT.json]\n");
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
  o.http_threads = 2 * clients + 64;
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
  if (!json_path.empty()) std::ofstream(json_path) << out.dump(1) << "\n";
  std::error_code ec;
  fs::remove_all(tmp, ec);
  return 0;
}
