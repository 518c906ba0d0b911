#pragma once
/// @file
/// A run for people and programs: its trace as JSON, and the paper's Fig. 4 for the run.

#include <string>
#include <vector>

#include "qaview/base/scene.hpp"
#include "qaview/execution/executor.hpp"
#include "qaview/render/image.hpp"

namespace qaview::execution {

/// The run as JSON (docs/formats/trace-json.md): `status`, `message`, `question`, `parse` (when a
/// question was asked), `descriptor` ({location, target} of the most probable descriptor),
/// `descriptors` (with probabilities), `final_viewpoint` ({viewpoint_id, place_id, x, y, theta,
/// score} or null), `sim_time_s`, `distance_m`, `goal_changes`, `unreachable_places`, `steps`
/// (every re-estimation: time, pose, best and goal viewpoints, score, goal_changed, cause, reason),
/// `verdict` (yes, no, cannot_tell, not_checked), `p_present`, `prior_present`, `reason` (the
/// verdict's), `target`, `mass_seen`, `evidence` ([{viewpoint_id, x, y, theta, time_s,
/// detections: [{target, box: [x0, y0, x1, y1], confidence}], field_mass, decisive}]),
/// `dropped_detections` (by reason),
/// `path` ([[x, y, theta], ...]), `discovered` (voxels), `image` ({stamp, camera position} or null)
/// and `timing` (setup, integration, scoring and wall seconds, frames, milliseconds per frame).
std::string to_json(const ExecutorResult& result);

/// The paper's Fig. 4 for a run: the map around the robot's path and the location, every
/// viewpoint as an arrow coloured by its final score, the path driven (blue, from the start
/// circle), the voxels the robot found changed against its starting M3D (red), the answer
/// viewpoint's field of view (red lines) and, when there is one, the captured image beside the
/// map. Throws InvalidArgument for a run that scored nothing (not a question).
render::Image run_figure(const base::Scene& scene, const ExecutorResult& result);

/// The areas of the descriptors' locations that `scene` knows, in order: the region the run and
/// recall figures outline.
world::MultiPolygon descriptor_areas(const base::Scene& scene,
                                     const std::vector<language::ScoredDescriptor>& descriptors);

/// One line that answers the question: "Yes: person seen in robotics_lab (image 2 of 3)", "No:
/// no food seen in kitchen (P(present) = 0.021 after 3 images)", "Cannot tell whether ...: the
/// reason", or without a verdict the paper's "Image of viewpoint 4822 (score 0.41)" with why no
/// verdict was checked.
std::string answer_line(const ExecutorResult& result);

/// What a "no" cannot speak for: "; 18 % of where it could be is out of sight" when at least 5 %
/// of the field's mass is unobservable (VerdictReport::unobservable_mass), else "". Both answer
/// lines (this one and memory::answer_line) append it.
std::string out_of_sight_note(const VerdictReport& verdict);

/// An evidence image with its detections drawn: a box per detection (green) with its target and
/// confidence above it.
render::Image evidence_figure(const Evidence& evidence);

/// Short lines for people: descriptor, status, final viewpoint and score, simulated time and
/// distance, re-estimations and goal changes with their reasons.
std::string to_text(const ExecutorResult& result);

}  // namespace qaview::execution
