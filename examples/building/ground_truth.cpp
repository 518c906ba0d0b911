// The example building's ground truth: what the seed draws (doors, people, objects, blinds, a
// visitor in a doorway), the true voxels with their labels, and truth.json.
#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <set>

#include <nlohmann/json.hpp>

#include "building_detail.hpp"
#include "building_generator.hpp"
#include "qaview/core/error.hpp"

namespace qaview::examples {
namespace {

using Eigen::Vector2d;
using world::PriorSource;
using world::StructureKind;
using world::TargetPrior;

constexpr double kKeyOffset = 32768.0;  // key of the voxel [0, res) on each axis (octree depth 16)

/// Keys of the voxels whose centre coordinate lies in [a, b) (the prior's rule), clipped.
std::pair<std::uint32_t, std::uint32_t> key_range(double a, double b, double res) {
  auto k = [&](double v) {
    return static_cast<std::uint32_t>(std::clamp(std::ceil(v / res - 0.5) + kKeyOffset, 0.0, 65536.0));
  };
  return {k(a), k(b)};
}

/// The location containing a point, or empty.
std::string location_of(const world::SemanticMap& semantics, const Vector2d& at) {
  for (const auto& l : semantics.locations)
    if (world::contains(l.area, at)) return l.id;
  return {};
}

/// Names an instance `base`, or `base#2`, `base#3` … when taken.
std::string unique_name(std::map<std::string, int>& used, const std::string& base) {
  // `#` never appears in a location id, so `stapler_reception#2` cannot meet the first stapler of
  // a room `reception_2` of another tile.
  const int n = ++used[base];
  return n == 1 ? base : base + "#" + std::to_string(n);
}

/// Sets the voxels with keys min .. max − 1 occupied (lazily; the caller updates the inner nodes).
void set_keys(world::VoxelMap& m, const std::array<std::uint32_t, 3>& min, const std::array<std::uint32_t, 3>& max) {
  const float v = m.octree().getClampingThresMaxLog();
  for (std::uint32_t x = min[0]; x < max[0]; ++x)
    for (std::uint32_t y = min[1]; y < max[1]; ++y)
      for (std::uint32_t z = min[2]; z < max[2]; ++z)
        m.octree().setNodeValue(octomap::OcTreeKey(static_cast<octomap::key_type>(x), static_cast<octomap::key_type>(y),
                                                   static_cast<octomap::key_type>(z)),
                                v, /*lazy_eval=*/true);
}

/// Paints the prior's boxes with what wrote them: the M2D walls and wall structures as `wall`,
/// windows' walls as `window_frame`, doors, furniture and object targets as themselves. Boxes of
/// absent objects are painted under the others, so a voxel they share with furniture stays the
/// furniture's (the truth keeps it), and one they do not share is freed later.
void paint_prior(sim::TruthLabelsBuilder& labels, const Building& building, const world::SemanticMap& semantics,
                 const world::PriorOptions& prior, const std::vector<world::PriorSourceBox>& sources) {
  const auto object_names = object_instance_names(building, prior);
  std::set<std::size_t> absent;
  for (const auto& o : building.truth.objects)
    if (o.in_prior && !o.present) absent.insert(o.target);
  const sim::InstanceId wall = labels.add_instance("wall", "wall");
  std::map<std::pair<int, std::uint32_t>, sim::InstanceId> ids;  // (kind, index) → instance
  for (const auto& b : sources) {
    const std::array<std::uint32_t, 3> lo{b.min[0], b.min[1], b.min[2]};
    sim::Paint mode = sim::Paint::Over;
    sim::InstanceId id = wall;
    if (b.source.kind == PriorSource::Kind::Structure) {
      const world::Structure& s = semantics.structures[b.source.index];
      auto [it, added] = ids.try_emplace({1, b.source.index}, 0);
      if (added) {
        const std::string name = s.id.empty() ? "structure_" + std::to_string(b.source.index) : s.id;
        switch (s.kind) {
          case StructureKind::Wall:
            it->second = wall;
            break;
          case StructureKind::Window:
            it->second = labels.add_instance(name, "window_frame");
            break;
          case StructureKind::Door:
            it->second = labels.add_instance(name, "door");
            break;
          case StructureKind::Furniture:
            it->second = labels.add_instance(name, s.object_class.empty() ? "furniture" : s.object_class);
            break;
        }
      }
      id = it->second;
    } else if (b.source.kind == PriorSource::Kind::Target) {
      auto [it, added] = ids.try_emplace({2, b.source.index}, 0);
      if (added)
        it->second = labels.add_instance(object_names[b.source.index], semantics.targets[b.source.index].target);
      id = it->second;
      if (absent.count(b.source.index)) mode = sim::Paint::Under;
    }
    labels.paint(lo, b.max, id, mode);
  }
}

/// The label instance of every person present: their name, or `visitor_<location>` /
/// `visitor_<door id>` for visitors (`#2` … for repeats).
std::vector<std::string> person_instance_names(const Building& building) {
  std::map<std::string, int> used;
  std::vector<std::string> names;
  for (const auto& p : building.truth.people_present)
    names.push_back(
        unique_name(used, p.person.empty() ? "visitor_" + (p.doorway.empty() ? p.location : p.doorway) : p.person));
  return names;
}

/// The label instance of every object the prior does not know (index = truth.objects index;
/// empty for the others): `<object>_<location>`.
std::vector<std::string> addition_instance_names(const Building& building) {
  std::map<std::string, int> used;
  std::vector<std::string> names;
  for (const auto& o : building.truth.objects)
    names.push_back(o.in_prior ? std::string() : unique_name(used, o.object + "_" + o.location));
  return names;
}

}  // namespace

namespace detail {

void draw_ground_truth(Building& b, const std::map<std::string, Vector2d>& seats, const BuildingOptions& options) {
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
      truth.people_present.push_back({staff[i]->name, *staff[i]->office, seat + Vector2d(jx, jy), 1.7, ""});
    else
      truth.people_absent.push_back(staff[i]->name);
  }
  // People without an office in the breakout area; a visitor in the kitchen.
  for (const auto& p : b.knowledge.people)
    if (!p.office && u(rng) < 0.5)
      truth.people_present.push_back({p.name, "breakout_area", seats.at("breakout_area"), 1.7, ""});
  if (u(rng) < 0.5) truth.people_present.push_back({"", "kitchen", seats.at("kitchen"), 1.65, ""});
  // Objects of the first tile that the prior models (Point targets of a class of its table):
  // each present with probability 1/2.
  const auto classes = world::PriorOptions::default_object_classes();
  auto location_of = [&](const Vector2d& at) {
    for (const auto& l : b.semantics.locations)
      if (world::contains(l.area, at)) return l.id;
    return std::string();
  };
  for (std::size_t i = 0; i < b.semantics.targets.size(); ++i) {
    const auto& t = b.semantics.targets[i];
    if (!t.point || !classes.count(t.target) || t.target == "default") continue;
    if (t.point->x() > kTileWidth || t.point->y() > kTileHeight) continue;
    truth.objects.push_back({t.target, location_of(*t.point), *t.point, u(rng) < 0.5, true, i});
  }
  // A mobile whiteboard in the breakout area that the prior knows nothing about.
  truth.objects.push_back({"whiteboard", "breakout_area", {16.1, 7.7}, true, false, static_cast<std::size_t>(-1)});
  // Drawn after everything above, so that a seed's doors, people and objects stay as they were.
  // Blinds: each window's down with the given probability.
  for (const auto& w : b.windows)
    if (u(rng) < options.blinds_down_probability) truth.blinds_down.push_back(w.id);
  // A visitor standing in the middle of one open doorway.
  if (u(rng) < options.doorway_person_probability) {
    std::vector<const DoorRecord*> open;
    for (std::size_t i = 0; i < b.doors.size(); ++i)
      if (!closed[i]) open.push_back(&b.doors[i]);
    if (!open.empty()) {
      const DoorRecord& d = *open[rng() % open.size()];
      truth.people_present.push_back({"", d.location, 0.5 * (d.a + d.b), 1.7, d.id});
    }
  }
}

}  // namespace detail

