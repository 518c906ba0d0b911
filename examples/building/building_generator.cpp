#include "building_generator.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "qaview/core/atomic_file.hpp"
#include "qaview/core/error.hpp"
#include "qaview/world/camera.hpp"

namespace qaview::examples {
namespace {

using Eigen::Vector2d;
using world::Location;
using world::Polygon;
using world::Structure;
using world::StructureKind;
using world::TargetPrior;

constexpr double kExteriorHalf = 0.1;   // half thickness of exterior walls, metres
constexpr double kInteriorHalf = 0.05;  // half thickness of interior walls, metres

/// An axis-aligned rectangle in tile-local metres.
struct Rect {
  double x0, y0, x1, y1;
  Vector2d center() const { return {0.5 * (x0 + x1), 0.5 * (y0 + y1)}; }
};

Polygon rect_polygon(const Rect& r) {
  Polygon p;
  p.outer = {{r.x0, r.y0}, {r.x1, r.y0}, {r.x1, r.y1}, {r.x0, r.y1}};
  return p;
}

/// Which wall of a room holds its door.
enum class Side { Bottom, Top };

/// A room of the tile: its wall rectangle (wall centrelines) and its opening.
struct RoomSpec {
  std::string base;  // symbol in the first tile
  int number = 0;    // office number (101 ...), 0 for other rooms
  Rect rect;
  Side door_side = Side::Top;
  double door_a = 0, door_b = 0;  // opening along x
  bool has_door = true;           // false: an open counter (reception)
};

/// A straight wall centreline with its half thickness.
struct WallSpec {
  Vector2d a, b;
  double half = kInteriorHalf;
};

/// An interval cut out of a wall line.
struct Cut {
  Vector2d a, b;  // on the wall's centreline
  double half;    // half thickness of the wall it cuts
};

constexpr double kEastX[] = {20.2, 23.5, 26.8, 30.1, 33.4, 36.7, 40.0};

std::vector<RoomSpec> tile_rooms() {
  std::vector<RoomSpec> rooms;
  auto office = [&](int number, Rect r, Side side) {
    RoomSpec s{"cse" + std::to_string(number), number, r, side, r.x1 - 1.25, r.x1 - 0.35, true};
    rooms.push_back(s);
  };
  for (int i = 0; i < 6; ++i) office(101 + i, {3.0 * i, 0.0, 3.0 * (i + 1), 4.4}, Side::Top);
  rooms.push_back({"reception", 0, {20.2, 0.0, 26.2, 4.4}, Side::Top, 22.2, 24.2, false});
  rooms.push_back({"mail_room", 0, {26.2, 0.0, 29.2, 4.4}, Side::Top, 27.85, 28.75, true});
  rooms.push_back({"printer_room", 0, {29.2, 0.0, 32.2, 4.4}, Side::Top, 30.85, 31.75, true});
  office(107, {32.2, 0.0, 36.1, 4.4}, Side::Top);
  office(108, {36.1, 0.0, 40.0, 4.4}, Side::Top);
  for (int i = 0; i < 6; ++i) office(109 + i, {kEastX[i], 6.6, kEastX[i + 1], 12.0}, Side::Bottom);
  for (int i = 0; i < 6; ++i) office(115 + i, {kEastX[i], 12.0, kEastX[i + 1], 17.4}, Side::Top);
  for (int i = 0; i < 6; ++i) office(121 + i, {3.0 * i, 19.6, 3.0 * (i + 1), 24.0}, Side::Bottom);
  for (int i = 0; i < 6; ++i) office(127 + i, {kEastX[i], 19.6, kEastX[i + 1], 24.0}, Side::Bottom);
  rooms.push_back({"robotics_lab", 0, {0.0, 6.6, 12.5, 12.0}, Side::Bottom, 10.9, 12.1, true});
  rooms.push_back({"conference_room", 0, {0.0, 12.0, 7.0, 17.4}, Side::Top, 5.6, 6.6, true});
  rooms.push_back({"kitchen", 0, {7.0, 12.0, 12.5, 17.4}, Side::Top, 10.8, 12.0, true});
  return rooms;
}

/// Lab windows on the south corridor wall (y = 6.6), x intervals.
constexpr double kLabWindows[][2] = {{0.6, 3.4}, {3.8, 6.6}, {7.0, 9.8}};

/// The breakout area: open onto the central corridor (x = 18).
const Rect kBreakout{12.5, 6.6, 18.0, 17.4};

std::vector<WallSpec> tile_walls() {
  std::vector<WallSpec> w;
  auto h = [&](double y, double xa, double xb) { w.push_back({{xa, y}, {xb, y}, kInteriorHalf}); };
  auto v = [&](double x, double ya, double yb) { w.push_back({{x, ya}, {x, yb}, kInteriorHalf}); };
  for (double y : {4.4, 6.6, 17.4, 19.6}) {
    h(y, 0.0, 18.0);
    h(y, 20.2, 40.0);
  }
  h(12.0, 0.0, 12.5);
  h(12.0, 20.2, 40.0);
  for (int i = 1; i <= 6; ++i) {
    v(3.0 * i, 0.0, 4.4);
    v(3.0 * i, 19.6, 24.0);
  }
  for (double x : {20.2, 26.2, 29.2, 32.2, 36.1}) v(x, 0.0, 4.4);
  for (int i = 0; i < 6; ++i) {
    v(kEastX[i], 6.6, 17.4);
    v(kEastX[i], 19.6, 24.0);
  }
  v(7.0, 12.0, 17.4);
  v(12.5, 6.6, 17.4);
  return w;
}

double door_wall_y(const RoomSpec& r) {
  return r.door_side == Side::Top ? r.rect.y1 : r.rect.y0;
}

/// Inner rectangle of a room (inside the wall faces).
Rect inner(const Rect& r) {
  auto in = [](double c, double edge) { return std::abs(c - edge) < 1e-9 ? kExteriorHalf : kInteriorHalf; };
  return {r.x0 + in(r.x0, 0.0), r.y0 + in(r.y0, 0.0), r.x1 - in(r.x1, kTileWidth), r.y1 - in(r.y1, kTileHeight)};
}

/// Everything one tile contributes, in map-frame metres.
class TileBuilder {
public:
  TileBuilder(int index, Vector2d offset, bool west, bool east, bool south, bool north,
              std::map<std::string, world::LocationEntry>& names)
      : t_(index), o_(std::move(offset)), west_(west), east_(east), south_(south), north_(north), names_(names) {}

