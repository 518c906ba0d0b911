#pragma once
// bench_execution's full-rate part (issue "Keep up with a real depth camera"): the main job's
// question answered with a depth camera at a real camera's resolution and rate, in simulated
// time paced by the wall clock (sim::SimulationOptions::real_time, so a loop too slow for the
// camera drops frames as on a robot), then its frames replayed: per-frame times, the v* of the
// two ray tracings, OctoMap's insertPointCloud (with and without discretize) on the same frames,
// and the same frames in the 4x and 16x floors.
#include <filesystem>

#include <nlohmann/json.hpp>

#include "qaview/base/query.hpp"
#include "qaview/execution/live_scorer.hpp"

namespace qaview::bench {

/// What the full-rate part runs.
struct FullRateOptions {
  int width = 640;  ///< depth pixels
  int height = 480;
  double hz = 30;                   ///< depth frames per second
  std::size_t octomap_frames = 60;  ///< frames (evenly spaced) OctoMap's insert is timed on
  std::size_t floor_frames = 300;   ///< first frames replayed into the 4x and 16x floors (0: none)
  int floors_up_to = 16;            ///< the largest floor scale replayed (4 or 16)
};

/// Runs it on the example building written at `world1` (scratch folders under `tmp`); prints
/// the figures on stdout and returns them as the JSON's `full_rate`.
nlohmann::json full_rate(const std::filesystem::path& world1, const std::filesystem::path& tmp,
                         const base::Query& query, const FullRateOptions& options,
                         const execution::LiveScorerOptions& live);

}  // namespace qaview::bench
