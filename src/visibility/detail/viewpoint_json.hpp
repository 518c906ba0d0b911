#pragma once
// A viewpoint and its score as qaview's JSON outputs name it (private): the score JSON's
// `viewpoints` (with the scorer's flags), and the short form the trace and the recall JSON use
// for v*, would-go and the retrieved viewpoint.

#include <nlohmann/json.hpp>

#include "qaview/visibility/viewpoint_scorer.hpp"

namespace qaview::visibility::detail {

/// {viewpoint_id, place_id, x, y, theta, score}.
inline nlohmann::json viewpoint_json(const visibility::ViewpointScore& v) {
  return {{"viewpoint_id", v.viewpoint_id},
          {"place_id", v.place_id},
          {"x", v.x},
          {"y", v.y},
          {"theta", v.theta},
          {"score", v.score}};
}

/// viewpoint_json() with the scorer's `visible`, `reachable`, `inside_map` and `pruned`.
inline nlohmann::json scored_viewpoint_json(const visibility::ViewpointScore& v) {
  nlohmann::json j = viewpoint_json(v);
  j["visible"] = v.visible;
  j["reachable"] = v.reachable;
  j["inside_map"] = v.inside_map;
  j["pruned"] = v.pruned;
  return j;
}

}  // namespace qaview::visibility::detail
