// JSON of an AnswerResult (nlohmann_json stays private to the library).
#include <nlohmann/json.hpp>

#include "qaview/pipeline/answer.hpp"
#include "visibility/detail/viewpoint_json.hpp"

namespace qaview::pipeline {
namespace {

using nlohmann::json;

std::string backend_name(visibility::RayCasterBackend b) {
  return b == visibility::RayCasterBackend::Octomap ? "octomap" : "embree";
}

}  // namespace

std::string to_json(const visibility::ViewpointScore& score) {
  return visibility::detail::scored_viewpoint_json(score).dump();
}

std::string to_json(const AnswerResult& r) {
  json j;
  const auto& s = r.score;
  j["valid"] = r.valid();
  if (r.parse) j["parse"] = json::parse(language::to_json(*r.parse));
  j["status"] = r.valid() ? visibility::to_string(s.status) : "not_a_question";
  j["message"] = r.valid() ? s.message : r.parse->reason;
  j["combination"] = to_string(r.combination);
  j["descriptors"] = json::array();
  for (const auto& d : r.descriptors)
    j["descriptors"].push_back({{"location", d.descriptor.location},
                                {"target", d.descriptor.target},
                                {"probability", d.probability},
                                {"field_voxels", d.field_voxels},
                                {"field_weight", d.field_weight},
                                {"status", visibility::to_string(d.status)},
                                {"best", d.best ? visibility::detail::scored_viewpoint_json(*d.best) : json(nullptr)}});
  if (!r.descriptors.empty()) {
    j["location"] = r.descriptors.front().descriptor.location;
    j["target"] = r.descriptors.front().descriptor.target;
    j["field"] = {{"voxels", r.descriptors.front().field_voxels}, {"total_weight", r.descriptors.front().field_weight}};
  }
  j["best"] = s.best ? visibility::detail::scored_viewpoint_json(*s.best) : json(nullptr);
  j["viewpoints"] = json::array();
  for (const auto& v : s.ranked) j["viewpoints"].push_back(visibility::detail::scored_viewpoint_json(v));
  j["places"] = json::array();
  for (const auto& p : s.places)
    j["places"].push_back({{"place_id", p.place_id},
                           {"best_viewpoint_id", p.best_viewpoint_id},
                           {"best_score", p.best_score},
                           {"total_score", p.total_score},
                           {"viewpoints", p.viewpoints}});
  j["rays"] = {{"cast", s.stats.rays_cast},
               {"per_viewpoint", r.rays_per_viewpoint},
               {"viewpoints_cast", s.stats.viewpoints_cast},
               {"viewpoints_pruned", s.stats.viewpoints_pruned}};
  j["timing"] = {{"load_s", r.timing.load_s},
                 {"parse_s", r.timing.parse_s},
                 {"field_s", r.timing.field_s},
                 {"caster_s", r.timing.caster_s},
                 {"score_s", r.timing.score_s},
                 {"cast_s", s.stats.cast_seconds},
                 {"total_s", r.timing.load_s + r.timing.total_s}};
  j["options"] = {{"backend", backend_name(r.scorer.backend)},
                  {"panoramic", r.scorer.panoramic},
                  {"ignore_unknown", r.scorer.ignore_unknown}};
  return j.dump(1, ' ', false, json::error_handler_t::replace) + "\n";
}

}  // namespace qaview::pipeline
