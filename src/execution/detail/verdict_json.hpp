#pragma once
// A verdict and its evidence as qaview's JSON outputs name them (private): the trace JSON's
// `verdict` ... `dropped_detections`, the recall JSON's, and the serve API's evidence list.

#include <span>

#include <nlohmann/json.hpp>

#include "qaview/execution/verdict.hpp"

namespace qaview::execution::detail {

/// {target, box: [x0, y0, x1, y1], confidence} (no mask).
inline nlohmann::json detection_json(const Detection& d) {
  return {{"target", d.target}, {"box", {d.box.x0, d.box.y0, d.box.x1, d.box.y1}}, {"confidence", d.confidence}};
}

/// {viewpoint_id, x, y, theta, time_s, detections, field_mass, decisive}.
inline nlohmann::json evidence_json(int viewpoint_id, const Pose2D& pose, double time_s,
                                    std::span<const Detection> detections, double field_mass, bool decisive) {
  nlohmann::json list = nlohmann::json::array();
  for (const auto& d : detections) list.push_back(detection_json(d));
  return {{"viewpoint_id", viewpoint_id}, {"x", pose.x},         {"y", pose.y},
          {"theta", pose.theta},          {"time_s", time_s},    {"detections", std::move(list)},
          {"field_mass", field_mass},     {"decisive", decisive}};
}

/// The members a verdict adds to a JSON object: `verdict`, `p_present`, `prior_present`,
/// `reason`, `target`, `mass_seen`, `unobservable_mass`, `evidence` (evidence_json each) and `dropped_detections`
/// (by reason, `ignored` and `unconfirmed`).
inline void add_verdict_json(nlohmann::json& j, const VerdictReport& v) {
  j["verdict"] = to_string(v.verdict);
  j["p_present"] = v.p_present;
  j["prior_present"] = v.prior;
  j["reason"] = v.reason;
  j["target"] = v.target;
  j["mass_seen"] = v.mass_seen;
  j["unobservable_mass"] = v.unobservable_mass;
  j["evidence"] = nlohmann::json::array();
  for (std::size_t i = 0; i < v.evidence.size(); ++i) {
    const Evidence& e = v.evidence[i];
    j["evidence"].push_back(
        evidence_json(e.viewpoint_id, e.pose, e.time_s, e.detections, e.field_mass, static_cast<int>(i) == v.decisive));
  }
  j["dropped_detections"] = {{"empty_box", v.dropped.empty_box},
                             {"outside_image", v.dropped.outside_image},
                             {"bad_confidence", v.dropped.bad_confidence},
                             {"unknown_target", v.dropped.unknown_target},
                             {"bad_mask", v.dropped.bad_mask},
                             {"ignored", v.ignored_detections},
                             {"unconfirmed", v.unconfirmed_detections}};
}

}  // namespace qaview::execution::detail