std::vector<std::string> object_instance_names(const Building& building, const world::PriorOptions& prior) {
  std::vector<std::string> names(building.semantics.targets.size());
  std::map<std::string, int> used;
  for (std::size_t i = 0; i < names.size(); ++i) {
    const TargetPrior& t = building.semantics.targets[i];
    if (!t.point || prior.non_object_targets.count(t.target)) continue;
    const std::string where = location_of(building.semantics, *t.point);
    names[i] = unique_name(used, t.target + "_" + (where.empty() ? "outside" : where));
  }
  return names;
}

namespace {

/// The truth, and its labels when `labels` is given.
world::VoxelMap make_truth(const Building& building, const world::PriorOptions& prior,
                           sim::TruthLabelsBuilder* labels) {
  world::SemanticMap semantics = building.semantics;
  const std::set<std::string> closed(building.truth.closed_doors.begin(), building.truth.closed_doors.end());
  for (auto& s : semantics.structures)
    if (s.kind == StructureKind::Door && closed.count(s.id)) s.open = false;
  std::vector<world::PriorSourceBox> sources;
  world::VoxelMap truth = world::build_prior(building.map, semantics, prior, labels ? &sources : nullptr);
  const double res = truth.resolution();
  if (labels) paint_prior(*labels, building, semantics, prior, sources);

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
    for (const auto& c : remove) {
      truth.set_occupied(c, false);
      if (labels) labels->erase(*truth.key(c));
    }
  }

