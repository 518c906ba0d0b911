// qaview-serve: a web page and JSON API for asking the robot questions (the paper's Fig. 1 a, d).
//
//   qaview-serve --world W.yaml [--data DIR] [--truth T.bt] [--truth-labels T.labels] [--truth-json T.json]
//                [--start X,Y,THETA] [--seed N]
//                [--bind 127.0.0.1] [--port 8080] [--web DIR] [--max-queue N] [--threads N]
//                [--token-file F] [--rate N] [--memory MEM.sqlite]
//
// Drives the simulated robot in the world's ground truth (truth.bt beside world.yaml). Prints
// the address it listens on ("qaview-serve: listening on http://127.0.0.1:PORT/") once ready;
// --port 0 picks a free port. Stops on SIGINT / SIGTERM. Exit codes: 0 = stopped, 1 = error
// (cannot load the world, open the data folder or bind), 2 = bad usage.
#include <cctype>
#include <csignal>
#include <fstream>
#include <iostream>
#include <optional>
#include <string>
#include <thread>

#include "qaview/core/error.hpp"
#include "qaview/core/output_set.hpp"
#include "qaview/serve/server.hpp"
#include "qaview/session/memory_link.hpp"
#include "qaview/session/session.hpp"
#include "simulated_robot_options.hpp"
#include "tool_support.hpp"

namespace po = boost::program_options;
using namespace qaview;

namespace {

int serve_main(int argc, char** argv) {
  po::options_description options(
      "qaview-serve: ask the robot from a web page (JSON API + page, the simulated robot in the world's truth)\n"
      "  qaview-serve --world W.yaml [--bind 127.0.0.1] [--port 8080] [--web DIR]\nOptions");
  tools::SimulatedRobotOptions robot_options;
  std::string bind, web, memory, data, token_file;
  int port = 8080, threads = 64;
  double rate = 20;
  std::size_t max_queue = 16;
  // clang-format off
  options.add_options()("help,h", "show this help");
  robot_options.add(options);
  options.add_options()
      ("bind", po::value(&bind)->default_value("127.0.0.1"), "address to listen on (loopback by default)")
      ("port", po::value(&port)->default_value(8080), "TCP port; 0 = any free port (printed)")
      ("web", po::value(&web), "folder of the page (default: share/qaview/web, or the source tree's web/)")
      ("data", po::value(&data), "folder for questions.sqlite: every question, its status and images survive a restart (default: memory only)")
      ("max-queue", po::value(&max_queue)->default_value(16), "questions waiting at most; more get 503")
      ("threads", po::value(&threads)->default_value(64), "HTTP threads (each open event stream holds one)")
      ("token-file", po::value(&token_file), "submitting and cancelling need the token in this file's first line")
      ("rate", po::value(&rate)->default_value(20), "submissions and cancellations a client may make a minute; 0 = no limit")
      ("memory", po::value(&memory), "an image memory (MEM.sqlite, created when missing): every question's drive is recorded into it, past-tense questions are answered from it");
  // clang-format on
  po::variables_map vm;
  if (!tools::parse_command_line(argc, argv, options, vm)) return tools::kOk;

  serve::ServerOptions so;
  so.bind = bind;
  so.port = port;
  so.http_threads = threads;
  so.queue.max_waiting = max_queue;
  so.queue.max_kept = std::max<std::size_t>(so.queue.max_kept, max_queue + 1);
  so.data_dir = data;
  so.api.rate_per_minute = rate;
  if (!token_file.empty()) {
    std::ifstream in(token_file);
    if (!in || !std::getline(in, so.api.token)) throw IoError(token_file, "cannot read the token");
    while (!so.api.token.empty() && std::isspace(static_cast<unsigned char>(so.api.token.back())))
      so.api.token.pop_back();
    if (so.api.token.empty()) throw FormatError(token_file, "line 1", "the token is empty");
  }
  so.web_dir = web.empty() ? serve::default_web_dir(argv[0]) : std::filesystem::path(web);
  // Bad values are usage errors, found before the world is loaded.
  tools::throw_if_invalid_option(so.validate(),
                                 {{"port", "port"},
                                  {"bind", "bind"},
                                  {"http_threads", "threads"},
                                  {"queue.max_waiting", "max-queue"},
                                  {"api.rate_per_minute", "rate"}},
                                 "ServerOptions");
  if (so.web_dir.empty()) std::cerr << "qaview-serve: no web/ folder found: serving the API only\n";

  // SIGINT / SIGTERM are waited for on a thread of their own, which stops the server.
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);

  const session::SimulatedSources in = robot_options.sources();
  session::SessionOptions o = robot_options.session_options();
  robot_options.add_simulation(o);
  if (!memory.empty()) {
    OutputSet planned;  // the memory is written: it must not be one of the inputs
    planned.add_inputs(tools::session_inputs(in));
    planned.add(memory, [](const std::filesystem::path&) {}, {".sqlite", ".db"});
    planned.check();
  }
  std::cerr << "qaview-serve: loading " << robot_options.world << " and its ground truth ...\n";
  session::Session robot = session::Session::simulated(in, o, tools::tool_progress(false));
  std::optional<session::MemoryLink> link;
  if (!memory.empty()) {
    std::cerr << "qaview-serve: opening the memory " << memory << " and indexing the viewpoints for recall ...\n";
    link.emplace(robot, memory, memory::RecorderOptions{}, true, tools::tool_progress(false));
  }
  serve::Server server(robot.scene(), link ? link->ask() : robot.ask_function(), robot.robot().navigator.pose(), so,
                       link ? link->past() : session::PastAnswers{});
  const int bound = server.start();
  std::cout << "qaview-serve: listening on http://" << bind << ":" << bound << "/" << std::endl;
  std::thread waiter([&] {
    int sig = 0;
    sigwait(&signals, &sig);
    server.stop();
  });
  server.wait();
  waiter.join();
  std::cerr << "qaview-serve: stopped\n";
  return tools::kOk;
}

}  // namespace

int main(int argc, char** argv) {
  return tools::run("qaview-serve", [&] { return serve_main(argc, argv); });
}
