#include "qaview/execution/trace.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <numbers>
#include <sstream>

#include <nlohmann/json.hpp>

#include "execution/detail/verdict_json.hpp"
#include "qaview/core/error.hpp"
#include "qaview/render/map_render.hpp"
#include "qaview/visibility/score_figure.hpp"
#include "visibility/detail/viewpoint_json.hpp"

namespace qaview::execution {
namespace {

using nlohmann::json;

using visibility::detail::viewpoint_json;

json pose_json(const Pose2D& p) {
  return json::array({p.x, p.y, p.theta});
}

}  // namespace

std::string to_json(const ExecutorResult& r) {
  json j;
  j["status"] = to_string(r.status);
  j["message"] = r.message;
  j["question"] = r.question;
  if (r.parse) j["parse"] = json::parse(language::to_json(*r.parse));
  j["descriptor"] = r.descriptors.empty()
                        ? json(nullptr)
                        : json{{"location", r.descriptors.front().location}, {"target", r.descriptors.front().target}};
  j["descriptors"] = json::array();
  for (const auto& d : r.descriptors)
    j["descriptors"].push_back({{"location", d.location}, {"target", d.target}, {"probability", d.score}});
  j["final_viewpoint"] = r.final_viewpoint ? viewpoint_json(*r.final_viewpoint) : json(nullptr);
  j["sim_time_s"] = r.sim_time_s;
  j["distance_m"] = r.distance_m;
  j["goal_changes"] = r.goal_changes;
  j["unreachable_places"] = r.unreachable_places;
  j["steps"] = json::array();
  for (const auto& s : r.steps)
    j["steps"].push_back({{"time", s.time},
                          {"pose", pose_json(s.pose)},
                          {"best_viewpoint_id", s.best_viewpoint_id},
                          {"best_score", s.best_score},
                          {"goal_viewpoint_id", s.goal_viewpoint_id},
                          {"goal_changed", s.goal_changed},
                          {"cause", s.cause},
                          {"reason", s.reason}});
  detail::add_verdict_json(j, r.verdict);
  j["path"] = json::array();
  for (const auto& p : r.path) j["path"].push_back(pose_json(p));
  j["discovered"] = json::array();
  for (const auto& v : r.discovered) j["discovered"].push_back({v.x(), v.y(), v.z()});
  if (r.image) {
    const Eigen::Vector3d c = r.image->pose.translation();
    j["image"] = {{"stamp", r.image->stamp},
                  {"camera", {c.x(), c.y(), c.z()}},
                  {"width", r.image->image.width()},
                  {"height", r.image->image.height()}};
  } else {
    j["image"] = nullptr;
  }
  const auto& t = r.timing;
  j["timing"] = {{"setup_s", t.setup_s},
                 {"integrate_s", t.integrate_s},
                 {"score_s", t.score_s},
                 {"wall_s", t.wall_s},
                 {"load_s", t.load_s},
                 {"frames", t.frames},
                 {"frames_dropped", t.frames_dropped},
                 {"max_frame_lag_s", t.max_frame_lag_s},
                 {"ms_per_frame", t.frames ? 1000 * t.integrate_s / static_cast<double>(t.frames) : 0.0},
                 {"sim_seconds_per_wall_second", t.wall_s > 0 ? r.sim_time_s / t.wall_s : 0.0}};
  return j.dump(1, ' ', false, json::error_handler_t::replace) + "\n";
}

std::string out_of_sight_note(const VerdictReport& v) {
  if (!(v.unobservable_mass >= 0.05)) return "";
  return "; " + std::to_string(static_cast<int>(std::lround(100 * v.unobservable_mass))) +
         " % of where it could be is out of sight";
}

std::string answer_line(const ExecutorResult& r) {
  const VerdictReport& v = r.verdict;
  const std::string location = r.descriptors.empty() ? std::string("the location") : r.descriptors.front().location;
  std::ostringstream out;
  out << std::fixed << std::setprecision(3);
  const std::string images = std::to_string(v.evidence.size()) + (v.evidence.size() == 1 ? " image" : " images");
  switch (v.verdict) {
    case Verdict::Yes:
      out << "Yes: " << v.target << " seen in " << location << " (image " << v.decisive + 1 << " of "
          << v.evidence.size() << ")";
      break;
    case Verdict::No:
      out << "No: no " << v.target << " seen in " << location << " (P(present) = " << v.p_present << " after " << images
          << ")" << out_of_sight_note(v);
      break;
    case Verdict::CannotTell:
      out << "Cannot tell whether " << v.target << " is in " << location << ": " << v.reason;
      break;
    case Verdict::NotChecked:
      if (r.answered() && r.final_viewpoint)
        out << "Image of viewpoint " << r.final_viewpoint->viewpoint_id << " (score " << r.final_viewpoint->score
            << "; not checked: " << v.reason << ")";
      else
        out << "No answer: " << to_string(r.status) << ": " << r.message;
      break;
  }
  return out.str();
}

render::Image evidence_figure(const Evidence& e) {
  render::Image img = e.image.image;
  const render::Rgb green{0, 200, 60};
  const int t = std::max(2, img.width() / 320);
  for (const auto& d : e.detections) {
    const double x0 = d.box.x0, y0 = d.box.y0, x1 = d.box.x1 - 1, y1 = d.box.y1 - 1;
    img.line(x0, y0, x1, y0, green, t);
    img.line(x1, y0, x1, y1, green, t);
    img.line(x1, y1, x0, y1, green, t);
    img.line(x0, y1, x0, y0, green, t);
    std::ostringstream label;
    label << d.target << " " << std::fixed << std::setprecision(2) << d.confidence;
    render::draw_text(img, d.box.x0 + t, std::max(0, d.box.y0 - 7 * t), label.str(), green, t);
  }
  return img;
}

std::string to_text(const ExecutorResult& r) {
  std::ostringstream out;
  out << answer_line(r) << "\n";
  out << std::fixed << std::setprecision(3);
  if (!r.descriptors.empty()) {
    out << "descriptor";
    for (const auto& d : r.descriptors) out << " (" << d.location << ", " << d.target << ") P = " << d.score;
    out << "\n";
  }
  out << "status: " << to_string(r.status) << ": " << r.message << "\n";
  if (r.final_viewpoint)
    out << "viewpoint " << r.final_viewpoint->viewpoint_id << " (place " << r.final_viewpoint->place_id << ") x "
        << r.final_viewpoint->x << " y " << r.final_viewpoint->y << " theta " << r.final_viewpoint->theta << ", score "
        << std::defaultfloat << std::setprecision(6) << r.final_viewpoint->score << std::fixed << std::setprecision(3)
        << "\n";
  out << std::setprecision(1) << "simulated " << r.sim_time_s << " s, " << r.distance_m << " m driven, "
      << r.timing.frames << " depth frames";
  if (r.timing.frames_dropped > 0)
    out << " integrated, " << r.timing.frames_dropped << " dropped (behind by up to " << std::setprecision(2)
        << r.timing.max_frame_lag_s << std::setprecision(1) << " s)";
  out << ", " << r.steps.size() << " re-estimations, " << r.goal_changes << " goal changes\n";
  for (const auto& s : r.steps)
    if (s.goal_changed && s.cause != "start")
      out << "  t = " << s.time << " s: goal -> viewpoint " << s.goal_viewpoint_id << ": " << s.reason << " ("
          << s.cause << ")\n";
  return out.str();
}

world::MultiPolygon descriptor_areas(const base::Scene& scene,
                                     const std::vector<language::ScoredDescriptor>& descriptors) {
  world::MultiPolygon area;
  for (const auto& d : descriptors)
    if (const world::Location* l = scene.find_location(d.location))
      area.insert(area.end(), l->area.begin(), l->area.end());
  return area;
}

render::Image run_figure(const base::Scene& scene, const ExecutorResult& r) {
  if (r.descriptors.empty()) throw InvalidArgument("result", "the run scored nothing (not a question)");
  visibility::ScoreResult scores = r.final_scores;
  if (r.final_viewpoint) scores.best = r.final_viewpoint;  // the answer's field of view
  const world::MultiPolygon area = descriptor_areas(scene, r.descriptors);
  render::MapFigure figure(scene.map, visibility::default_figure_scale(scene.map));
  const int scale = figure.view.scale();
  visibility::draw_scores(figure.image, figure.view, scores, scene.camera, &area);
  // What the robot found changed (drawn under the path).
  for (const auto& v : r.discovered)
    render::draw_point(figure.image, figure.view, v.head<2>(), std::max(1.0, 0.5 * scale), {230, 0, 0});
  std::vector<Eigen::Vector2d> path;
  for (const auto& p : r.path) path.emplace_back(p.x, p.y);
  render::PathStyle path_style;
  path_style.thickness = std::max(2, scale / 2);
  path_style.start_radius_px = 3.0 * scale;
  render::draw_path(figure.image, figure.view, path, path_style);
  // Crop to the path, the location and the scored viewpoints.
  figure.keep = path;
  figure.keep_outlines(area);
  for (const auto& v : r.final_scores.ranked)
    if (v.score > 0) figure.keep.emplace_back(v.x, v.y);
  const render::Image img = figure.cropped(2.0);
  if (!r.image || r.image->image.width() == 0) return img;
  // The answer beside the map, as tall as the map (at least 240 px).
  return render::beside(img, r.image->image, std::max(240, img.height()));
}

}  // namespace qaview::execution
