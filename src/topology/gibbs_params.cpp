// Reading the original system's topology parameter file into GibbsOptions.

#include <cstdint>
#include <limits>
#include <string>
#include <variant>
#include <vector>

#include "core/detail/text_input.hpp"
#include "core/detail/yaml_fields.hpp"
#include "qaview/core/error.hpp"
#include "qaview/topology/gibbs_sampler.hpp"

namespace qaview::topology {
namespace {

/// A key of the file and the GibbsOptions field it sets (nullptr: accepted and ignored).
struct Key {
  const char* name;
  const char* field;  // GibbsOptions::validate()'s name of the field
  std::variant<std::monostate, double*, int*, std::uint64_t*> target;
};

std::vector<Key> keys(GibbsOptions& o) {
  return {{"min_obstacle_dist", "potentials.robot_radius_m", &o.potentials.robot_radius_m},
          {"optimal_view_dist", "potentials.view_distance_m", &o.potentials.view_distance_m},
          {"min_voronoi_dist", "skeleton.min_voronoi_dist_m", &o.skeleton.min_voronoi_dist_m},
          {"obstacle_cost_scaling", "potentials.obstacle_scaling", &o.potentials.obstacle_scaling},
          {"view_cost_scaling", "potentials.view_scaling", &o.potentials.view_scaling},
          {"center_cost_scaling", "potentials.center_scaling", &o.potentials.center_scaling},
          {"obstacle_cost_weight", "", std::monostate{}},
          {"view_cost_weight", "", std::monostate{}},
          {"center_cost_weight", "", std::monostate{}},
          {"neighbourhood_radius", "neighbourhood_radius_m", &o.neighbourhood_radius_m},
          {"empty_potential", "empty_potential", &o.empty_potential},
          {"min_spur_length", "skeleton.min_spur_length_m", &o.skeleton.min_spur_length_m},
          {"sweeps", "sweeps", &o.sweeps},
          {"burn_in", "burn_in", &o.burn_in},
          {"seed", "seed", &o.seed}};
}

}  // namespace

GibbsOptions load_gibbs_params(const std::filesystem::path& path, GibbsOptions o) {
  const detail::YamlFields r(path.string());
  const YAML::Node root = qaview::detail::load_yaml_file(path);
  if (root.IsNull()) return o;
  if (!root.IsMap()) r.fail("document", "must be a mapping of parameter names to numbers");
  const std::vector<Key> table = keys(o);
  std::vector<std::string> read;
  for (const auto& [name, value] : r.entries(root, "document")) {
    const std::string where = detail::key_where(name);
    const Key* key = nullptr;
    for (const Key& k : table)
      if (name == k.name) key = &k;
    if (!key) r.fail(where, "unknown parameter");
    if (auto* d = std::get_if<double*>(&key->target))
      **d = r.number(value, where);
    else if (auto* i = std::get_if<int*>(&key->target))
      **i = static_cast<int>(r.integer(value, where, 0, std::numeric_limits<int>::max()));
    else if (auto* u = std::get_if<std::uint64_t*>(&key->target))
      **u = static_cast<std::uint64_t>(r.integer(value, where, 0, std::numeric_limits<std::int64_t>::max()));
    else
      r.number(value, where);  // the original's unused weights: must still be numbers
    read.push_back(name);
  }
  if (const Validation why = o.validate()) {
    // Name the file's key when it set the field at fault, else the field.
    for (const Key& k : table)
      if (why->field == k.field) {
        for (const auto& name : read)
          if (name == k.name) r.fail(detail::key_where(name), why->reason);
      }
    r.fail("parameters", why->message());
  }
  return o;
}

}  // namespace qaview::topology
