// qaview-recall: answer a past-tense question from the robot's image memory — the stored image
// of the visited viewpoint that sees the location best on the latest M3D, without driving; with
// a detector (the simulated one over the world's truth, by default) the stored images are
// checked and the answer is a verdict: yes (when that image was taken), no or cannot tell.
//
//   qaview-recall --world W.yaml --memory MEM.sqlite "QUESTION" --image OUT.png [--at TIME]
//                 [--json OUT.json] [--png FIGURE.png] [--seed N] [--no-would-go]
//                 [--detector noisy|exact|none] [--truth T.bt] [--truth-labels T.labels]
//
// Exit codes: 0 = answered (yes or no, or without a verdict the stored image; the image written),
// 1 = error (nothing written; also a missing truth with a detector: --detector none needs none),
// 2 = bad usage, 3 = not a question one viewpoint can answer, 4 = no answer in memory (empty, no
// visited viewpoint sees the location, or the stored images cannot tell: --json and --png are
// written, --image is not; an empty memory writes no --png either). A malformed --at is bad
// usage (2), one in the future an error (1).
#include <iostream>
#include <string>

#include "qaview/core/atomic_file.hpp"
#include "qaview/core/output_set.hpp"
#include "qaview/memory/recall.hpp"
#include "qaview/render/image.hpp"
#include "qaview/session/session.hpp"
#include "simulated_robot_options.hpp"
#include "tool_support.hpp"

namespace po = boost::program_options;
using namespace qaview;

