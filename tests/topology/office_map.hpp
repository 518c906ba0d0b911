#pragma once
// A small synthetic office floor for the topology tests: a corridor with a row of rooms on each
// side, each room with a door onto the corridor, inside an outer wall; unknown outside.

#include "qaview/world/occupancy_map.hpp"

namespace qaview::test {

/// `rooms` rooms per side, each 4 m × 4 m, a 2 m corridor, walls 0.1 m, doors 1 m; 0.05 m cells.
inline world::OccupancyMap office_map(int rooms = 3) {
  const int room = 80, wall = 2, corridor = 40, door = 20, margin = 4;
  world::MapGeometry g;
  g.resolution = 0.05;
  g.width = 2 * margin + wall + rooms * (room + wall);
  g.height = 2 * margin + 2 * room + corridor + 4 * wall;
  g.origin = {-1.0, -2.0};
  world::OccupancyMap m(g, world::kUnknownValue);
  const int x0 = margin, y0 = margin, x1 = g.width - margin, y1 = g.height - margin;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) m.set_value(x, y, world::kOccupiedValue);
  // Free interiors: south rooms, corridor, north rooms.
  const int south_lo = y0 + wall, south_hi = south_lo + room;
  const int corr_lo = south_hi + wall, corr_hi = corr_lo + corridor;
  const int north_lo = corr_hi + wall, north_hi = north_lo + room;
  const auto fill = [&](int xa, int xb, int ya, int yb) {
    for (int y = ya; y < yb; ++y)
      for (int x = xa; x < xb; ++x) m.set_value(x, y, world::kFreeValue);
  };
  fill(x0 + wall, x1 - wall, corr_lo, corr_hi);
  for (int r = 0; r < rooms; ++r) {
    const int xa = x0 + wall + r * (room + wall), xb = xa + room;
    fill(xa, xb, south_lo, south_hi);
    fill(xa, xb, north_lo, north_hi);
    const int dx = xa + (room - door) / 2;
    fill(dx, dx + door, south_hi, corr_lo);  // south door
    fill(dx, dx + door, corr_hi, north_lo);  // north door
  }
  return m;
}

}  // namespace qaview::test
