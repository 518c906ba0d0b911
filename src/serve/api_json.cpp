#include "serve/api_json.hpp"

#include "execution/detail/verdict_json.hpp"
#include "qaview/core/error.hpp"
#include "visibility/detail/viewpoint_json.hpp"

namespace qaview::serve::detail {

using nlohmann::json;

namespace {

json time_or_null(double t) {
  return t < 0 ? json(nullptr) : json(t);
}

visibility::ViewpointScore viewpoint_from(const json& o) {
  visibility::ViewpointScore v;
  v.viewpoint_id = o.at("viewpoint_id").get<int>();
  v.place_id = o.at("place_id").get<int>();
  v.x = o.at("x").get<double>();
  v.y = o.at("y").get<double>();
  v.theta = o.at("theta").get<double>();
  v.score = o.at("score").get<double>();
  v.visible = o.at("visible").get<std::size_t>();
  v.reachable = o.at("reachable").get<bool>();
  v.inside_map = o.value("inside_map", true);
  v.pruned = o.value("pruned", false);
  return v;
}

execution::Pose2D pose_from(const json& o) {
  return execution::Pose2D{o.at("x").get<double>(), o.at("y").get<double>(), o.at("theta").get<double>()};
}

QuestionStatus status_from(const std::string& s) {
  for (const auto status : {QuestionStatus::Queued, QuestionStatus::Driving, QuestionStatus::Answered,
                            QuestionStatus::Failed, QuestionStatus::Cancelled, QuestionStatus::NoMemory})
    if (to_string(status) == s) return status;
  throw InvalidArgument("status", "unknown status '" + s + "'");
}

execution::Verdict verdict_from(const std::string& s) {
  using execution::Verdict;
  for (const auto v : {Verdict::NotChecked, Verdict::Yes, Verdict::No, Verdict::CannotTell})
    if (execution::to_string(v) == s) return v;
  throw InvalidArgument("verdict", "unknown verdict '" + s + "'");
}

/// The evidence list of a question: evidence_json each, with its index and the URL of its picture.
json evidence_list(const Question& q, const std::string& url) {
  json list = json::array();
  if (!q.verdict) return list;
  for (std::size_t i = 0; i < q.verdict->evidence.size(); ++i) {
    const EvidenceImage& e = q.verdict->evidence[i];
    json o = execution::detail::evidence_json(e.viewpoint_id, e.pose, e.time_s, e.detections, e.field_mass,
                                              static_cast<int>(i) == q.verdict->decisive);
    o["index"] = i;
    o["image_url"] = e.image ? json(url + "/evidence/" + std::to_string(i) + ".png") : json(nullptr);
    list.push_back(std::move(o));
  }
  return list;
}

/// A verdict as the store keeps it (the pictures go in their own table).
json verdict_record(const QuestionVerdict& v) {
  json evidence = json::array();
  for (const auto& e : v.evidence)
    evidence.push_back(
        execution::detail::evidence_json(e.viewpoint_id, e.pose, e.time_s, e.detections, e.field_mass, false));
  return json{{"verdict", execution::to_string(v.verdict)},
              {"p_present", v.p_present},
              {"reason", v.reason},
              {"answer", v.answer},
              {"target", v.target},
              {"decisive", v.decisive},
              {"evidence", std::move(evidence)}};
}

QuestionVerdict verdict_from_record(const json& r) {
  QuestionVerdict v;
  v.verdict = verdict_from(r.at("verdict").get<std::string>());
  v.p_present = r.at("p_present").get<double>();
  v.reason = r.at("reason").get<std::string>();
  v.answer = r.at("answer").get<std::string>();
  v.target = r.at("target").get<std::string>();
  v.decisive = r.at("decisive").get<int>();
  for (const json& e : r.at("evidence")) {
    EvidenceImage kept;
    kept.viewpoint_id = e.at("viewpoint_id").get<int>();
    kept.pose = pose_from(e);
    kept.time_s = e.at("time_s").get<double>();
    kept.field_mass = e.at("field_mass").get<double>();
    for (const json& d : e.at("detections")) {
      const json& b = d.at("box");
      kept.detections.push_back({d.at("target").get<std::string>(),
                                 {b.at(0).get<int>(), b.at(1).get<int>(), b.at(2).get<int>(), b.at(3).get<int>()},
                                 {},
                                 d.at("confidence").get<double>()});
    }
    v.evidence.push_back(std::move(kept));
  }
  if (v.decisive < -1 || v.decisive >= static_cast<int>(v.evidence.size()))
    throw InvalidArgument("verdict.decisive", "is not an index of the evidence");
  return v;
}

}  // namespace

json pose_object(const execution::Pose2D& pose) {
  return json{{"x", pose.x}, {"y", pose.y}, {"theta", pose.theta}};
}

json viewpoint_object(const visibility::ViewpointScore& v) {
  return visibility::detail::scored_viewpoint_json(v);  // the members of the score JSON's viewpoints
}

json question_object(const Question& q, std::size_t position) {
  const std::string url = "/api/questions/" + std::to_string(q.id);
  json descriptors = json::array();
  for (const auto& d : q.descriptors)
    descriptors.push_back(json{{"location", d.location}, {"target", d.target}, {"probability", d.score}});
  json o{{"id", q.id},
         {"text", q.query.question},
         {"asker", q.query.asker},
         {"status", to_string(q.status)},
         {"reason", q.reason},
         {"outcome", q.outcome},
         {"descriptors", descriptors},
         {"descriptor", descriptors.empty() ? json(nullptr) : descriptors.front()},
         {"best", q.best ? viewpoint_object(*q.best) : json(nullptr)},
         {"score", q.best ? json(q.best->score) : json(nullptr)},
         {"pose", q.pose ? pose_object(*q.pose) : json(nullptr)},
         {"position", position},
         {"events", q.event_count},
         {"events_url", url + "/events"},
         {"image_url", q.image ? json(url + "/image.png") : json(nullptr)},
         {"figure_url", q.figure ? json(url + "/figure.png") : json(nullptr)},
         {"image_stamp", q.image ? json(q.image_stamp) : json(nullptr)},
         {"from_memory", q.from_memory},
         {"submitted_at", q.submitted_at},
         {"started_at", time_or_null(q.started_at)},
         {"finished_at", time_or_null(q.finished_at)}};
  // The verdict (null members until the run ended, or for an answer without one).
  const QuestionVerdict* v = q.verdict ? &*q.verdict : nullptr;
  const bool checked = v && v->verdict != execution::Verdict::NotChecked;
  o["verdict"] = v ? json(execution::to_string(v->verdict)) : json(nullptr);
  o["p_present"] = checked ? json(v->p_present) : json(nullptr);
  o["verdict_reason"] = v ? json(v->reason) : json(nullptr);
  o["answer"] = v ? json(v->answer) : json(nullptr);
  o["target"] = v ? json(v->target) : json(nullptr);
  o["decisive"] = v && v->decisive >= 0 ? json(v->decisive) : json(nullptr);
  o["evidence"] = evidence_list(q, url);
  return o;
}

json event_object(const execution::ExecutorEvent& e) {
  json o{{"kind", execution::to_string(e.kind)},
         {"time", e.time},
         {"pose", pose_object(e.pose)},
         {"viewpoint", e.viewpoint ? viewpoint_object(*e.viewpoint) : json(nullptr)},
         {"message", e.message}};
  if (e.frame)
    o["frame"] = json{{"points", e.frame->points},
                      {"voxels_changed", e.frame->voxels_changed},
                      {"voxels_flipped", e.frame->voxels_flipped},
                      {"fields_recomputed", e.frame->fields_recomputed}};
  return o;
}

json question_record(const Question& q) {
  json descriptors = json::array();
  for (const auto& d : q.descriptors)
    descriptors.push_back(
        json{{"location", d.location}, {"target", d.target}, {"score", d.score}, {"similarity", d.similarity}});
  json events = json::array();
  for (const auto& e : q.events) events.push_back(e);
  return json{{"text", q.query.question},
              {"asker", q.query.asker},
              {"descriptor", q.query.descriptor ? json{{"location", q.query.descriptor->location},
                                                       {"target", q.query.descriptor->target}}
                                                : json(nullptr)},
              {"status", to_string(q.status)},
              {"reason", q.reason},
              {"outcome", q.outcome},
              {"descriptors", std::move(descriptors)},
              {"parse", q.query.parse ? json::parse(language::to_json(*q.query.parse)) : json(nullptr)},
              {"best", q.best ? viewpoint_object(*q.best) : json(nullptr)},
              {"pose", q.pose ? pose_object(*q.pose) : json(nullptr)},
              {"events", std::move(events)},
              {"image_stamp", q.image_stamp},
              {"from_memory", q.from_memory},
              {"owner", q.owner},
              {"verdict", q.verdict ? verdict_record(*q.verdict) : json(nullptr)},
              {"submitted_at", q.submitted_at},
              {"started_at", q.started_at},
              {"finished_at", q.finished_at}};
}

Question question_from_record(const json& r) {
  Question q;
  q.query.question = r.at("text").get<std::string>();
  q.query.asker = r.at("asker").get<std::string>();
  if (const json& d = r.at("descriptor"); !d.is_null())
    q.query.descriptor = world::Descriptor{d.at("location").get<std::string>(), d.at("target").get<std::string>()};
  // Records stored before the parse travelled with its question have no `parse`.
  if (const auto p = r.find("parse"); p != r.end() && !p->is_null())
    q.query.parse = language::parse_result_from_json(p->dump());
  q.status = status_from(r.at("status").get<std::string>());
  q.reason = r.at("reason").get<std::string>();
  q.outcome = r.at("outcome").get<std::string>();
  for (const json& d : r.at("descriptors"))
    q.descriptors.push_back(language::ScoredDescriptor{d.at("location").get<std::string>(),
                                                       d.at("target").get<std::string>(), d.at("score").get<double>(),
                                                       d.at("similarity").get<double>()});
  if (const json& b = r.at("best"); !b.is_null()) q.best = viewpoint_from(b);
  if (const json& p = r.at("pose"); !p.is_null()) q.pose = pose_from(p);
  for (const json& e : r.at("events")) q.events.push_back(e.get<std::string>());
  q.image_stamp = r.at("image_stamp").get<double>();
  q.from_memory = r.at("from_memory").get<bool>();
  q.owner = r.value("owner", std::string());  // records stored before sessions have none: the operator's
  // Records stored before verdicts have no `verdict`.
  if (const auto v = r.find("verdict"); v != r.end() && !v->is_null()) q.verdict = verdict_from_record(*v);
  q.submitted_at = r.at("submitted_at").get<double>();
  q.started_at = r.at("started_at").get<double>();
  q.finished_at = r.at("finished_at").get<double>();
  return q;
}

}  // namespace qaview::serve::detail
