#pragma once
/// @file
/// What a robot standing at a pose in a true world sees, written as pictures for people checking
/// the simulator (the library call behind `qaview-render`): the colour camera's image, the depth
/// camera's frame as a 16-bit PNG in millimetres (0 = no return), and the label image as a
/// 16-bit PNG of instance ids with a JSON legend beside it.

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "qaview/core/progress.hpp"
#include "qaview/core/validation.hpp"
#include "qaview/execution/robot.hpp"
#include "qaview/sim/rgb_camera.hpp"
#include "qaview/sim/truth_labels.hpp"

namespace qaview::sim {

/// What to render and where to write it.
struct RobotViewOptions {
  std::filesystem::path world;   ///< world.yaml (required): the map, and the camera of `camera:`
  std::filesystem::path truth;   ///< the true .bt; empty: truth.bt beside the world
  std::filesystem::path labels;  ///< its labels; empty: the truth's sidecar (.labels) when it exists
  execution::Pose2D pose;        ///< the robot, map frame (metres, radians); must lie on the map
  std::filesystem::path image;   ///< colour image PNG; empty: not written
  std::filesystem::path depth;   ///< depth PNG (uint16 millimetres); empty: not written
  std::filesystem::path
      label_image;          ///< instance-id PNG (uint16) + its legend (same path, `.json`); empty: not written
  bool depth_noise = true;  ///< noise on the depth image (seeded)
  std::uint64_t seed = 0;   ///< seed of the depth noise

  /// std::nullopt when valid (a world, a finite pose, at least one output), else the field and why.
  Validation validate() const;
};

/// An instance an image shows.
struct VisibleInstance {
  InstanceId id = 0;
  std::string class_name;
  std::string name;
  std::size_t pixels = 0;
};

/// What was rendered and written.
struct RobotViewSummary {
  std::filesystem::path truth;            ///< the truth used
  std::filesystem::path labels;           ///< its labels (empty: none)
  int image_width = 0, image_height = 0;  ///< colour image size
  int depth_width = 0, depth_height = 0;  ///< depth image size
  std::size_t depth_returns = 0;          ///< depth pixels with a return
  std::vector<VisibleInstance>
      visible;  ///< in the colour image, most pixels first (instance 0 = nothing/unlabelled included)
  std::vector<std::filesystem::path> written;  ///< the files written
  /// The pose lies in an occupied cell of the map (inside a wall or furniture): rendered anyway,
  /// from inside it. For the caller to warn about.
  bool pose_in_obstacle = false;
};

/// Loads the world and the truth, renders the views at the pose and writes the requested files,
/// all or none (a failure leaves none of them). Throws InvalidArgument (invalid options, a pose
/// off the map, an instance id above 65535 for the label PNG), IoError / FormatError of the file
/// at fault, Cancelled (checked between the stages and before anything is written: a cancelled
/// call writes nothing).
RobotViewSummary render_robot_views(const RobotViewOptions& options, const Progress& progress = {});

/// The legend of a label image: `{"format": "qaview-label-legend", "version": 1, "image": NAME,
/// "labels": {"ID": {"class": ..., "instance": ..., "pixels": N}, ...}}` for every id the image
/// holds (0: nothing or unlabelled).
std::string label_legend_json(const LabelImage& labels, const TruthLabels& truth_labels, const std::string& image_name);

}  // namespace qaview::sim
