// qaview-make-building: writes the example office floor (W, world.yaml and a ground truth).
#include <filesystem>
#include <iostream>

#include "building_generator.hpp"
#include "qaview/world/knowledge_base.hpp"
#include "tool_support.hpp"

namespace po = boost::program_options;

int main(int argc, char** argv) {
  return qaview::tools::run("qaview-make-building", [&] {
    std::string out, data = QAVIEW_EXAMPLE_DATA_DIR;
    qaview::examples::BuildingOptions options;
    po::options_description desc(
        "qaview-make-building --out DIR [--seed N] [--scale K] [--open-rooms]\n"
        "Writes the example office floor into DIR: floor.yaml + floor.pgm, floor.geojson,\n"
        "knowledge.sqlite, world.yaml, and the ground truth truth.bt + truth.labels + truth.json.\nOptions");
    desc.add_options()("help,h", "show this help")("out", po::value(&out)->required(),
                                                   "output folder (created if needed)")(
        "seed", po::value(&options.seed)->default_value(options.seed), "seed of the ground truth and the prior")(
        "scale", po::value(&options.scale)->default_value(options.scale), "area multiplier K (K tiles of 40 m x 24 m)")(
        "data", po::value(&data)->default_value(data), "folder with people.csv, locations.csv, targets.csv")(
        "open-rooms", po::bool_switch(&options.open_private_rooms),
        "make offices, the robotics lab and the conference room accessible (default: the robot keeps to public space)");
    po::variables_map vm;
    if (!qaview::tools::parse_command_line(argc, argv, desc, vm)) return qaview::tools::kOk;
    const std::filesystem::path dir(data);
    const auto tables =
        qaview::world::read_knowledge_base_csv(dir / "people.csv", dir / "locations.csv", dir / "targets.csv");
    const auto building = qaview::examples::generate_building(tables, options);
    qaview::world::PriorOptions prior;
    prior.seed = options.seed;
    qaview::examples::write_building(building, out, prior);
    std::cerr << "qaview-make-building: wrote " << building.semantics.locations.size() << " locations, "
              << building.doors.size() << " doors (" << building.truth.closed_doors.size()
              << " closed in the truth) to " << out << "\n";
    return qaview::tools::kOk;
  });
}