  std::vector<WallSpec> walls;
  std::vector<Cut> openings;  // carved free in M2D
  std::vector<Location> locations;
  std::vector<TargetPrior> targets;
  std::vector<Structure> structures;
  std::vector<DoorRecord> doors;
  std::vector<world::LocationEntry> added_locations;  // knowledge-base entries of tiles >= 1
  /// Per location: where a person sits (first entry = the desk chair of an office).
  std::map<std::string, Vector2d> seats;

  void build() {
    exterior();
    for (const auto& w : tile_walls()) walls.push_back(w);
    for (const auto& room : tile_rooms()) add_room(room);
    breakout();
    corridors();
    interior_walls();
  }

  std::string symbol(const RoomSpec& r) const {
    if (t_ == 0) return r.base;
    if (r.number) return "cse" + std::to_string((t_ + 1) * 100 + r.number % 100);
    return r.base + "_" + std::to_string(t_ + 1);
  }
  std::string symbol(const std::string& base) const { return t_ == 0 ? base : base + "_" + std::to_string(t_ + 1); }

private:
  int t_;
  Vector2d o_;
  bool west_, east_, south_, north_;
  std::map<std::string, world::LocationEntry>& names_;
  std::vector<Cut> wall_gaps_;  // openings and windows: wall structures are split there

  Vector2d p(double x, double y) const { return o_ + Vector2d(x, y); }
  Polygon poly(const Rect& r) const {
    return rect_polygon({r.x0 + o_.x(), r.y0 + o_.y(), r.x1 + o_.x(), r.y1 + o_.y()});
  }

  void exterior() {
    const Vector2d c00{0, 0}, c10{kTileWidth, 0}, c11{kTileWidth, kTileHeight}, c01{0, kTileHeight};
    walls.push_back({c00, c10, kExteriorHalf});
    walls.push_back({c10, c11, kExteriorHalf});
    walls.push_back({c11, c01, kExteriorHalf});
    walls.push_back({c01, c00, kExteriorHalf});
    // Corridors continue into neighbouring tiles.
    for (double y0 : {4.4, 17.4}) {
      if (west_) cut({0, y0 + kInteriorHalf}, {0, y0 + 2.2 - kInteriorHalf}, kExteriorHalf, true);
      if (east_) cut({kTileWidth, y0 + kInteriorHalf}, {kTileWidth, y0 + 2.2 - kInteriorHalf}, kExteriorHalf, true);
    }
    if (south_) cut({18.0 + kInteriorHalf, 0}, {20.2 - kInteriorHalf, 0}, kExteriorHalf, true);
    if (north_) cut({18.0 + kInteriorHalf, kTileHeight}, {20.2 - kInteriorHalf, kTileHeight}, kExteriorHalf, true);
  }

  void cut(Vector2d a, Vector2d b, double half, bool carve) {
    Cut c{a, b, half};
    wall_gaps_.push_back(c);
    if (carve) openings.push_back({p(a.x(), a.y()), p(b.x(), b.y()), half});
  }