  // Additions: people and the breakout whiteboard as occupied boxes (voxels holding the sample
  // points spaced one voxel apart from a corner, so the same eight voxels across a 0.4 m person).
  auto box = [&](const Vector2d& c, double hx, double hy, double z0, double z1, const std::string& name,
                 const std::string& cls) {
    std::array<std::uint32_t, 3> lo{65536, 65536, 65536}, hi{0, 0, 0};
    for (double x = c.x() - hx + 0.5 * res; x < c.x() + hx; x += res)
      for (double y = c.y() - hy + 0.5 * res; y < c.y() + hy; y += res)
        for (double z = prior.floor_z_m + z0 + 0.5 * res; z < prior.floor_z_m + z1; z += res) {
          truth.set_occupied({x, y, z});
          const auto k = *truth.key({x, y, z});
          for (unsigned a = 0; a < 3; ++a)
            lo[a] = std::min<std::uint32_t>(lo[a], k[a]), hi[a] = std::max<std::uint32_t>(hi[a], k[a] + 1u);
        }
    if (labels) labels->paint(lo, hi, labels->add_instance(name, cls));
  };
  const auto people = person_instance_names(building);
  for (std::size_t i = 0; i < people.size(); ++i) {
    const auto& p = building.truth.people_present[i];
    box(p.center, 0.2, 0.2, 0.0, p.height_m, people[i], "person");
  }
  const auto added = addition_instance_names(building);
  for (std::size_t i = 0; i < added.size(); ++i) {
    const auto& o = building.truth.objects[i];
    if (!o.in_prior && o.object == "whiteboard") box(o.center, 0.9, 0.05, 0.0, 1.9, added[i], "whiteboard");
  }
  // Blinds that are down: one voxel layer in the opening, on the room's side of the wall line.
  const std::set<std::string> down(building.truth.blinds_down.begin(), building.truth.blinds_down.end());
  for (const auto& w : building.windows) {
    if (!down.count(w.id)) continue;
    const double y0 = w.room_side > 0 ? w.a.y() : w.a.y() - res, y1 = y0 + res;
    const auto [kx0, kx1] = key_range(std::min(w.a.x(), w.b.x()), std::max(w.a.x(), w.b.x()), res);
    const auto [ky0, ky1] = key_range(y0 + 1e-9, y1 + 1e-9, res);
    const auto [kz0, kz1] = key_range(prior.floor_z_m + w.sill_m, prior.floor_z_m + prior.wall_height_m, res);
    set_keys(truth, {kx0, ky0, kz0}, {kx1, ky1, kz1});
    if (labels) labels->paint({kx0, ky0, kz0}, {kx1, ky1, kz1}, labels->add_instance("blinds_" + w.id, "blinds"));
  }
  // The floor: one voxel layer just below floor_z_m under every known (free or occupied) cell.
  const auto& g = building.map.geometry();
  const auto [kz0, kz1] = key_range(prior.floor_z_m - res, prior.floor_z_m, res);
  const sim::InstanceId floor = labels ? labels->add_instance("floor", "floor") : 0;
  for (int cy = 0; cy < g.height; ++cy) {
    const double y = g.origin.y() + cy * g.resolution;
    const auto [ky0, ky1] = key_range(y, y + g.resolution, res);
    for (int cx = 0; cx < g.width;) {
      if (building.map.state(cx, cy) == world::CellState::Unknown) {
        ++cx;
        continue;
      }
      int end = cx;
      while (end < g.width && building.map.state(end, cy) != world::CellState::Unknown) ++end;
      const double x0 = g.origin.x() + cx * g.resolution, x1 = g.origin.x() + end * g.resolution;
      const auto [kx0, kx1] = key_range(x0, x1, res);
      set_keys(truth, {kx0, ky0, kz0}, {kx1, ky1, kz1});
      if (labels) labels->paint({kx0, ky0, kz0}, {kx1, ky1, kz1}, floor);
      cx = end;
    }
  }
  truth.octree().updateInnerOccupancy();
  truth.octree().prune();
  return truth;
}

}  // namespace