namespace {

int recall_main(int argc, char** argv) {
  po::options_description options(
      "qaview-recall: answer a past-tense question from the robot's image memory\n"
      "  qaview-recall --world W.yaml --memory MEM.sqlite \"QUESTION\" --image OUT.png [--at TIME]\n"
      "                [--json OUT.json] [--png FIGURE.png] [--seed N] [--no-would-go]\n"
      "                [--detector noisy|exact|none] [--truth T.bt] [--truth-labels T.labels]\nOptions");
  std::string world, memory_path, question, asker, at, image, json, png, detector, truth, truth_labels;
  tools::Seed seed{1};
  bool progress = false, no_would_go = false;
  // clang-format off
  options.add_options()("help,h", "show this help")
      ("world", po::value(&world)->required(), "the world manifest (world.yaml) the memory was recorded in")
      ("memory", po::value(&memory_path)->required(), "the image memory (qaview-patrol, a robot's recorder)")
      ("question", po::value(&question)->required(), "the question (positional)")
      ("at", po::value(&at), "answer as of this time: ISO 8601 (2026-12-16T09:30:00Z) or UNIX seconds")
      ("asker", po::value(&asker), "who asks (a person of the knowledge base), for 'my office'")
      ("seed", po::value(&seed)->default_value(tools::Seed{1}, "1"), "seed of the prior and topological map (as when recorded)")
      ("image", po::value(&image)->required(), "the answer: the stored image of the best visited viewpoint (PNG)")
      ("json", po::value(&json), "the answer as JSON: status, descriptor, viewpoint, time, image, would_go")
      ("png", po::value(&png), "the paper's Fig. 6: path, visited viewpoints by score, the chosen view, the image")
      ("no-would-go", po::bool_switch(&no_would_go), "skip scoring every viewpoint for where the robot would drive now")
      ("detector", po::value(&detector)->default_value("noisy"),
       "what the stored images are checked with: 'noisy' (the simulated detector over the world's truth: recall "
       "0.9, 2 % false positives per image; the answer is yes / no / cannot tell), 'exact' (noise-free) or 'none' "
       "(the stored image is the answer, as in the paper; needs no truth)")
      ("truth", po::value(&truth), "the true OctoMap the images were recorded in (default: truth.bt beside the world)")
      ("truth-labels", po::value(&truth_labels), "its labels (default: those truth.json names, else the .labels beside it)")
      ("progress", po::bool_switch(&progress), "show progress on stderr");
  // clang-format on
  po::positional_options_description positional;
  positional.add("question", 1);
  po::variables_map vm;
  if (!tools::parse_command_line(argc, argv, options, vm, &positional)) return tools::kOk;
  memory::RecallOptions ro;
  ro.would_go = !no_would_go;
  if (vm.count("at")) {
    try {
      ro.at = memory::parse_time(at, "at");
    } catch (const InvalidArgument&) {  // a malformed time is bad usage; one in the future an error
      throw po::validation_error(po::validation_error::invalid_option_value, "at", at);
    }
  }
  const Progress report = tools::tool_progress(progress);

  session::SimulatedSources sources;
  base::SceneSources& in = sources.scene;
  in.world = world;
  sources.truth = truth;
  sources.labels = truth_labels;
  const std::filesystem::path m3d(memory_path + ".m3d.bt");
  if (std::filesystem::exists(m3d)) in.octomap = m3d;  // the robot's latest M3D
  session::SessionOptions session_options;
  base::SceneOptions& so = session_options.scene;
  so.prior.seed = seed.value;
  so.topomap.gibbs.seed = seed.value;
  session_options.detector = tools::detector_options(detector, seed.value);
  // The outputs are checked against the inputs and the output policy before any work.
  const auto check_outputs = [&](OutputSet& outputs) {
    outputs.add_inputs(session_options.detector ? tools::session_inputs(sources) : base::scene_files(in));
    outputs.add_inputs({memory_path, m3d});
  };
  {
    OutputSet planned;
    check_outputs(planned);
    for (const auto& [path, ext] : {std::pair{image, ".png"}, {json, ".json"}, {png, ".png"}})
      planned.add(path, [](const std::filesystem::path&) {}, {ext});
    planned.check();
  }
  // With a detector the simulation of the world's truth renders the labels of each stored image
  // again at its pose (sim::SimulationDetector): a session holds the scene, the truth and it.
  std::optional<session::Session> simulated;
  std::optional<base::Scene> loaded;
  if (session_options.detector)
    simulated.emplace(session::Session::simulated(sources, session_options, report));
  else
    loaded.emplace(base::load_scene(in, so, report));
  const base::Scene& scene = simulated ? simulated->scene() : *loaded;
  ro.detector = simulated ? simulated->detector() : nullptr;
  const memory::ImageMemory mem = memory::ImageMemory::open_reader(memory_path, memory::map_identity(scene).hash);
  const memory::RecallResult r = memory::recall(scene, mem, base::Query::ask(question, asker), ro, report);
  if (r.status == memory::RecallStatus::NotAQuestion) {
    std::cerr << "qaview-recall: " << r.message << " (nothing written)\n";
    return tools::kNotAQuestion;
  }
  std::cout << memory::to_text(r);
  // Cannot tell is no answer, as for qaview-ask: the stored image neither shows the target nor
  // rules it out.
  const bool cannot_tell = r.verdict.verdict == execution::Verdict::CannotTell;
  const bool answered = r.answered() && !cannot_tell;
  OutputSet outputs;
  check_outputs(outputs);
  if (answered) outputs.add(image, [&](const std::filesystem::path& p) { render::write_png(p, *r.image); }, {".png"});
  outputs.add(json, [&](const std::filesystem::path& p) { write_text_file(p, memory::to_json(r, image)); }, {".json"});
  const bool scored = !r.visited.empty();  // an empty memory has nothing to draw
  if (!png.empty() && !scored) std::cerr << "qaview-recall: the memory holds no image: no figure written\n";
  if (scored)
    outputs.add(png,
                [&](const std::filesystem::path& p) {
                  render::write_png(p, memory::recall_figure(scene, r, memory::recorded_path(mem, ro.at)));
                },
                {".png"});
  outputs.commit();
  if (!answered) {
    std::cerr << "qaview-recall: not answered ("
              << (r.answered() ? std::string("cannot_tell") : memory::to_string(r.status))
              << "): " << (r.answered() ? r.verdict.reason : r.message) << " (no image written)\n";
    return tools::kNotAnswered;
  }
  return tools::kOk;
}

}  // namespace

int main(int argc, char** argv) {
  return tools::run("qaview-recall", [&] { return recall_main(argc, argv); });
}
