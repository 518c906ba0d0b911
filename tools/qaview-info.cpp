// qaview-info: loads a world, builds its 3D prior, prints a summary and optionally writes a PNG
// of the map with its annotations and the prior as an OctoMap.
#include <cstdio>
#include <iomanip>
#include <iostream>
#include <map>
#include <set>
#include <sstream>
#include <string>

#include "qaview/render/map_render.hpp"
#include "qaview/world/prior.hpp"
#include "qaview/world/world.hpp"
#include "tool_support.hpp"

namespace po = boost::program_options;
using namespace qaview;

namespace {

std::string hex(render::Rgb c) {
  char buf[8];
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x", c.r, c.g, c.b);
  return buf;
}

std::string join(const std::vector<std::string>& v, const char* sep) {
  std::string out;
  for (const auto& s : v) out += (out.empty() ? "" : sep) + s;
  return out;
}

void print_summary(std::ostream& os, const world::World& w, const world::VoxelMap& prior) {
  const auto& m = w.map;
  std::size_t free = 0, occupied = 0, unknown = 0;
  for (int cy = 0; cy < m.height(); ++cy)
    for (int cx = 0; cx < m.width(); ++cx) switch (m.state(cx, cy)) {
        case world::CellState::Free:
          ++free;
          break;
        case world::CellState::Occupied:
          ++occupied;
          break;
        case world::CellState::Unknown:
          ++unknown;
          break;
      }
  const auto& g = m.geometry();
  os << std::fixed << std::setprecision(2);
  os << "map        " << w.manifest.map.string() << "\n"
     << "  size     " << g.width << " x " << g.height << " cells, " << g.resolution << " m/cell, "
     << g.width * g.resolution << " m x " << g.height * g.resolution << " m, origin (" << g.origin.x() << ", "
     << g.origin.y() << ")\n"
     << "  cells    free " << free << ", occupied " << occupied << ", unknown " << unknown << "\n";
  std::map<std::string, std::vector<std::string>> by_category;
  for (const auto& l : w.semantics.locations) by_category[l.category].push_back(l.id);
  os << "locations  " << w.semantics.locations.size() << " in " << by_category.size()
     << " categories (PNG tint colour)\n";
  for (const auto& [category, ids] : by_category)
    os << "  " << std::left << std::setw(11) << category << std::right << hex(render::category_colour(category)) << "  "
       << ids.size() << ": " << join(ids, ", ") << "\n";
  for (const auto& l : w.semantics.locations)
    os << "  " << std::left << std::setw(18) << l.id << std::right << join(l.names, "; ")
       << (l.accessible ? "" : "  (not accessible)") << "\n";
  std::map<std::string, int> priors;
  for (const auto& t : w.semantics.targets) ++priors[t.target];
  os << "targets    " << w.semantics.targets.size() << " priors of " << priors.size() << " symbols (PNG dot colour)\n";
  for (const auto& [t, n] : priors)
    os << "  " << std::left << std::setw(14) << t << std::right << hex(render::target_colour(t)) << "  " << n << "\n";
  std::map<world::StructureKind, int> structures;
  int closed = 0;
  for (const auto& s : w.semantics.structures) {
    ++structures[s.kind];
    if (s.kind == world::StructureKind::Door && !s.open) ++closed;
  }
  os << "structures walls " << structures[world::StructureKind::Wall] << ", windows "
     << structures[world::StructureKind::Window] << ", doors " << structures[world::StructureKind::Door] << " ("
     << closed << " closed), furniture " << structures[world::StructureKind::Furniture] << "\n";
  const auto& kb = w.knowledge;
  std::size_t with_office = 0;
  for (const auto& p : kb.people()) with_office += p.office.has_value();
  os << "knowledge  " << kb.locations().size() << " locations, " << kb.targets().size() << " target symbols, "
     << kb.people().size() << " people (" << with_office << " with an office)\n";
  std::vector<std::string> symbols;
  for (const auto& t : kb.targets()) symbols.push_back(t.symbol + " (" + std::string(world::to_string(t.kind)) + ")");
  os << "  targets  " << join(symbols, ", ") << "\n";
  const auto b = prior.bounds();
  os << "prior      " << prior.occupied_count() << " occupied voxels of " << prior.resolution() << " m";
  if (!b.empty())
    os << ", bounds [" << b.min.x() << ", " << b.max.x() << "] x [" << b.min.y() << ", " << b.max.y() << "] x ["
       << b.min.z() << ", " << b.max.z() << "] m";
  os << "\n";
}

}  // namespace

int main(int argc, char** argv) {
  return tools::run("qaview-info", [&] {
    std::string world_path, png, prior_path;
    world::PriorOptions prior_options;
    int png_scale = 1;
    po::options_description desc(
        "qaview-info --world W.yaml [--png OUT.png] [--prior OUT.bt] [--seed N]\n"
        "Loads a world, builds its 3D prior and prints a summary.\nOptions");
    desc.add_options()("help,h", "show this help")("world", po::value(&world_path)->required(), "world manifest")(
        "png", po::value(&png), "write the map with its annotations as a PNG")(
        "png-scale", po::value(&png_scale)->default_value(png_scale), "pixels per map cell in the PNG")(
        "prior", po::value(&prior_path), "write the 3D prior (.bt or .ot)")(
        "seed", po::value(&prior_options.seed)->default_value(prior_options.seed), "seed of the prior's samples");
    po::variables_map vm;
    if (!tools::parse_command_line(argc, argv, desc, vm)) return tools::kOk;
    const world::World w = world::load_world(world_path);
    const world::VoxelMap prior = world::build_prior(w, prior_options);
    print_summary(std::cout, w, prior);
    if (!png.empty()) {
      const render::MapView view(w.map.geometry(), png_scale);
      render::Image image = render::render_occupancy(w.map, view);
      render::draw_semantics(image, view, w.semantics);
      render::write_png(png, image);
      std::cerr << "qaview-info: wrote " << png << "\n";
    }
    if (!prior_path.empty()) {
      prior.save(prior_path);
      std::cerr << "qaview-info: wrote " << prior_path << "\n";
    }
    return tools::kOk;
  });
}
