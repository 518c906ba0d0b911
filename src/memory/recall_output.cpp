// The recall's JSON and the paper's Fig. 6.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include <nlohmann/json.hpp>

#include "qaview/core/error.hpp"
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
  const int left_w = std::max(map_part.width(), legend_w + 2 * ts);
  const int left_h = map_part.height() + static_cast<int>(std::size(rows)) * line + 2 * ts;
  int right_w = 0, right_h = 0, image_h = 0;
  if (r.image && r.image->width() > 0) {
    image_h = std::max(240, left_h - line);
    right_w = static_cast<int>(std::lround(static_cast<double>(r.image->width()) * image_h / r.image->height()));
    right_h = image_h + line;
  }
  render::Image out(left_w + (right_w > 0 ? 12 + right_w : 0), std::max(left_h, right_h), {255, 255, 255});
  out.paste(map_part, 0, 0);
  int y = map_part.height() + 2 * ts;
  for (const auto& row : rows) {
    for (int dy = 0; dy < render::text_height(ts); ++dy)
      for (int dx = 0; dx < 3 * ts; ++dx) out.set(ts + dx, y + dy, row.colour);
    render::draw_text(out, 5 * ts, y, row.text, {0, 0, 0}, ts);
    y += line;
  }
  if (right_w > 0) {
    const int x0 = left_w + 12;
    std::string caption = "RETRIEVED IMAGE OF VIEWPOINT " + std::to_string(r.observation->viewpoint_id);
    if (r.best) {
      char score[32];
      std::snprintf(score, sizeof score, " SCORE %.3g", r.best->score);
      caption += score;
    }
    render::draw_text(out, x0, ts, caption, {0, 0, 0}, ts);
    out.paste(r.image->resized(right_w, image_h), x0, line);
  }
  return out;
}

}  // namespace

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
  j["timing"] = {{"parse_s", r.timing.parse_s},       {"memory_s", r.timing.memory_s}, {"score_s", r.timing.score_s},
                 {"would_go_s", r.timing.would_go_s}, {"image_s", r.timing.image_s},   {"total_s", r.timing.total_s}};
  return j.dump(2) + "\n";
}

render::Image recall_figure(const base::Scene& scene, const RecallResult& r,
                            const std::vector<execution::Pose2D>& path) {
  if (r.descriptors.empty() || r.visited.empty())
    throw InvalidArgument("result", "the recall scored nothing (" + to_string(r.status) + ")");
  const world::OccupancyMap& map = scene.map;
  const int scale = visibility::default_figure_scale(map);
  world::MultiPolygon area;
  for (const auto& d : r.descriptors)
    if (const world::Location* l = scene.find_location(d.location))
      area.insert(area.end(), l->area.begin(), l->area.end());
  visibility::ScoreFigureOptions fo;
  fo.scale = scale;
  fo.crop = false;
  fo.arrow_length_m = 0.35;
  // The visited viewpoints coloured by score and the chosen one's field of view.
  render::Image img = visibility::render_score_figure(map, r.scores, scene.camera, &area, fo);
  const render::MapView view(map.geometry(), scale);
  const double ppm = view.pixels_per_metre();
  // The path, with an arrow every metre or so for its direction.
  const render::Rgb path_colour{20, 90, 230};
  std::vector<Eigen::Vector2d> line;
  for (const auto& p : path) line.emplace_back(p.x, p.y);
  if (line.size() > 1) render::draw_polyline(img, view, line, path_colour, std::max(1, scale / 3));
  double since = 1e9;
  for (std::size_t i = 1; i < line.size(); ++i) {
    since += (line[i] - line[i - 1]).norm();
    if (since < 1.0) continue;
    since = 0;
    const auto d = line[i] - line[i - 1];
    if (d.norm() < 1e-6) continue;
    const auto px = view.to_pixel(line[i]);
    img.arrow(px.x(), px.y(), view.to_pixel_angle(std::atan2(d.y(), d.x())), 0.5 * ppm, path_colour,
              std::max(2, scale / 2));
  }
  // The viewpoint the robot would drive to now.
  if (r.would_go) {
    const auto px = view.to_pixel({r.would_go->x, r.would_go->y});
    img.arrow(px.x(), px.y(), view.to_pixel_angle(r.would_go->theta), 0.7 * ppm, kWouldGo, std::max(2, scale / 2));
    img.disc(px.x(), px.y(), std::max(2.0, 0.12 * ppm), kWouldGo);
  }
  // Crop to the path, the location and the visited viewpoints.
  std::vector<Eigen::Vector2d> keep = line;
  for (const auto& polygon : area) keep.insert(keep.end(), polygon.outer.begin(), polygon.outer.end());
  for (const auto& o : r.visited) keep.emplace_back(o.viewpoint_x, o.viewpoint_y);
  if (r.would_go) keep.emplace_back(r.would_go->x, r.would_go->y);
  img = render::cropped_to(img, view, keep, 2.0);
  return with_legend_and_image(img, r, fo.fov, path_colour, scale);
}

}  // namespace qaview::memory
