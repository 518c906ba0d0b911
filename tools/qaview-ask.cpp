// qaview-ask: answer a question by driving the simulated robot in the world's ground truth.
//
//   qaview-ask --world W.yaml [--truth TRUTH.bt] [--truth-json TRUTH.json] [--start X,Y,THETA] [--seed N]
//              "QUESTION" --image ANSWER.png [--trace TRACE.json] [--png FIGURE.png] [--progress]
//
// Exit codes: 0 = answered (the image written), 1 = error (nothing written), 2 = bad usage,
// 3 = not a question one viewpoint can answer (nothing written), 4 = a question the robot could
// not answer (nothing visible, unreachable, a budget ran out, cancelled, the camera failed: the
// reason on stderr; --trace and --png are written, --image is not).
#include <iostream>
#include <optional>
#include <string>

#include "qaview/core/atomic_file.hpp"
#include "qaview/core/output_set.hpp"
#include "qaview/execution/trace.hpp"
#include "qaview/render/image.hpp"
#include "qaview/session/session.hpp"
#include "simulated_robot_options.hpp"
#include "tool_support.hpp"

namespace po = boost::program_options;
using namespace qaview;

namespace {

/// One line per event a person watching the robot cares about (frames are only counted).
void print_event(const execution::ExecutorEvent& e) {
  using execution::EventKind;
  if (e.kind == EventKind::FrameIntegrated || e.kind == EventKind::Moved) return;
  std::cerr << "qaview-ask: t = " << e.time << " s at (" << e.pose.x << ", " << e.pose.y
            << "): " << execution::to_string(e.kind);
  if (e.viewpoint) std::cerr << " viewpoint " << e.viewpoint->viewpoint_id << " score " << e.viewpoint->score;
  if (!e.message.empty()) std::cerr << ": " << e.message;
  std::cerr << "\n";
}

int ask_main(int argc, char** argv) {
  po::options_description options(
      "qaview-ask: answer a question by driving the simulated robot in the world's ground truth\n"
      "  qaview-ask --world W.yaml [--truth T.bt] [--truth-json T.json] [--start X,Y,THETA] [--seed N]\n"
      "             \"QUESTION\" --image ANSWER.png [--trace TRACE.json] [--png FIGURE.png] [--progress]\nOptions");
  tools::SimulatedRobotOptions robot_options;
  std::string question, asker, image, trace, png;
  double max_time = 0;
  bool progress = false;
  options.add_options()("help,h", "show this help");
  robot_options.add(options);
  // clang-format off
  options.add_options()
      ("asker", po::value(&asker), "who asks (a person of the knowledge base), for 'my office'")
      ("max-time", po::value(&max_time), "time budget in simulated seconds (default 900)")
      ("question", po::value(&question)->required(), "the question (positional)")
      ("image", po::value(&image)->required(), "the answer: the camera image at v* (PNG)")
      ("trace", po::value(&trace), "the run as JSON: status, descriptor, final viewpoint, steps, timing")
      ("png", po::value(&png), "the paper's Fig. 4 for the run: scores, path, discoveries, v*'s view, the image")
      ("progress", po::bool_switch(&progress), "show progress and the robot's events on stderr");
  // clang-format on
  po::positional_options_description positional;
  positional.add("question", 1);
  po::variables_map vm;
  if (!tools::parse_command_line(argc, argv, options, vm, &positional)) return tools::kOk;

  const session::SimulatedSources in = robot_options.sources();
  session::SessionOptions o = robot_options.session_options();
  if (vm.count("max-time")) o.executor.max_time_s = max_time;
  const Progress report = tools::tool_progress(progress);
  const bool show_events = tools::progress_wanted(progress);

  // The outputs are checked against the inputs and the output policy before any work; the image
  // is written only when the question was answered.
  std::optional<session::Session> robot;
  std::optional<execution::ExecutorResult> r;
  const std::vector<std::filesystem::path> inputs = tools::session_inputs(in);
  const auto outputs = [&](bool with_image) {
    OutputSet set;
    set.add_inputs(inputs);
    if (with_image)
      set.add(image, [&](const std::filesystem::path& p) { render::write_png(p, r->image->image); }, {".png"});
    set.add(trace, [&](const std::filesystem::path& p) { write_text_file(p, execution::to_json(*r)); }, {".json"});
    set.add(png,
            [&](const std::filesystem::path& p) { render::write_png(p, execution::run_figure(robot->scene(), *r)); },
            {".png"});
    return set;
  };
  outputs(true).check();

  robot_options.add_simulation(o);
  robot.emplace(session::Session::simulated(in, o, report));
  r.emplace(robot->ask(base::Query::ask(question, asker),
                       show_events ? execution::EventCallback(print_event) : execution::EventCallback{},
                       report.cancel));
  if (r->status == execution::ExecutorStatus::NotAQuestion) {
    std::cerr << "qaview-ask: " << r->message << " (nothing written)\n";
    return tools::kNotAQuestion;
  }
  std::cout << execution::to_text(*r);
  outputs(r->answered()).commit();
  if (!r->answered()) {
    std::cerr << "qaview-ask: not answered (" << execution::to_string(r->status) << "): " << r->message
              << " (no image written)\n";
    return tools::kNotAnswered;
  }
  return tools::kOk;
}

}  // namespace

int main(int argc, char** argv) {
  return tools::run("qaview-ask", [&] { return ask_main(argc, argv); });
}
