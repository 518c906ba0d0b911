// qaview-render: what the simulated robot standing at a pose sees in a world's ground truth.
//
//   qaview-render --world W.yaml [--truth T.bt] [--truth-labels T.labels] --pose X,Y,THETA
//                 --image OUT.png [--depth OUT.png] [--labels OUT.png] [--noise-free] [--seed N]
#include <cstdint>
#include <iostream>
#include <string>

#include "qaview/sim/robot_view.hpp"
#include "tool_support.hpp"

namespace po = boost::program_options;

namespace {

int render_main(int argc, char** argv) {
  po::options_description options(
      "qaview-render: what the simulated robot at a pose sees in the world's ground truth\n"
      "  qaview-render --world W.yaml [--truth T.bt] --pose X,Y,THETA --image OUT.png [--depth OUT.png]\n"
      "                [--labels OUT.png] [--noise-free]\nOptions");
  qaview::sim::RobotViewOptions o;
  std::string world, truth, truth_labels, pose, image, depth, labels;
  bool noise_free = false;
  qaview::tools::Seed seed;
  options.add_options()("help,h", "show this help")("world", po::value(&world)->required(),
                                                    "the world manifest (world.yaml)")(
      "truth", po::value(&truth), "the true OctoMap (default: truth.bt beside the world)")(
      "truth-labels", po::value(&truth_labels), "its labels (default: the .labels file beside the truth, if any)")(
      "pose", po::value(&pose)->required(), "the robot's pose X,Y,THETA: map-frame metres and radians (CCW from +x)")(
      "image", po::value(&image), "the colour camera's picture (PNG)")(
      "depth", po::value(&depth), "the depth camera's frame: 16-bit PNG in millimetres, 0 = no return")(
      "labels", po::value(&labels), "16-bit PNG of instance ids, with the legend OUT.json beside it")(
      "noise-free", po::bool_switch(&noise_free), "no depth noise")("seed", po::value(&seed),
                                                                    "seed of the depth noise (default 0)");
  po::variables_map vm;
  if (!qaview::tools::parse_command_line(argc, argv, options, vm)) return qaview::tools::kOk;
  o.world = world;
  o.truth = truth;
  o.labels = truth_labels;
  o.pose = qaview::tools::parse_pose(pose, "pose");
  o.image = image;
  o.depth = depth;
  o.label_image = labels;
  o.depth_noise = !noise_free;
  o.seed = seed.value;
  if (o.image.empty() && o.depth.empty() && o.label_image.empty())
    throw po::error("give at least one of --image, --depth, --labels");

  const auto s = qaview::sim::render_robot_views(o, qaview::tools::tool_progress(false));
  if (s.pose_in_obstacle)
    std::cerr << "qaview-render: warning: the pose (" << o.pose.x << ", " << o.pose.y
              << ") is in an occupied cell of the map (inside a wall or furniture): the views are from inside it\n";
  std::cout << "truth: " << s.truth.string() << (s.labels.empty() ? " (no labels)" : ", labels " + s.labels.string())
            << "\n";
  for (const auto& f : s.written) std::cout << "wrote " << f.string() << "\n";
  if (s.depth_width > 0)
    std::cout << "depth: " << s.depth_width << " x " << s.depth_height << ", " << s.depth_returns << " returns\n";
  if (s.image_width > 0) {
    std::cout << "image: " << s.image_width << " x " << s.image_height << "; it shows:\n";
    int shown = 0;
    for (const auto& v : s.visible) {
      if (shown++ == 12) break;
      std::cout << "  " << v.pixels << " px  " << (v.id == 0 ? "(nothing or unlabelled)" : v.class_name + " " + v.name)
                << "\n";
    }
  }
  return qaview::tools::kOk;
}

}  // namespace

int main(int argc, char** argv) {
  return qaview::tools::run("qaview-render", [&] { return render_main(argc, argv); });
}