  Location& location(const std::string& base, const std::string& id, world::MultiPolygon area) {
    Location l;
    l.id = id;
    const auto it = names_.find(base);
    if (it == names_.end()) throw InvalidArgument("tables", "the knowledge tables have no location '" + base + "'");
    l.category = it->second.category;
    l.names = it->second.names;
    if (t_ > 0) {
      world::LocationEntry extra{id, l.category, {}};
      for (auto& n : l.names) {
        // Offices are renumbered; other rooms get the tile number appended to their names.
        if (it->second.category == "office") {
          const std::string old_number = base.substr(3), new_number = id.substr(3);
          const auto at = n.find(old_number);
          if (at != std::string::npos) n = n.substr(0, at) + new_number + n.substr(at + old_number.size());
        } else {
          n.append(1, ' ').append(std::to_string(t_ + 1));
        }
      }
      extra.names = l.names;
      added_locations.push_back(std::move(extra));
    }
    l.area = std::move(area);
    locations.push_back(std::move(l));
    return locations.back();
  }

  void target(const std::string& symbol, Vector2d at, double sigma, double weight) {
    TargetPrior t;
    t.target = symbol;
    t.point = o_ + at;
    t.sigma_m = sigma;
    t.weight = weight;
    targets.push_back(std::move(t));
  }
  void target_area(const std::string& symbol, const Rect& r, double weight) {
    TargetPrior t;
    t.target = symbol;
    t.polygon = poly(r);
    t.weight = weight;
    targets.push_back(std::move(t));
  }
  void furniture(const std::string& id, const std::string& cls, const Rect& r) {
    Structure s;
    s.kind = StructureKind::Furniture;
    s.id = symbol(id);
    s.object_class = cls;
    s.polygon = poly(r);
    structures.push_back(std::move(s));
  }

  void add_room(const RoomSpec& room) {
    const std::string id = symbol(room);
    const Rect in = inner(room.rect);
    location(room.base, id, {poly(in)});
    const double y = door_wall_y(room);
    cut({room.door_a, y}, {room.door_b, y}, kInteriorHalf, true);
    if (room.has_door) {
      Structure d;
      d.kind = StructureKind::Door;
      d.id = "door_" + id;
      d.open = true;
      d.line = world::LineString{p(room.door_a, y), p(room.door_b, y)};
      structures.push_back(d);
      doors.push_back({d.id, id, p(room.door_a, y), p(room.door_b, y)});
    }
    if (room.number)
      office(room, id, in);
    else
      furnish(room.base, id, in);
  }

  void office(const RoomSpec& room, const std::string& id, const Rect& in) {
    const bool door_top = room.door_side == Side::Top;
    // Desk against the wall opposite the door, shelf against the west wall on the door side.
    const Rect desk = door_top ? Rect{in.x0 + 0.2, in.y0, in.x0 + 1.6, in.y0 + 0.7}
                               : Rect{in.x0 + 0.2, in.y1 - 0.7, in.x0 + 1.6, in.y1};
    const Rect shelf = door_top ? Rect{in.x0, in.y1 - 1.5, in.x0 + 0.4, in.y1 - 0.3}
                                : Rect{in.x0, in.y0 + 0.3, in.x0 + 0.4, in.y0 + 1.5};
    furniture("desk_" + room.base, "desk", desk);
    furniture("shelf_" + room.base, "shelf", shelf);
    const Vector2d chair{desk.center().x(), door_top ? desk.y1 + 0.45 : desk.y0 - 0.45};
    seats[id] = o_ + chair;
    target("person", chair, 0.35, 1.0);
    target("laptop", desk.center(), 0.3, 0.3);
  }

