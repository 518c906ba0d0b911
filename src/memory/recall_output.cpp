// The recall's JSON and the paper's Fig. 6.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "execution/detail/verdict_json.hpp"
#include "qaview/core/error.hpp"
#include "qaview/execution/trace.hpp"
#include "qaview/memory/recall.hpp"
#include "qaview/render/map_render.hpp"
#include "qaview/visibility/score_figure.hpp"
#include "visibility/detail/viewpoint_json.hpp"

namespace qaview::memory {

using nlohmann::json;

namespace {

json viewpoint_json(const std::optional<visibility::ViewpointScore>& v) {
  return v ? visibility::detail::viewpoint_json(*v) : json(nullptr);
}

json record_json(const Observation& o) {
  return json{{"id", o.id},
              {"viewpoint_id", o.viewpoint_id},
              {"place_id", o.place_id},
              {"pose", {{"x", o.pose.x}, {"y", o.pose.y}, {"theta", o.pose.theta}}},
              {"time", iso8601(o.time)},
              {"unix_time", o.time},
              {"robot_stamp", o.robot_stamp},
              {"m3d_version", o.m3d_version},
              {"source", o.source},
              {"file", o.image},
              {"width", o.width},
              {"height", o.height}};
}

constexpr render::Rgb kWouldGo{0, 170, 60};

/// The map part with a legend below it and, beside it, the retrieved image under a caption.
render::Image with_legend_and_image(const render::Image& map_part, const RecallResult& r, render::Rgb fov,
                                    render::Rgb path, int scale) {
  const int ts = std::max(2, scale / 2);  // text scale
  const int line = render::text_height(ts) + 3 * ts;
  const struct {
    std::string text;
    render::Rgb colour;
  } rows[] = {{"ROBOT PATH AND DIRECTION", path},
              {"VISITED VIEWPOINTS BY SCORE", render::colormap(0.5)},
              {"BEST VISITED VIEWPOINT AND ITS VIEW", fov},
              {"WOULD DRIVE TO NOW", kWouldGo}};
  int legend_w = 0;
  for (const auto& row : rows) legend_w = std::max(legend_w, 4 * ts + render::text_width(row.text, ts));
  render::Image left(std::max(map_part.width(), legend_w + 2 * ts),
                     map_part.height() + static_cast<int>(std::size(rows)) * line + 2 * ts, {255, 255, 255});
  left.paste(map_part, 0, 0);
  int y = map_part.height() + 2 * ts;
  for (const auto& row : rows) {
    for (int dy = 0; dy < render::text_height(ts); ++dy)
      for (int dx = 0; dx < 3 * ts; ++dx) left.set(ts + dx, y + dy, row.colour);
    render::draw_text(left, 5 * ts, y, row.text, {0, 0, 0}, ts);
    y += line;
  }
  if (!r.image || r.image->width() == 0) return left;
  render::Image out = render::beside(left, *r.image, std::max(240, left.height() - line), line);
  std::string caption = "RETRIEVED IMAGE OF VIEWPOINT " + std::to_string(r.observation->viewpoint_id);
  if (r.best) {
    char score[32];
    std::snprintf(score, sizeof score, " SCORE %.3g", r.best->score);
    caption += score;
  }
  render::draw_text(out, left.width() + 12, ts, caption, {0, 0, 0}, ts);
  return out;
}

}  // namespace

std::string answer_line(const RecallResult& r) {
  const execution::VerdictReport& v = r.verdict;
  const std::string location = r.descriptors.empty() ? std::string("the location") : r.descriptors.front().location;
  std::ostringstream out;
  out << std::fixed << std::setprecision(3);
  const std::string images =
      std::to_string(v.evidence.size()) + (v.evidence.size() == 1 ? " stored image" : " stored images");
  switch (v.verdict) {
    case execution::Verdict::Yes: {
      const execution::Evidence& e = v.evidence[static_cast<std::size_t>(v.decisive)];
      out << "Yes: " << v.target << " seen in " << location << " (image taken " << iso8601(e.time_s) << " at viewpoint "
          << e.viewpoint_id << ", " << v.decisive + 1 << " of " << v.evidence.size() << " stored images checked)";
      break;
    }
    case execution::Verdict::No: {
      double first = v.evidence.front().time_s, last = first;
      for (const auto& e : v.evidence) first = std::min(first, e.time_s), last = std::max(last, e.time_s);
      out << "No: no " << v.target << " seen in " << location << " (P(present) = " << v.p_present << " after " << images
          << ", taken " << iso8601(first);
      if (last > first) out << " to " << iso8601(last);
      out << ")" << execution::out_of_sight_note(v);
      break;
    }
    case execution::Verdict::CannotTell:
      out << "Cannot tell whether " << v.target << " was in " << location << ": " << v.reason;
      break;
    case execution::Verdict::NotChecked:
      if (r.answered() && r.observation && r.best)
        out << "Image of viewpoint " << r.observation->viewpoint_id << " taken " << iso8601(r.observation->time)
            << " (score " << std::setprecision(4) << std::defaultfloat << r.best->score << "; not checked: " << v.reason
            << ")";
      else
        out << "No answer: " << to_string(r.status) << ": " << r.message;
      break;
  }
  return out.str();
}

std::string to_json(const RecallResult& r, const std::string& image_path) {
  json j;
  j["status"] = to_string(r.status);
  j["message"] = r.message;
  j["question"] = r.question;
  j["retrospective"] = r.retrospective;
  j["descriptor"] = r.descriptors.empty() ? json(nullptr)
                                          : json{{"location", r.descriptors.front().location},
                                                 {"target", r.descriptors.front().target},
                                                 {"probability", r.descriptors.front().score}};
  j["descriptors"] = json::array();
  for (const auto& d : r.descriptors)
    j["descriptors"].push_back({{"location", d.location}, {"target", d.target}, {"probability", d.score}});
  j["viewpoint"] = viewpoint_json(r.best);
  j["time"] = r.observation ? json(iso8601(r.observation->time)) : json(nullptr);
  j["image"] = r.answered() && !image_path.empty() ? json(image_path) : json(nullptr);
  j["record"] = r.observation ? record_json(*r.observation) : json(nullptr);
  j["would_go"] = viewpoint_json(r.would_go);
  j["would_see"] = json::array();
  for (const auto& v : r.would_see) j["would_see"].push_back(viewpoint_json(v));
  j["visited"] = r.visited.size();
  j["at"] = r.at ? json(iso8601(*r.at)) : json(nullptr);
  j["timing"] = {{"parse_s", r.timing.parse_s}, {"memory_s", r.timing.memory_s},
                 {"score_s", r.timing.score_s}, {"would_go_s", r.timing.would_go_s},
                 {"image_s", r.timing.image_s}, {"verdict_s", r.timing.verdict_s},
                 {"total_s", r.timing.total_s}};
  execution::detail::add_verdict_json(j, r.verdict);
  for (std::size_t i = 0; i < r.verdict.evidence.size(); ++i)
    j["evidence"][i]["time"] = iso8601(r.verdict.evidence[i].time_s);  // time_s: UNIX seconds
  j["answer"] = answer_line(r);
  return j.dump(2) + "\n";
}

render::Image recall_figure(const base::Scene& scene, const RecallResult& r,
                            const std::vector<execution::Pose2D>& path) {
  if (r.descriptors.empty() || r.visited.empty())
    throw InvalidArgument("result", "the recall scored nothing (" + to_string(r.status) + ")");
  const world::MultiPolygon area = execution::descriptor_areas(scene, r.descriptors);
  visibility::ScoreFigureOptions fo;
  fo.arrow_length_m = 0.35;
  // The visited viewpoints coloured by score and the chosen one's field of view.
  render::MapFigure figure(scene.map, visibility::default_figure_scale(scene.map));
  const int scale = figure.view.scale();
  const double ppm = figure.view.pixels_per_metre();
  visibility::draw_scores(figure.image, figure.view, r.scores, scene.camera, &area, fo);
  // The path, with an arrow every metre or so for its direction.
  std::vector<Eigen::Vector2d> line;
  for (const auto& p : path) line.emplace_back(p.x, p.y);
  render::PathStyle path_style;
  path_style.thickness = std::max(1, scale / 3);
  path_style.arrow_every_m = 1.0;
  path_style.arrow_thickness = std::max(2, scale / 2);
  render::draw_path(figure.image, figure.view, line, path_style);
  // The viewpoint the robot would drive to now.
  if (r.would_go)
    render::draw_pose(figure.image, figure.view, {r.would_go->x, r.would_go->y}, r.would_go->theta,
                      {kWouldGo, std::max(2.0, 0.12 * ppm), 0.7 * ppm, std::max(2, scale / 2)});
  // Crop to the path, the location and the visited viewpoints.
  figure.keep = line;
  figure.keep_outlines(area);
  for (const auto& o : r.visited) figure.keep.emplace_back(o.viewpoint_x, o.viewpoint_y);
  if (r.would_go) figure.keep.emplace_back(r.would_go->x, r.would_go->y);
  return with_legend_and_image(figure.cropped(2.0), r, fo.fov, path_style.colour, scale);
}

}  // namespace qaview::memory
