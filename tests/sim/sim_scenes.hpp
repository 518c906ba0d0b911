#pragma once
// Hand-made true worlds for the sim tests: solid boxes of 0.05 m voxels with labels, the M2D that
// a laser would have mapped (the boxes marked `in_map`), and an independent collision check.

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <unordered_set>
#include <vector>

#include <Eigen/Core>

#include "qaview/sim/true_world.hpp"
#include "qaview/sim/truth_labels.hpp"
#include "qaview/world/occupancy_map.hpp"
#include "qaview/world/semantic_map.hpp"

namespace qaview::test {

/// A floor of width × height metres (origin (0, 0), 0.05 m cells), free in M2D, with solid boxes.
class SimScene {
public:
  static constexpr double kRes = 0.05;

  SimScene(double width_m, double height_m) : width_(width_m), height_(height_m) {}

  /// A solid box [lo, hi) in metres (multiples of 0.05), labelled `instance` of class `cls`; with
  /// `in_map` its footprint is occupied in M2D (a wall the laser saw; not a closed door or a person).
  void add(Eigen::Vector3d lo, Eigen::Vector3d hi, std::string instance, std::string cls, bool in_map = true) {
    boxes_.push_back({lo, hi, std::move(instance), std::move(cls), in_map});
  }
  /// A 2 m wall from (x0, y0) to (x1, y1) (axis-aligned footprint corners), in M2D.
  void wall(double x0, double y0, double x1, double y1) { add({x0, y0, 0.0}, {x1, y1, 2.0}, "wall", "wall"); }
  /// A floor layer z in [-0.05, 0) over the whole map.
  void floor() { add({0, 0, -kRes}, {width_, height_, 0.0}, "floor", "floor", false); }

  world::OccupancyMap map() const {
    world::MapGeometry g;
    g.width = static_cast<int>(std::lround(width_ / kRes));
    g.height = static_cast<int>(std::lround(height_ / kRes));
    g.resolution = kRes;
    world::OccupancyMap m(g, world::kFreeValue);
    for (const auto& b : boxes_) {
      if (!b.in_map) continue;
      for (int cy = key(b.lo.y()); cy < key(b.hi.y()); ++cy)
        for (int cx = key(b.lo.x()); cx < key(b.hi.x()); ++cx)
          if (g.contains(cx, cy)) m.set_value(cx, cy, world::kOccupiedValue);
    }
    return m;
  }

  /// The truth with labels (or without), with the given caster.
  std::shared_ptr<sim::TrueWorld> truth(
      bool with_labels = true, visibility::RayCasterBackend backend = visibility::RayCasterBackend::Embree) const {
    world::VoxelMap voxels(kRes);
    sim::TruthLabelsBuilder labels(kRes);
    for (const auto& b : boxes_) {
      for (int x = key(b.lo.x()); x < key(b.hi.x()); ++x)
        for (int y = key(b.lo.y()); y < key(b.hi.y()); ++y)
          for (int z = key(b.lo.z()); z < key(b.hi.z()); ++z)
            voxels.set_occupied({(x + 0.5) * kRes, (y + 0.5) * kRes, (z + 0.5) * kRes});
      const auto id =
          labels.find_instance(b.instance) ? *labels.find_instance(b.instance) : labels.add_instance(b.instance, b.cls);
      labels.paint({k(b.lo.x()), k(b.lo.y()), k(b.lo.z())}, {k(b.hi.x()), k(b.hi.y()), k(b.hi.z())}, id);
    }
    voxels.octree().updateInnerOccupancy();
    std::optional<sim::TruthLabels> l;
    if (with_labels) l = labels.build();
    return std::make_shared<sim::TrueWorld>(std::move(voxels), std::move(l), backend);
  }

  world::SemanticMap semantics;

private:
  struct Box {
    Eigen::Vector3d lo, hi;
    std::string instance, cls;
    bool in_map;
  };
  static int key(double v) { return static_cast<int>(std::lround(v / kRes)); }
  static std::uint32_t k(double v) { return static_cast<std::uint32_t>(key(v) + 32768); }

  double width_, height_;
  std::vector<Box> boxes_;
};

/// A rectangular location.
inline world::Location rect_location(std::string id, double x0, double y0, double x1, double y1, bool accessible) {
  world::Location l;
  l.id = std::move(id);
  l.accessible = accessible;
  l.area = {world::Polygon{{{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}, {}}};
  return l;
}

/// Independent of the simulator's own check: the true occupied columns between z_lo and z_hi
/// (voxel boxes reaching into that band), and the exact distance from a point to the nearest.
class TrueFootprint {
public:
  TrueFootprint(const sim::TrueWorld& truth, double z_lo, double z_hi) : res_(truth.resolution()) {
    const double h = 0.5 * res_;
    truth.voxels().for_each_occupied([&](const octomap::OcTreeKey& k, const Eigen::Vector3d& c) {
      if (c.z() + h > z_lo + 1e-9 && c.z() - h < z_hi) columns_.insert(std::uint32_t{k[0]} << 16 | k[1]);
    });
  }
  /// Distance from (x, y) to the nearest true column's square, up to `reach` metres.
  double clearance(double x, double y, double reach = 0.6) const {
    const int cx = static_cast<int>(std::floor(x / res_)) + 32768, cy = static_cast<int>(std::floor(y / res_)) + 32768;
    const int r = static_cast<int>(std::ceil(reach / res_)) + 1;
    double best = reach;
    for (int ky = cy - r; ky <= cy + r; ++ky)
      for (int kx = cx - r; kx <= cx + r; ++kx) {
        if (!columns_.count(static_cast<std::uint32_t>(kx) << 16 | static_cast<std::uint32_t>(ky))) continue;
        const double x0 = (kx - 32768) * res_, y0 = (ky - 32768) * res_;
        const double dx = std::max({0.0, x0 - x, x - (x0 + res_)}), dy = std::max({0.0, y0 - y, y - (y0 + res_)});
        best = std::min(best, std::hypot(dx, dy));
      }
    return best;
  }

private:
  double res_;
  std::unordered_set<std::uint32_t> columns_;
};

}  // namespace qaview::test
