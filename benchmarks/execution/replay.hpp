#pragma once
// What bench_execution's parts share: recording a run's depth frames, replaying them into a fresh
// M3D with a LiveScorer (timed per frame), and OctoMap's own insertPointCloud on the same frames.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <vector>

#include <octomap/OcTree.h>
#include <nlohmann/json.hpp>

#include "qaview/base/query.hpp"
#include "qaview/base/scene.hpp"
#include "qaview/execution/live_scorer.hpp"
#include "qaview/execution/robot.hpp"
#include "qaview/session/session.hpp"
#include "qaview/sim/simulation.hpp"

namespace qaview::bench {

/// A depth sensor that passes on another's frames and keeps a copy of each.
class RecordingDepthSensor final : public execution::DepthSensor {
public:
  explicit RecordingDepthSensor(execution::DepthSensor& inner) : inner_(&inner) {}
  std::optional<execution::DepthFrame> poll() override {
    auto f = inner_->poll();
    if (f) frames.push_back(*f);
    return f;
  }
  std::vector<execution::DepthFrame> frames;

private:
  execution::DepthSensor* inner_;
};

/// The p-quantile (nearest rank) of `v`; 0 for no values.
double percentile(std::vector<double> v, double p);
/// {median_ms, p95_ms, max_ms} of durations in seconds.
nlohmann::json stats_ms(const std::vector<double>& seconds);
/// The example building of `scale` written to `dir` (its prior with seed 1, as the main job);
/// returns its world.yaml.
std::filesystem::path write_example(const std::filesystem::path& dir, int scale);
/// Session options with the prior's and the topological map's seed.
session::SessionOptions seeded(std::uint64_t seed);

/// A question answered by the simulated robot on a world, as qaview-ask does it (Session over a
/// Simulation from the reception, seed 1), with a depth sensor in between that records every
/// frame the loop polled.
struct RecordedRun {
  execution::ExecutorResult result;
  std::vector<execution::DepthFrame> frames;
  double load_s = 0;  ///< loading the scene and the truth
  double wall_s = 0;  ///< loading and the run
  std::size_t frames_rendered = 0;
};
/// `adjust` changes the simulation's options (the depth camera, real-time pacing) first.
RecordedRun record_run(const std::filesystem::path& world, const base::Query& query,
                       const execution::LiveScorerOptions& live,
                       const std::function<void(sim::SimulationOptions&)>& adjust = {});

/// A frame as OctoMap's insertPointCloud takes it.
void to_octomap(const execution::DepthFrame& frame, octomap::Pointcloud& cloud, octomap::point3d& origin);

/// Per-frame times and counts of a replay.
struct Replay {
  std::vector<double> live_s, insert_s, field_s, update_s, caster_s, cast_s, score_s, scratch_s;
  std::vector<double> rays, recast, flips, box_volume;  // per frame
  std::vector<int> best;                                // v* after each frame (-1: none)
  std::size_t flipped = 0, mismatches = 0;
  std::size_t candidates = 0, viewpoints = 0, index_bytes = 0, reach_bytes = 0, m3d_bytes = 0;
  bool final_equal_from_scratch = false;  ///< v* after the last frame equals a from-scratch score's
  std::unique_ptr<octomap::OcTree> m3d;   ///< the M3D after the last frame
};

/// Replays `frames` into a fresh M3D of `scene` with a LiveScorer for `query`; per frame the
/// integration and re-estimation times. With `scratch_every` > 0, every so many frames also the
/// from-scratch score of the same M3D (timed, and checked equal); the last frame's always.
Replay replay(const base::Scene& scene, const base::Query& query, const std::vector<execution::DepthFrame>& frames,
              int scratch_every, const execution::LiveScorerOptions& options, bool verbose = false);

/// VoxelMap::insert_point_cloud against OctoMap's insertPointCloud (discretize off, the same
/// range) frame by frame into two copies of `prior`; then every leaf of either tree is looked up
/// in the other and their occupancy classes (unknown, free, occupied) compared.
struct InsertComparison {
  std::vector<double> ours_s, octomap_s, points;
  std::size_t compared = 0, mismatches = 0;
};
InsertComparison compare_insert(const octomap::OcTree& prior, const std::vector<execution::DepthFrame>& frames);

/// Leaves of either tree classified (unknown, free, occupied) differently in the other.
struct TreeDifference {
  std::size_t compared = 0, differ = 0;
  std::size_t occupancy_differ = 0;  ///< of which occupied in one, not in the other
};
TreeDifference compare_trees(const octomap::OcTree& a, const octomap::OcTree& b);

}  // namespace qaview::bench