  void furnish(const std::string& base, const std::string& id, const Rect& in) {
    if (base == "robotics_lab") {
      for (int i = 0; i < 3; ++i) {
        const Rect bench{1.0 + 3.2 * i, 8.8, 3.4 + 3.2 * i, 9.7};
        furniture("bench_" + std::to_string(i + 1) + "_robotics_lab", "table", bench);
        target("person", {bench.center().x(), 8.3}, 0.6, 0.7);
        target("laptop", bench.center(), 0.5, 0.5);
      }
      furniture("shelf_robotics_lab", "shelf", {in.x0, 10.0, in.x0 + 0.4, 11.8});
      seats[id] = o_ + Vector2d(5.4, 8.3);
    } else if (base == "conference_room") {
      const Rect table{2.0, 14.1, 5.0, 15.3};
      furniture("table_conference_room", "table", table);
      furniture("whiteboard_conference_room", "whiteboard", {in.x0, 13.7, in.x0 + 0.1, 15.7});
      target("person", table.center(), 1.0, 1.0);
      target("food", table.center(), 0.5, 0.5);
      target("laptop", table.center(), 0.6, 0.5);
      // Uniform over the board's strip: a Point would make the prior add a whiteboard-sized block.
      target_area("whiteboard", {in.x0, 13.7, in.x0 + 0.3, 15.7}, 1.0);
      seats[id] = o_ + Vector2d(3.5, 13.6);
    } else if (base == "kitchen") {
      furniture("counter_kitchen", "counter", {in.x0, in.y0, 11.4, in.y0 + 0.6});
      furniture("fridge_kitchen", "fridge", {11.6, in.y0, 12.3, in.y0 + 0.7});
      const Rect table{8.9, 14.6, 10.1, 15.4};
      furniture("table_kitchen", "table", table);
      target("food", {9.2, in.y0 + 0.3}, 0.4, 2.0);
      target("coffee", {7.8, in.y0 + 0.3}, 0.2, 1.0);
      target("food", table.center(), 0.4, 0.5);
      target("person", {9.5, 13.6}, 0.8, 0.5);
      seats[id] = o_ + Vector2d(9.5, 13.6);
    } else if (base == "printer_room") {
      furniture("printer_printer_room", "printer", {29.6, in.y0, 30.4, in.y0 + 0.6});
      const Rect table{in.x1 - 0.6, 1.0, in.x1, 2.2};
      furniture("table_printer_room", "table", table);
      const Rect shelf{in.x0, 1.5, in.x0 + 0.4, 3.0};
      furniture("shelf_printer_room", "shelf", shelf);
      target("stapler", table.center(), 0.25, 2.0);
      target("printer_paper", shelf.center(), 0.3, 1.0);
      seats[id] = o_ + Vector2d(30.7, 2.6);
    } else if (base == "mail_room") {
      const Rect west{in.x0, 0.5, in.x0 + 0.4, 3.5};
      const Rect south{26.9, in.y0, 28.9, in.y0 + 0.4};
      furniture("shelf_west_mail_room", "shelf", west);
      furniture("shelf_south_mail_room", "shelf", south);
      target("mail", west.center(), 0.3, 1.0);
      target("mail", south.center(), 0.3, 1.0);
      target_area("package", {27.0, 1.0, 29.0, 3.0}, 1.0);
      seats[id] = o_ + Vector2d(27.8, 2.6);
    } else if (base == "reception") {
      const Rect desk{22.0, 2.0, 24.4, 2.8};
      furniture("desk_reception", "desk", desk);
      furniture("sofa_reception", "sofa", {in.x1 - 0.9, 0.5, in.x1, 2.5});
      target("person", {23.2, 1.4}, 0.4, 1.0);
      target("stapler", {24.0, 2.4}, 0.25, 1.0);
      target("mail", {22.2, 2.4}, 0.3, 0.5);
      target("package", {23.0, 2.4}, 0.3, 0.5);
      target("umbrella", {in.x1 - 0.3, 3.9}, 0.2, 1.0);
      seats[id] = o_ + Vector2d(23.2, 1.4);
    }
  }

  void breakout() {
    const Rect in{kBreakout.x0 + kInteriorHalf, kBreakout.y0 + kInteriorHalf, kBreakout.x1 + kInteriorHalf,
                  kBreakout.y1 - kInteriorHalf};
    const std::string id = symbol("breakout_area");
    location("breakout_area", id, {poly(in)});
    furniture("sofa_breakout_area", "sofa", {in.x0, 10.0, in.x0 + 0.9, 12.0});
    furniture("table_1_breakout_area", "table", {14.1, 10.5, 15.1, 11.5});
    const Rect table2{15.0, 14.0, 16.0, 15.0};
    furniture("table_2_breakout_area", "table", table2);
    target("food", table2.center(), 0.4, 1.0);
    target("person", {14.8, 12.5}, 1.0, 0.5);
    seats[id] = o_ + Vector2d(14.8, 12.8);
  }

