#include "qaview/sim/robot_view.hpp"

#include <algorithm>
#include <cmath>

#include <nlohmann/json.hpp>

#include "qaview/core/atomic_file.hpp"
#include "qaview/core/error.hpp"
#include "qaview/core/output_set.hpp"
#include "qaview/render/image.hpp"
#include "qaview/sim/depth_camera.hpp"
#include "qaview/sim/true_world.hpp"
#include "qaview/world/world.hpp"

namespace qaview::sim {

Validation RobotViewOptions::validate() const {
  if (world.empty()) return invalid("world", "is required");
  if (!std::isfinite(pose.x) || !std::isfinite(pose.y) || !std::isfinite(pose.theta))
    return invalid("pose", "must be finite");
  if (image.empty() && depth.empty() && label_image.empty())
    return invalid("image", "nothing to write: give an image, a depth or a label image path");
  return std::nullopt;
}

std::string label_legend_json(const LabelImage& labels, const TruthLabels& truth_labels,
                              const std::string& image_name) {
  nlohmann::ordered_json entries = nlohmann::ordered_json::object();
  for (const auto& [id, n] : labels.counts()) {
    const bool known = id < truth_labels.instances().size();
    entries[std::to_string(id)] = {{"class", id == 0 ? "none" : truth_labels.class_name_of(id)},
                                   {"instance", known ? truth_labels.instances()[id].name : ""},
                                   {"pixels", n}};
  }
  nlohmann::ordered_json j = {
      {"format", "qaview-label-legend"}, {"version", 1}, {"image", image_name}, {"labels", entries}};
  return j.dump(2, ' ', false, nlohmann::ordered_json::error_handler_t::replace) + "\n";
}

RobotViewSummary render_robot_views(const RobotViewOptions& options, const Progress& progress) {
  throw_if_invalid(options.validate(), "RobotViewOptions");
  RobotViewSummary summary;
  summary.truth = options.truth.empty() ? options.world.parent_path() / "truth.bt" : options.truth;

  // The outputs are declared (and checked against the inputs) before anything is loaded;
  // everything is rendered first, then written together.
  OutputSet files;
  std::optional<RgbFrame> frame;
  std::vector<std::uint16_t> ids, mm;
  int depth_width = 0, depth_height = 0;
  std::string legend;
  files.add_inputs(world::world_files(options.world));
  files.add_inputs({summary.truth, TrueWorld::sidecar_labels_path(summary.truth), options.labels});
  files.add(options.image, [&](const std::filesystem::path& tmp) { render::write_png(tmp, frame->camera.image); },
            {".png"});
  std::filesystem::path legend_path;
  if (!options.label_image.empty()) {
    files.add(options.label_image,
              [&](const std::filesystem::path& tmp) {
                render::write_png16(tmp, frame->labels.width, frame->labels.height, ids);
              },
              {".png"});
    legend_path = options.label_image;
    legend_path.replace_extension(".json");
    files.add(legend_path, [&](const std::filesystem::path& tmp) { write_text_file(tmp, legend); });
  }
  files.add(options.depth,
            [&](const std::filesystem::path& tmp) { render::write_png16(tmp, depth_width, depth_height, mm); },
            {".png"});
  files.check();

  // A cancel between the stages (each a fraction of a second): nothing is written after it.
  progress.throw_if_cancelled();
  const world::World w = world::load_world(options.world);
  const auto& g = w.map.geometry();
  const Eigen::Vector2i cell = g.world_to_cell({options.pose.x, options.pose.y});
  if (!g.contains(cell.x(), cell.y()))
    throw InvalidArgument("pose", "(" + std::to_string(options.pose.x) + ", " + std::to_string(options.pose.y) +
                                      ") is outside the map " + w.manifest.map.string());
  summary.pose_in_obstacle = w.map.state(cell.x(), cell.y()) == world::CellState::Occupied;
  progress.throw_if_cancelled();
  const TrueWorld truth = TrueWorld::load(summary.truth, options.labels);
  if (truth.has_labels())
    summary.labels = options.labels.empty() ? TrueWorld::sidecar_labels_path(summary.truth) : options.labels;

  progress.throw_if_cancelled();
  if (!options.image.empty() || !options.label_image.empty()) {
    const RgbCamera camera(truth, RgbCameraOptions::from_camera(w.manifest.camera));
    frame = camera.render(options.pose);
    summary.image_width = frame->camera.image.width();
    summary.image_height = frame->camera.image.height();
    const auto& names = truth.labels().instances();
    for (const auto& [id, n] : frame->labels.counts())
      summary.visible.push_back(
          {id, id == 0 ? "none" : truth.labels().class_name_of(id), id < names.size() ? names[id].name : "", n});
    std::stable_sort(summary.visible.begin(), summary.visible.end(),
                     [](const auto& a, const auto& b) { return a.pixels > b.pixels; });
    if (!options.label_image.empty()) {
      ids.resize(frame->labels.instance.size());
      for (std::size_t i = 0; i < ids.size(); ++i) {
        if (frame->labels.instance[i] > 65535)
          throw InvalidArgument(
              "label_image", "instance id " + std::to_string(frame->labels.instance[i]) + " does not fit a 16-bit PNG");
        ids[i] = static_cast<std::uint16_t>(frame->labels.instance[i]);
      }
      legend = label_legend_json(frame->labels, truth.labels(), options.label_image.filename().string());
    }
  }
  progress.throw_if_cancelled();
  if (!options.depth.empty()) {
    const DepthCamera camera(truth);
    const DepthImage img = camera.render(
        options.pose, 0.0, options.depth_noise ? std::optional<std::uint64_t>(options.seed) : std::nullopt);
    summary.depth_width = depth_width = img.intrinsics.width;
    summary.depth_height = depth_height = img.intrinsics.height;
    summary.depth_returns = img.returns();
    mm = img.millimetres();
  }
  progress.throw_if_cancelled();
  files.commit();
  summary.written = files.paths();
  return summary;
}

}  // namespace qaview::sim
