// qaview-ask: answer a question by driving the simulated robot in the world's ground truth.
//
//   qaview-ask --world W.yaml [--truth TRUTH.bt] [--truth-json TRUTH.json] [--start X,Y,THETA] [--seed N]
//              [--detector noisy|exact|none] [--depth WxH@HZ] [--real-time] "QUESTION" --image ANSWER.png
//              [--images DIR] [--trace TRACE.json] [--png FIGURE.png] [--progress]
//
// With a detector (the default: the simulated one with its noise model), the robot looks until
// sure and the first line on stdout is the answer: "Yes: ...", "No: ..." or "Cannot tell ...".
// --image is the decisive image with the detection drawn, --images DIR every evidence image
// (DIR/evidence-01.png, ...). With --detector none, the image of v* is the answer (the paper).
// --depth sets the simulated depth camera's size and rate (default 160x120@2; a real camera's is
// 640x480@30), --real-time paces the simulated world by the wall time the loop spends, so that a
// loop slower than its camera drops frames as on a real robot (not deterministic).
//
// Exit codes: 0 = answered (yes or no, or without a detector the image of v*; --image written),
// 1 = error (nothing written), 2 = bad usage, 3 = not a question one viewpoint can answer
// (nothing written), 4 = not answered: cannot tell (no reachable viewpoint adds mass, a closed
// door, the look budget), nothing visible, unreachable, a budget ran out, cancelled, the camera
// or the detector failed (the reason on stderr; --trace, --png and --images are written,
// --image is not).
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

/// DIR/evidence-01.png, ... (1-based, as the answer line counts images).
std::filesystem::path evidence_path(const std::string& dir, std::size_t i) {
  std::string name = std::to_string(i + 1);
  if (name.size() < 2) name.insert(0, 2 - name.size(), '0');
  return std::filesystem::path(dir) / ("evidence-" + name + ".png");
}

/// The answer image: the decisive evidence image with its detections, or the image of v*.
render::Image decisive_figure(const execution::ExecutorResult& r) {
  const auto& v = r.verdict;
  if (v.decisive >= 0) return execution::evidence_figure(v.evidence[static_cast<std::size_t>(v.decisive)]);
  return r.image->image;
}

int ask_main(int argc, char** argv) {
  po::options_description options(
      "qaview-ask: answer a question by driving the simulated robot in the world's ground truth\n"
      "  qaview-ask --world W.yaml [--truth T.bt] [--truth-json T.json] [--start X,Y,THETA] [--seed N]\n"
      "             [--detector noisy|exact|none] [--depth WxH@HZ] [--real-time] \"QUESTION\"\n"
      "             --image ANSWER.png [--images DIR] [--trace TRACE.json] [--png FIGURE.png] [--progress]\nOptions");
  tools::SimulatedRobotOptions robot_options;
  std::string question, asker, image, images, trace, png, depth;
  double max_time = 0;
  bool progress = false, real_time = false;
  options.add_options()("help,h", "show this help");
  robot_options.add(options);
  // clang-format off
  options.add_options()
      ("asker", po::value(&asker), "who asks (a person of the knowledge base), for 'my office'")
      ("max-time", po::value(&max_time), "time budget in simulated seconds (default 900)")
      ("depth", po::value(&depth), "the depth camera's size and rate WIDTHxHEIGHT@HZ, e.g. 640x480@30 (default 160x120@2)")
      ("real-time", po::bool_switch(&real_time),
       "pace the simulated world by the wall time the robot's loop spends: a loop slower than its camera "
       "drops frames, as on a real robot (the run then depends on the machine)")
      ("question", po::value(&question)->required(), "the question (positional)")
      ("image", po::value(&image)->required(), "the answer: the decisive image with its detection drawn (PNG)")
      ("images", po::value(&images), "a folder for every evidence image, detections drawn (evidence-01.png, ...)")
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
  std::optional<tools::DepthStream> stream;
  if (vm.count("depth")) stream = tools::parse_depth_stream(depth, "depth");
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
      set.add(image, [&](const std::filesystem::path& p) { render::write_png(p, decisive_figure(*r)); }, {".png"});
    if (r && !images.empty())
      for (std::size_t i = 0; i < r->verdict.evidence.size(); ++i)
        set.add(evidence_path(images, i),
                [&, i](const std::filesystem::path& p) {
                  render::write_png(p, execution::evidence_figure(r->verdict.evidence[i]));
                },
                {".png"});
    set.add(trace, [&](const std::filesystem::path& p) { write_text_file(p, execution::to_json(*r)); }, {".json"});
    set.add(png,
            [&](const std::filesystem::path& p) { render::write_png(p, execution::run_figure(robot->scene(), *r)); },
            {".png"});
    return set;
  };
  if (!images.empty() && std::filesystem::exists(images) && !std::filesystem::is_directory(images))
    throw po::validation_error(po::validation_error::invalid_option_value, "images", images);
  outputs(true).check();

  robot_options.add_simulation(o);
  if (stream) {
    o.simulation->depth.width = stream->width;
    o.simulation->depth.height = stream->height;
    o.simulation->depth_rate_hz = stream->hz;
  }
  o.simulation->real_time = real_time;
  robot.emplace(session::Session::simulated(in, o, report));
  r.emplace(robot->ask(base::Query::ask(question, asker),
                       show_events ? execution::EventCallback(print_event) : execution::EventCallback{},
                       report.cancel));
  if (r->status == execution::ExecutorStatus::NotAQuestion) {
    std::cerr << "qaview-ask: " << r->message << " (nothing written)\n";
    return tools::kNotAQuestion;
  }
  std::cout << execution::to_text(*r);
  if (const sim::Simulation* sim = robot->simulation(); sim && sim->frames_dropped() > 0)
    std::cout << "depth camera: " << sim->frames_dropped() << " of " << sim->frames_rendered()
              << " frames lost from its full queue (not polled in time)\n";
  if (!images.empty()) std::filesystem::create_directories(images);
  outputs(r->answered() && r->image).commit();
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
