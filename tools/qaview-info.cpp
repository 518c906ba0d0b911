// qaview-info: loads a world, builds its 3D prior, prints a summary and optionally writes a PNG
// of the map with its annotations and the prior as an OctoMap.
#include <iostream>
#include <optional>
#include <string>

#include "qaview/core/output_set.hpp"
#include "qaview/render/image.hpp"
#include "qaview/render/world_summary.hpp"
#include "qaview/world/prior.hpp"
#include "qaview/world/world.hpp"
#include "tool_support.hpp"

namespace po = boost::program_options;
using namespace qaview;

int main(int argc, char** argv) {
  return tools::run("qaview-info", [&] {
    std::string world_path, png, prior_path;
    world::PriorOptions prior_options;
    int png_scale = 1;
    bool progress = false;
    tools::Seed seed;
    po::options_description desc(
        "qaview-info --world W.yaml [--png OUT.png] [--prior OUT.bt] [--seed N]\n"
        "Loads a world, builds its 3D prior and prints a summary.\nOptions");
    desc.add_options()("help,h", "show this help")("world", po::value(&world_path)->required(), "world manifest")(
        "png", po::value(&png), "write the map with its annotations as a PNG")(
        "png-scale", po::value(&png_scale)->default_value(png_scale), "pixels per map cell in the PNG")(
        "prior", po::value(&prior_path), "write the 3D prior (.bt or .ot)")(
        "seed", po::value(&seed), "seed of the prior's samples (default 0)")("progress", po::bool_switch(&progress),
                                                                             "show progress on stderr");
    po::variables_map vm;
    if (!tools::parse_command_line(argc, argv, desc, vm)) return tools::kOk;
    prior_options.seed = seed.value;
    const Progress report = tools::tool_progress(progress);
    // The outputs are checked against the inputs and the output policy before any work.
    std::optional<world::World> w;
    std::optional<world::VoxelMap> prior;
    OutputSet outputs;
    outputs.add_inputs(world::world_files(world_path));
    outputs.add(png, [&](const std::filesystem::path& p) { render::write_png(p, render::world_figure(*w, png_scale)); },
                {".png"});
    outputs.add(prior_path, [&](const std::filesystem::path& p) { prior->save(p); }, {".bt", ".ot"});
    outputs.check();
    w.emplace(world::load_world(world_path));
    if (!png.empty()) render::check_image_size("--png-scale", w->map.width(), w->map.height(), png_scale);
    prior.emplace(world::build_prior(*w, prior_options, report));
    std::cout << render::world_summary(*w, *prior);
    report.throw_if_cancelled();
    outputs.commit();
    for (const auto& p : outputs.paths()) std::cerr << "qaview-info: wrote " << p.string() << "\n";
    return tools::kOk;
  });
}