  void corridors() {
    const double xw = west_ ? 0.0 : kExteriorHalf, xe = kTileWidth - (east_ ? 0.0 : kExteriorHalf);
    const double ys = south_ ? 0.0 : kExteriorHalf, yn = kTileHeight - (north_ ? 0.0 : kExteriorHalf);
    const double cx0 = 18.0 + kInteriorHalf, cx1 = 20.2 - kInteriorHalf;
    Polygon south;  // strip with the stub down to the south wall
    south.outer = {{xw, 4.45}, {cx0, 4.45}, {cx0, ys}, {cx1, ys}, {cx1, 4.45}, {xe, 4.45}, {xe, 6.55}, {xw, 6.55}};
    Polygon north;  // strip with the stub up to the north wall
    north.outer = {{xw, 17.45}, {xe, 17.45}, {xe, 19.55},  {cx1, 19.55},
                   {cx1, yn},   {cx0, yn},   {cx0, 19.55}, {xw, 19.55}};
    for (auto* poly_ptr : {&south, &north})
      for (auto& v : poly_ptr->outer) v += o_;
    location("corridor_south", symbol("corridor_south"), {south});
    location("corridor_north", symbol("corridor_north"), {north});
    location("corridor_central", symbol("corridor_central"), {poly({cx0 + 0.0, 6.55, cx1, 17.45})});
    seats[symbol("corridor_south")] = p(19.1, 5.5);
    seats[symbol("corridor_north")] = p(19.1, 18.5);
    seats[symbol("corridor_central")] = p(19.1, 12.0);
    // Lab windows onto the south corridor: a sill of 0.85 m (the laser sees the wall below, so
    // M2D has wall cells there); polygons over the wall's thickness so the prior lowers every
    // wall cell under the window.
    int n = 0;
    for (const auto& w : kLabWindows) {
      Structure s;
      s.kind = StructureKind::Window;
      s.id = symbol("window_" + std::to_string(++n) + "_robotics_lab");
      s.height_m = 0.85;
      s.polygon = poly({w[0], 6.6 - kInteriorHalf, w[1], 6.6 + kInteriorHalf});
      structures.push_back(s);
      wall_gaps_.push_back({{w[0], 6.6}, {w[1], 6.6}, kInteriorHalf});
    }
  }

  /// Wall structures: every wall line split at its openings and windows.
  void interior_walls() {
    int n = 0;
    for (const auto& w : walls) {
      const bool horizontal = std::abs(w.a.y() - w.b.y()) < 1e-9;
      const int axis = horizontal ? 0 : 1;
      double lo = std::min(w.a[axis], w.b[axis]), hi = std::max(w.a[axis], w.b[axis]);
      const double line = w.a[1 - axis];
      std::vector<std::pair<double, double>> gaps;
      for (const auto& g : wall_gaps_) {
        const bool g_horizontal = std::abs(g.a.y() - g.b.y()) < 1e-9;
        if (g_horizontal != horizontal || std::abs(g.a[1 - axis] - line) > 1e-9) continue;
        const double ga = std::min(g.a[axis], g.b[axis]), gb = std::max(g.a[axis], g.b[axis]);
        if (gb <= lo || ga >= hi) continue;
        gaps.emplace_back(ga, gb);
      }
      std::sort(gaps.begin(), gaps.end());
      double start = lo;
      auto emit = [&](double a, double b) {
        if (b - a < 1e-6) return;
        Structure s;
        s.kind = StructureKind::Wall;
        s.id = symbol("wall_" + std::to_string(++n));
        Vector2d pa = w.a, pb = w.a;
        pa[axis] = a;
        pb[axis] = b;
        s.line = world::LineString{o_ + pa, o_ + pb};
        structures.push_back(s);
      };
      for (const auto& [ga, gb] : gaps) {
        // Stop a quarter cell short of openings so that the line's cells stay in the wall.
        emit(start, ga - 0.0125);
        start = std::max(start, gb + 0.0125);
      }
      emit(start, hi);
    }
    for (auto& w : walls) {
      w.a += o_;
      w.b += o_;
    }
  }
};

/// Sets every cell whose centre lies in [x0, x1] × [y0, y1] (map metres) to `value`.
void fill(world::OccupancyMap& map, double x0, double y0, double x1, double y1, std::int8_t value) {
  const auto& g = map.geometry();
  const int i0 = std::max(0, static_cast<int>(std::ceil((x0 - g.origin.x()) / g.resolution - 0.5)));
  const int i1 = std::min(g.width - 1, static_cast<int>(std::floor((x1 - g.origin.x()) / g.resolution - 0.5)));
  const int j0 = std::max(0, static_cast<int>(std::ceil((y0 - g.origin.y()) / g.resolution - 0.5)));
  const int j1 = std::min(g.height - 1, static_cast<int>(std::floor((y1 - g.origin.y()) / g.resolution - 0.5)));
  for (int j = j0; j <= j1; ++j)
    for (int i = i0; i <= i1; ++i) map.set_value(i, j, value);
}

/// Fills the band of half width `half` around the axis-aligned segment a–b, extended by `extend`.
void fill_band(world::OccupancyMap& map, const Vector2d& a, const Vector2d& b, double half, double extend,
               std::int8_t value) {
  const double x0 = std::min(a.x(), b.x()), x1 = std::max(a.x(), b.x());
  const double y0 = std::min(a.y(), b.y()), y1 = std::max(a.y(), b.y());
  if (y1 - y0 < 1e-9)
    fill(map, x0 - extend, y0 - half, x1 + extend, y1 + half, value);
  else
    fill(map, x0 - half, y0 - extend, x1 + half, y1 + extend, value);
}

/// The tiles' grid: columns × rows for K tiles, as square as possible.
std::pair<int, int> grid_of(int k) {
  const int cols = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(k)) - 1e-9));
  const int rows = (k + cols - 1) / cols;
  return {cols, rows};
}

