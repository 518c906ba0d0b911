// Reading the original system's topology parameter file into GibbsOptions.

#include <algorithm>
#include <cmath>
#include <string>

#include <yaml-cpp/yaml.h>

#include "core/detail/text_input.hpp"
#include "qaview/core/error.hpp"
#include "qaview/topology/gibbs_sampler.hpp"

namespace qaview::topology {

GibbsOptions load_gibbs_params(const std::filesystem::path& path, GibbsOptions o) {
  const std::string file = path.string();
  const YAML::Node root = qaview::detail::load_yaml_file(path);
  if (root.IsNull()) return o;
  if (!root.IsMap()) throw FormatError(file, "document", "must be a mapping of parameter names to numbers");
  for (const auto& kv : root) {
    const std::string key = kv.first.as<std::string>();
    const std::string where = "key '" + key + "'";
    const auto number = [&]() {
      if (!kv.second.IsScalar()) throw FormatError(file, where, "must be a number");
      try {
        const double v = kv.second.as<double>();
        if (!std::isfinite(v)) throw FormatError(file, where, "must be finite");
        return v;
      } catch (const YAML::Exception&) {
        throw FormatError(file, where, "must be a number (got '" + kv.second.Scalar() + "')");
      }
    };
    const auto integer = [&]() {
      const double v = number();
      if (v != std::floor(v) || std::abs(v) > 9.0e15) throw FormatError(file, where, "must be an integer");
      return v;
    };
    if (key == "min_obstacle_dist")
      o.potentials.robot_radius_m = number();
    else if (key == "optimal_view_dist")
      o.potentials.view_distance_m = number();
    else if (key == "min_voronoi_dist")
      o.skeleton.min_voronoi_dist_m = number();
    else if (key == "obstacle_cost_scaling")
      o.potentials.obstacle_scaling = number();
    else if (key == "view_cost_scaling")
      o.potentials.view_scaling = number();
    else if (key == "center_cost_scaling")
      o.potentials.center_scaling = number();
    else if (key == "obstacle_cost_weight" || key == "view_cost_weight" || key == "center_cost_weight")
      number();
    else if (key == "neighbourhood_radius")
      o.neighbourhood_radius_m = number();
    else if (key == "empty_potential")
      o.empty_potential = number();
    else if (key == "min_spur_length")
      o.skeleton.min_spur_length_m = number();
    else if (key == "sweeps")
      o.sweeps = static_cast<int>(std::clamp(integer(), -1.0, 1e9));
    else if (key == "burn_in")
      o.burn_in = static_cast<int>(std::clamp(integer(), -1.0, 1e9));
    else if (key == "seed") {
      const double v = integer();
      if (v < 0) throw FormatError(file, where, "must be >= 0");
      o.seed = static_cast<std::uint64_t>(v);
    } else {
      throw FormatError(file, where, "unknown parameter");
    }
  }
  if (const std::string why = o.validate(); !why.empty()) throw FormatError(file, "parameters", why);
  return o;
}

}  // namespace qaview::topology
