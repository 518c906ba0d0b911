// qaview-prior: build the 3D prior M3D of a world (W → M3D) and write it as an OctoMap.
//
//   qaview-prior --world W.yaml --out prior.bt [--seed N]
#include <cstdint>
#include <iomanip>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>

#include "qaview/core/output_set.hpp"
#include "qaview/world/prior.hpp"
#include "qaview/world/world.hpp"
#include "tool_support.hpp"

namespace po = boost::program_options;
using namespace qaview::world;

namespace {

std::string interval(double a, double b) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(2) << "[" << a << ", " << b << "]";
  return s.str();
}

int prior_main(int argc, char** argv) {
  po::options_description options("qaview-prior: build the 3D prior of a world and write it as an OctoMap");
  std::string world_path, out;
  qaview::tools::Seed seed;
  bool progress = false;
  options.add_options()("help,h", "show this help")("world", po::value(&world_path)->required(),
                                                    "the world manifest (world.yaml)")(
      "out", po::value(&out)->required(), "the OctoMap to write: .bt (binary) or .ot (full), replaced atomically")(
      "seed", po::value(&seed), "seed of the object size/height samples (default 0)")(
      "progress", po::bool_switch(&progress), "show progress on stderr");
  po::variables_map vm;
  if (!qaview::tools::parse_command_line(argc, argv, options, vm)) return qaview::tools::kOk;

  const qaview::Progress report = qaview::tools::tool_progress(progress);
  std::optional<VoxelMap> voxels;
  qaview::OutputSet outputs;
  outputs.add_inputs(world_files(world_path));
  outputs.add(out, [&](const std::filesystem::path& p) { voxels->save(p); }, {".bt", ".ot"});
  outputs.check();  // before any work: not an input, a regular file or new, its folder exists
  const World world = load_world(world_path);
  PriorOptions prior;
  prior.seed = seed.value;
  voxels.emplace(build_prior(world, prior, report));  // only targets of kind `object` become objects
  report.throw_if_cancelled();
  outputs.commit();

  const Box3 b = voxels->bounds();
  std::cout << "wrote " << out << ": " << voxels->occupied_count() << " occupied voxels of " << voxels->resolution()
            << " m";
  if (b.empty())
    std::cout << ", empty\n";
  else
    std::cout << ", bounds x " << interval(b.min.x(), b.max.x()) << " y " << interval(b.min.y(), b.max.y()) << " z "
              << interval(b.min.z(), b.max.z()) << " m\n";
  return qaview::tools::kOk;
}

}  // namespace

int main(int argc, char** argv) {
  return qaview::tools::run("qaview-prior", [&] { return prior_main(argc, argv); });
}
