// qaview-patrol: drive the simulated robot through goals in the world's ground truth, recording
// the image of every viewpoint it passes into an image memory (for qaview-recall).
//
//   qaview-patrol --world W.yaml --memory MEM.sqlite (--route "X,Y;X,Y;..." | --places N | --tour)
//                 [--start X,Y,THETA] [--seed N] [--truth T.bt] [--no-history] [--progress]
//
// Exit codes: 0 = patrolled (some goals may have failed: listed on stdout), 1 = error (what was
// committed before it stays in the memory), 2 = bad usage.
#include <iostream>
#include <sstream>
#include <string>

#include <octomap/OcTree.h>

#include "qaview/core/output_set.hpp"
#include "qaview/memory/patrol.hpp"
#include "qaview/session/session.hpp"
#include "simulated_robot_options.hpp"
#include "tool_support.hpp"

namespace po = boost::program_options;
using namespace qaview;

namespace {

/// "X,Y;X,Y;..." (or the points separated by white space, as a shell or CMake list passes them).
std::vector<Eigen::Vector2d> parse_route(std::string text) {
  for (char& c : text)
    if (c == ';' || c == '\t' || c == '\n') c = ' ';
  std::vector<Eigen::Vector2d> points;
  std::stringstream in(text);
  std::string item;
  while (in >> item) {
    const auto p = tools::parse_numbers(item, 2, "route");
    points.emplace_back(p[0], p[1]);
  }
  if (points.empty()) throw po::validation_error(po::validation_error::invalid_option_value, "route", text);
  return points;
}

int patrol_main(int argc, char** argv) {
  po::options_description options(
      "qaview-patrol: drive the simulated robot through goals, recording the viewpoints it passes\n"
      "  qaview-patrol --world W.yaml --memory MEM.sqlite (--route \"X,Y;X,Y;...\" | --places N | --tour)\n"
      "                [--start X,Y,THETA] [--seed N] [--no-history] [--progress]\nOptions");
  tools::SimulatedRobotOptions robot_options;
  std::string memory_path, route;
  int places = 0;
  bool tour = false, no_history = false, progress = false;
  double max_time = 7200;
  options.add_options()("help,h", "show this help");
  robot_options.add(options);
  // clang-format off
  options.add_options()
      ("memory", po::value(&memory_path)->required(), "the image memory to record into (created when absent)")
      ("route", po::value(&route), "goals as map-frame points \"X,Y;X,Y;...\" (metres; ';' or spaces between points), each facing the next")
      ("places", po::value(&places), "N places of the topological map drawn at random (seeded by --seed)")
      ("tour", po::bool_switch(&tour), "every place once, nearest first")
      ("max-time", po::value(&max_time), "the patrol's budget, simulated seconds (default 7200)")
      ("no-history", po::bool_switch(&no_history), "keep only the latest image of each viewpoint")
      ("progress", po::bool_switch(&progress), "show progress on stderr");
  // clang-format on
  po::variables_map vm;
  if (!tools::parse_command_line(argc, argv, options, vm)) return tools::kOk;
  if ((vm.count("route") ? 1 : 0) + (vm.count("places") ? 1 : 0) + (tour ? 1 : 0) != 1)
    throw po::error("give exactly one of --route, --places, --tour");
  // Every argument is checked before any work (and before the memory is created).
  const std::vector<Eigen::Vector2d> route_points =
      vm.count("route") ? parse_route(route) : std::vector<Eigen::Vector2d>{};
  if (vm.count("places") && places < 1) throw po::error("--places must be >= 1");
  if (!(max_time > 0)) throw po::error("--max-time must be > 0");
  session::SessionOptions o = robot_options.session_options();
  {
    // The memory is checked against the inputs and the output policy before any work.
    const session::SimulatedSources in = robot_options.sources();
    OutputSet planned;
    planned.add_inputs(tools::session_inputs(in));
    planned.add(memory_path, [](const std::filesystem::path&) {}, {".sqlite", ".db"});
    planned.check();
  }
  robot_options.add_simulation(o);
  const std::uint64_t seed = robot_options.seed.value;

  const Progress report = tools::tool_progress(progress);
  session::Session s = session::Session::simulated(robot_options.sources(), o, report);
  const base::Scene& scene = s.scene();

  memory::MemoryOptions mo;
  mo.retention.keep_history = !no_history;
  memory::ImageMemory mem = memory::ImageMemory::open_writer(memory_path, memory::map_identity(scene), mo);
  const auto& opened = mem.open_report();
  if (opened.orphans_removed + opened.temporaries_removed > 0)
    std::cerr << "qaview-patrol: swept " << opened.orphans_removed << " orphan images and "
              << opened.temporaries_removed << " temporaries left by an earlier crash\n";

  const execution::Robot robot = s.robot();
  std::vector<execution::Pose2D> goals;
  if (!route_points.empty())
    goals = memory::route_goals(route_points);
  else if (places > 0)
    goals = memory::random_place_goals(scene.topomap, places, seed);
  else
    goals = memory::tour_goals(scene.topomap, robot.navigator.pose());

  memory::RecorderOptions ro;
  ro.source = "patrol";
  memory::Recorder recorder(mem, scene.topomap.viewpoints(), robot.camera, ro);
  // The robot's M3D (a copy of the scene's), updated by the patrol's depth frames.
  world::VoxelMap voxels(std::make_unique<octomap::OcTree>(scene.voxels.octree()));
  memory::PatrolOptions po_;
  po_.max_time_s = max_time;
  const memory::PatrolResult r = memory::patrol(robot, goals, recorder, &voxels, po_, report.cancel);
  mem.save_m3d(voxels);

  std::size_t reached = 0;
  for (const auto& leg : r.legs) {
    if (leg.status == execution::NavigationStatus::Reached)
      ++reached;
    else
      std::cout << "goal (" << leg.goal.x << ", " << leg.goal.y << "): " << execution::to_string(leg.status)
                << (leg.reason.empty() ? "" : ": " + leg.reason) << "\n";
  }
  const auto st = mem.stats();
  std::cout << "patrol: " << reached << " of " << goals.size() << " goals reached, " << r.distance_m << " m in "
            << r.time_s << " s simulated, " << r.frames << " depth frames\n"
            << "recorded " << recorder.stats().recorded << " images (" << recorder.stats().failures << " failures) of "
            << recorder.stats().visits << " visits\n"
            << "memory " << mem.path().string() << ": " << st.records << " records of " << st.viewpoints
            << " viewpoints, " << st.images << " images, " << st.image_bytes << " bytes of images; M3D version "
            << mem.m3d_version() << " at " << mem.m3d_path().string() << "\n";
  if (recorder.stats().failures > 0)
    std::cerr << "qaview-patrol: " << recorder.stats().failures
              << " images not recorded: " << recorder.stats().last_error << "\n";
  if (r.cancelled) throw Cancelled();
  return tools::kOk;
}

}  // namespace

int main(int argc, char** argv) {
  return tools::run("qaview-patrol", [&] { return patrol_main(argc, argv); });
}