void make_truth(Building& b, const std::map<std::string, Vector2d>& seats, const BuildingOptions& options) {
  std::mt19937_64 rng(options.seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  auto& truth = b.truth;
  // Doors: each closed with the given probability; at least one closed, at least one open.
  std::vector<bool> closed(b.doors.size());
  for (std::size_t i = 0; i < b.doors.size(); ++i) closed[i] = u(rng) < options.door_closed_probability;
  if (!b.doors.empty()) {
    if (std::none_of(closed.begin(), closed.end(), [](bool c) { return c; })) closed[rng() % closed.size()] = true;
    if (std::all_of(closed.begin(), closed.end(), [](bool c) { return c; })) closed[rng() % closed.size()] = false;
  }
  for (std::size_t i = 0; i < b.doors.size(); ++i)
    if (closed[i]) truth.closed_doors.push_back(b.doors[i].id);
  // People with an office: at their desk or away; at least one of each.
  std::vector<const world::Person*> staff;
  for (const auto& p : b.knowledge.people)
    if (p.office && seats.count(*p.office)) staff.push_back(&p);
  std::vector<bool> present(staff.size());
  for (std::size_t i = 0; i < staff.size(); ++i) present[i] = u(rng) < options.person_present_probability;
  if (!staff.empty()) {
    if (std::none_of(present.begin(), present.end(), [](bool c) { return c; })) present[rng() % staff.size()] = true;
    if (std::all_of(present.begin(), present.end(), [](bool c) { return c; })) present[rng() % staff.size()] = false;
  }
  std::uniform_real_distribution<double> jitter(-0.1, 0.1);
  for (std::size_t i = 0; i < staff.size(); ++i) {
    const Vector2d seat = seats.at(*staff[i]->office);
    const double jx = jitter(rng), jy = jitter(rng);
    if (present[i])
      truth.people_present.push_back({staff[i]->name, *staff[i]->office, seat + Vector2d(jx, jy), 1.7});
    else
      truth.people_absent.push_back(staff[i]->name);
  }
  // People without an office in the breakout area; a visitor in the kitchen.
  for (const auto& p : b.knowledge.people)
    if (!p.office && u(rng) < 0.5)
      truth.people_present.push_back({p.name, "breakout_area", seats.at("breakout_area"), 1.7});
  if (u(rng) < 0.5) truth.people_present.push_back({"", "kitchen", seats.at("kitchen"), 1.65});
  // Objects of the first tile that the prior models (Point targets of a class of its table):
  // each present with probability 1/2.
  const auto classes = world::PriorOptions::default_object_classes();
  auto location_of = [&](const Vector2d& at) {
    for (const auto& l : b.semantics.locations)
      if (world::contains(l.area, at)) return l.id;
    return std::string();
  };
  for (const auto& t : b.semantics.targets) {
    if (!t.point || !classes.count(t.target) || t.target == "default") continue;
    if (t.point->x() > kTileWidth || t.point->y() > kTileHeight) continue;
    truth.objects.push_back({t.target, location_of(*t.point), *t.point, u(rng) < 0.5, true});
  }
  // A mobile whiteboard in the breakout area that the prior knows nothing about.
  truth.objects.push_back({"whiteboard", "breakout_area", {16.1, 7.7}, true, false});
}

}  // namespace

Validation BuildingOptions::validate() const {
  if (scale < 1 || scale > 1024) return invalid("scale", "must be in [1, 1024]");
  if (!(resolution_m > 0.0) || std::abs(std::round(0.05 / resolution_m) * resolution_m - 0.05) > 1e-9)
    return invalid("resolution_m", "must divide 0.05 m");
  if (!(door_closed_probability >= 0.0 && door_closed_probability <= 1.0))
    return invalid("door_closed_probability", "must be in [0, 1]");
  if (!(person_present_probability >= 0.0 && person_present_probability <= 1.0))
    return invalid("person_present_probability", "must be in [0, 1]");
  return std::nullopt;
}

