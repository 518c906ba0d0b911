// Fig. 2 of the paper: φG over the occupancy map with the places (see topomap_render.hpp).

#include "qaview/topology/topomap_render.hpp"

#include <algorithm>

#include "qaview/core/error.hpp"

namespace qaview::topology {

render::Image render_topology(const world::OccupancyMap& map, const PotentialMaps& potentials,
                              const TopologicalMap& topomap, const DistanceFields* fields, const RenderOptions& o) {
  const world::MapGeometry& g = map.geometry();
  render::check_image_size("RenderOptions::scale", g.width, g.height, o.scale);
  if (potentials.goodness.size() != g.size()) throw InvalidArgument("potentials", "do not match the map");
  render::Image img(g.width, g.height);
  for (int cy = 0; cy < g.height; ++cy)
    for (int cx = 0; cx < g.width; ++cx) {
      const std::size_t i = g.index(cx, cy);
      render::Rgb c{255, 255, 255};
      switch (map.state(cx, cy)) {
        case world::CellState::Occupied:
          c = {0, 0, 0};
          break;
        case world::CellState::Unknown:
          c = {160, 160, 160};
          break;
        case world::CellState::Free:
          c = {255, 255, 255};
          break;
      }
      if (potentials.goodness[i] > 0) c = render::colormap(potentials.goodness[i]);
      if (o.draw_skeleton && fields && fields->skeleton.size() == g.size() && fields->skeleton[i]) c = {230, 230, 230};
      img.set(cx, g.height - 1 - cy, c);
    }
  if (o.scale > 1) img = img.scaled(o.scale);
  const double s = o.scale;
  const auto px = [&](const Eigen::Vector2d& p) {
    const Eigen::Vector2d q = g.to_grid(p);  // the picture shows the grid: a rotated map's frame turns
    return Eigen::Vector2d(q.x() * s, (g.height - q.y()) * s);
  };
  if (o.draw_edges) {
    for (const Edge& e : topomap.edges) {
      const auto a =
          std::find_if(topomap.places.begin(), topomap.places.end(), [&](const Place& p) { return p.id == e.a; });
      const auto b =
          std::find_if(topomap.places.begin(), topomap.places.end(), [&](const Place& p) { return p.id == e.b; });
      if (a == topomap.places.end() || b == topomap.places.end()) continue;
      const Eigen::Vector2d pa = px(a->position), pb = px(b->position);
      img.line(pa.x(), pa.y(), pb.x(), pb.y(), {255, 140, 0}, std::max(1, o.scale / 2));
    }
  }
  for (const Place& p : topomap.places) {
    const Eigen::Vector2d q = px(p.position);
    img.disc(q.x(), q.y(), (o.place_radius_px + 1) * s, {60, 0, 0});
    img.disc(q.x(), q.y(), o.place_radius_px * s, {230, 20, 20});
  }
  return img;
}

}  // namespace qaview::topology