world::VoxelMap build_ground_truth(const Building& building, const world::PriorOptions& prior) {
  return make_truth(building, prior, nullptr);
}

LabelledTruth build_labelled_truth(const Building& building, const world::PriorOptions& prior) {
  sim::TruthLabelsBuilder labels(prior.resolution_m);
  world::VoxelMap voxels = make_truth(building, prior, &labels);
  return {std::move(voxels), labels.build()};
}

std::string ground_truth_json(const Building& building, const world::PriorOptions& prior) {
  using json = nlohmann::ordered_json;
  auto xy = [](const Vector2d& v) { return json::array({v.x(), v.y()}); };
  json doors = json::array();
  const std::set<std::string> closed(building.truth.closed_doors.begin(), building.truth.closed_doors.end());
  for (const auto& d : building.doors)
    doors.push_back({{"id", d.id},
                     {"location", d.location},
                     {"state", closed.count(d.id) ? "closed" : "open"},
                     {"prior_state", "open"},
                     {"line", json::array({xy(d.a), xy(d.b)})},
                     {"instance", d.id}});
  json windows = json::array();
  const std::set<std::string> down(building.truth.blinds_down.begin(), building.truth.blinds_down.end());
  for (const auto& w : building.windows)
    windows.push_back({{"id", w.id},
                       {"location", w.location},
                       {"line", json::array({xy(w.a), xy(w.b)})},
                       {"sill_m", w.sill_m},
                       {"blinds", down.count(w.id) ? "down" : "up"},
                       {"instance", w.id},
                       {"blinds_instance", down.count(w.id) ? json("blinds_" + w.id) : json(nullptr)}});
  json present = json::array();
  const auto people = person_instance_names(building);
  for (std::size_t i = 0; i < building.truth.people_present.size(); ++i) {
    const auto& p = building.truth.people_present[i];
    json e = {{"name", p.person},
              {"location", p.location},
              {"center", xy(p.center)},
              {"size_m", json::array({0.4, 0.4, p.height_m})},
              {"instance", people[i]}};
    if (!p.doorway.empty()) e["doorway"] = p.doorway;
    present.push_back(std::move(e));
  }
  json objects = json::array();
  const auto object_names = object_instance_names(building, prior);
  const auto added_names = addition_instance_names(building);
  for (std::size_t i = 0; i < building.truth.objects.size(); ++i) {
    const auto& o = building.truth.objects[i];
    objects.push_back({{"object", o.object},
                       {"location", o.location},
                       {"center", xy(o.center)},
                       {"present", o.present},
                       {"in_prior", o.in_prior},
                       {"instance", o.in_prior ? object_names.at(o.target) : added_names[i]}});
  }
  json j = {
      {"format", "qaview-ground-truth"},
      {"version", 1},
      {"frame", "map"},
      {"labels", "truth.labels"},
      {"floor", {{"z_m", json::array({prior.floor_z_m - prior.resolution_m, prior.floor_z_m})}, {"instance", "floor"}}},
      {"closed_doors", building.truth.closed_doors},
      {"blinds_down", building.truth.blinds_down},
      {"doors", doors},
      {"windows", windows},
      {"people_present", present},
      {"people_absent", building.truth.people_absent},
      {"objects", objects}};
  return j.dump(2) + "\n";
}

}  // namespace qaview::examples
