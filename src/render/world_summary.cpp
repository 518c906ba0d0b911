#include "qaview/render/world_summary.hpp"

#include <cstdio>
#include <iomanip>
#include <map>
#include <sstream>
#include <string>

#include "qaview/core/strings.hpp"
#include "qaview/render/map_render.hpp"

namespace qaview::render {
namespace {

std::string hex(render::Rgb c) {
  char buf[8];
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x", c.r, c.g, c.b);
  return buf;
}

}  // namespace

std::string world_summary(const world::World& w, const world::VoxelMap& prior) {
  std::ostringstream os;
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
     << g.origin.y() << ")" << (g.rotated() ? ", yaw " + std::to_string(g.yaw) + " rad" : std::string()) << "\n"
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
  return os.str();
}

Image world_figure(const world::World& w, int scale) {
  const MapView view(w.map.geometry(), scale);
  Image image = render_occupancy(w.map, view);
  draw_semantics(image, view, w.semantics);
  return image;
}

}  // namespace qaview::render