Building generate_building(const world::KnowledgeBaseContents& tables, const BuildingOptions& options) {
  throw_if_invalid(options.validate(), "BuildingOptions");
  Building b;
  b.tiles = options.scale;
  std::tie(b.tiles_x, b.tiles_y) = grid_of(options.scale);
  b.knowledge = tables;
  std::map<std::string, world::LocationEntry> names;
  for (const auto& l : tables.locations) names[l.symbol] = l;

  world::MapGeometry g;
  g.resolution = options.resolution_m;
  g.origin = {-1.0, -1.0};
  g.width = static_cast<int>(std::lround((b.tiles_x * kTileWidth + 2.0) / g.resolution));
  g.height = static_cast<int>(std::lround((b.tiles_y * kTileHeight + 2.0) / g.resolution));
  b.map = world::OccupancyMap(g, world::kUnknownValue);

  auto exists = [&](int tx, int ty) {
    return tx >= 0 && ty >= 0 && tx < b.tiles_x && ty < b.tiles_y && ty * b.tiles_x + tx < b.tiles;
  };
  std::vector<TileBuilder> tiles;
  std::map<std::string, Vector2d> seats;
  for (int t = 0; t < b.tiles; ++t) {
    const int tx = t % b.tiles_x, ty = t / b.tiles_x;
    tiles.emplace_back(t, Vector2d(tx * kTileWidth, ty * kTileHeight), exists(tx - 1, ty), exists(tx + 1, ty),
                       exists(tx, ty - 1), exists(tx, ty + 1), names);
    tiles.back().build();
    auto& tile = tiles.back();
    seats.insert(tile.seats.begin(), tile.seats.end());
    for (auto& l : tile.locations) b.semantics.locations.push_back(std::move(l));
    for (auto& x : tile.targets) b.semantics.targets.push_back(std::move(x));
    for (auto& s : tile.structures) b.semantics.structures.push_back(std::move(s));
    for (auto& d : tile.doors) b.doors.push_back(std::move(d));
    for (auto& e : tile.added_locations) b.knowledge.locations.push_back(std::move(e));
  }
  // Every location of the tables must be in the layout.
  for (const auto& l : tables.locations)
    if (!b.semantics.find_location(l.symbol))
      throw InvalidArgument("tables", "location '" + l.symbol + "' is not part of the example layout");

  // M2D: interiors free, then walls, then openings.
  for (int t = 0; t < b.tiles; ++t) {
    const double x0 = (t % b.tiles_x) * kTileWidth, y0 = (t / b.tiles_x) * kTileHeight;
    fill(b.map, x0, y0, x0 + kTileWidth, y0 + kTileHeight, world::kFreeValue);
  }
  for (const auto& tile : tiles)
    for (const auto& w : tile.walls) fill_band(b.map, w.a, w.b, w.half, w.half, world::kOccupiedValue);
  for (const auto& tile : tiles)
    for (const auto& c : tile.openings) fill_band(b.map, c.a, c.b, c.half, 0.0, world::kFreeValue);

  make_truth(b, seats, options);
  return b;
}

world::VoxelMap build_ground_truth(const Building& building, const world::PriorOptions& prior) {
  world::SemanticMap semantics = building.semantics;
  const std::set<std::string> closed(building.truth.closed_doors.begin(), building.truth.closed_doors.end());
  for (auto& s : semantics.structures)
    if (s.kind == StructureKind::Door && closed.count(s.id)) s.open = false;
  world::VoxelMap truth = world::build_prior(building.map, semantics, prior);

  // Absent objects: free the voxels the prior gave them. The prior samples furniture before
  // object targets, so the prior without object targets has the same walls and furniture and
  // differs exactly by the objects' voxels; each of those belongs to the nearest object centre.
  std::vector<const ObjectPresence*> modelled;
  bool any_absent = false;
  for (const auto& o : building.truth.objects)
    if (o.in_prior && prior.classes.count(o.object)) {
      modelled.push_back(&o);
      any_absent |= !o.present;
    }
  if (any_absent) {
    // Only the region around the objects matters: crop M2D to it (the structures stay, in order,
    // so that the furniture samples are the same; outside the crop they cover no cell).
    world::BoundingBox region;
    for (const auto* o : modelled) {
      region.extend(o->center - Vector2d(1.0, 1.0));
      region.extend(o->center + Vector2d(1.0, 1.0));
    }
    const auto& g = building.map.geometry();
    const Eigen::Vector2i lo = g.world_to_cell(region.min).cwiseMax(0);
    const Eigen::Vector2i hi = g.world_to_cell(region.max).cwiseMin(Eigen::Vector2i(g.width - 1, g.height - 1));
    world::MapGeometry cg = g;
    cg.width = hi.x() - lo.x() + 1;
    cg.height = hi.y() - lo.y() + 1;
    cg.origin = g.origin + g.resolution * lo.cast<double>();
    world::OccupancyMap crop(cg);
    for (int cy = 0; cy < cg.height; ++cy)
      for (int cx = 0; cx < cg.width; ++cx) crop.set_value(cx, cy, building.map.value(cx + lo.x(), cy + lo.y()));
    world::SemanticMap bare = semantics;
    std::erase_if(bare.targets, [&](const TargetPrior& t) { return t.point && prior.classes.count(t.target); });
    const world::VoxelMap base = world::build_prior(crop, bare, prior);
    world::Box3 box;
    box.min = {region.min.x(), region.min.y(), -1e3};
    box.max = {region.max.x(), region.max.y(), 1e3};
    std::vector<Eigen::Vector3d> remove;
    truth.for_each_occupied_in(box, [&](const octomap::OcTreeKey& key, const Eigen::Vector3d& c) {
      if (base.key_state(key) == world::VoxelState::Occupied) return;
      const ObjectPresence* nearest = nullptr;
      double best = 1.0;  // metres: objects are far smaller
      for (const auto* o : modelled) {
        const double d = (c.head<2>() - o->center).lpNorm<Eigen::Infinity>();
        if (d < best) best = d, nearest = o;
      }
      if (nearest && !nearest->present) remove.push_back(c);
    });
    // Marked free (the truth knows the space is empty); octomap's deleteNode asserts on pruned trees.
    for (const auto& c : remove) truth.set_occupied(c, false);
  }

  // Additions: people and the breakout whiteboard as occupied boxes.
  const double res = truth.resolution();
  auto box = [&](const Vector2d& c, double hx, double hy, double z0, double z1) {
    for (double x = c.x() - hx + 0.5 * res; x < c.x() + hx; x += res)
      for (double y = c.y() - hy + 0.5 * res; y < c.y() + hy; y += res)
        for (double z = prior.floor_z_m + z0 + 0.5 * res; z < prior.floor_z_m + z1; z += res)
          truth.set_occupied({x, y, z});
  };
  for (const auto& p : building.truth.people_present) box(p.center, 0.2, 0.2, 0.0, p.height_m);
  for (const auto& o : building.truth.objects)
    if (!o.in_prior && o.object == "whiteboard") box(o.center, 0.9, 0.05, 0.0, 1.9);
  truth.octree().updateInnerOccupancy();
  truth.octree().prune();
  return truth;
}

std::string ground_truth_json(const Building& building) {
  using json = nlohmann::ordered_json;
  auto xy = [](const Vector2d& v) { return json::array({v.x(), v.y()}); };
  json doors = json::array();
  const std::set<std::string> closed(building.truth.closed_doors.begin(), building.truth.closed_doors.end());
  for (const auto& d : building.doors)
    doors.push_back({{"id", d.id},
                     {"location", d.location},
                     {"state", closed.count(d.id) ? "closed" : "open"},
                     {"prior_state", "open"},
                     {"line", json::array({xy(d.a), xy(d.b)})}});
  json present = json::array();
  for (const auto& p : building.truth.people_present)
    present.push_back({{"name", p.person},
                       {"location", p.location},
                       {"center", xy(p.center)},
                       {"size_m", json::array({0.4, 0.4, p.height_m})}});
  json objects = json::array();
  for (const auto& o : building.truth.objects)
    objects.push_back({{"object", o.object},
                       {"location", o.location},
                       {"center", xy(o.center)},
                       {"present", o.present},
                       {"in_prior", o.in_prior}});
  json j = {{"format", "qaview-ground-truth"},
            {"version", 1},
            {"frame", "map"},
            {"closed_doors", building.truth.closed_doors},
            {"doors", doors},
            {"people_present", present},
            {"people_absent", building.truth.people_absent},
            {"objects", objects}};
  return j.dump(2) + "\n";
}

void write_building(const Building& building, const std::filesystem::path& dir, const world::PriorOptions& prior) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw IoError(dir.string(), "cannot create folder: " + ec.message());
  world::save_occupancy_map(building.map, dir / "floor.yaml");
  world::save_semantic_map(building.semantics, dir / "floor.geojson");
  world::write_knowledge_base(building.knowledge, dir / "knowledge.sqlite");
  const world::CameraParameters cam;
  const world::RobotParameters robot;
  std::ostringstream manifest;
  manifest << "# The example office floor, generated by qaview-make-building.\n"
           << "map: floor.yaml\nsemantics: floor.geojson\nknowledge: knowledge.sqlite\n"
           << "camera: {height_m: " << cam.height_m << ", hfov_deg: " << cam.hfov_deg << ", vfov_deg: " << cam.vfov_deg
           << ", rays_h: " << cam.rays_h << ", rays_v: " << cam.rays_v << ", max_range_m: " << cam.max_range_m
           << ", pitch_deg: " << cam.pitch_deg << ", yaws: " << cam.yaws << "}\n"
           << "robot: {radius_m: " << robot.radius_m << "}\n";
  write_text_atomically(dir / "world.yaml", manifest.str());
  build_ground_truth(building, prior).save(dir / "truth.bt");
  write_text_atomically(dir / "truth.json", ground_truth_json(building));
}

}  // namespace qaview::examples
