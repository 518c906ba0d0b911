#pragma once
// The options of the tools that drive the simulated robot in the world's ground truth
// (qaview-ask, qaview-patrol, qaview-serve): the world, its truth files, the start and the seed, read into a
// session's sources and options.

#include <boost/program_options.hpp>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "qaview/session/session.hpp"
#include "tool_support.hpp"

namespace qaview::tools {

/// What the options read; add() declares them, session() turns them into a simulated session.
struct SimulatedRobotOptions {
  std::string world, truth, truth_labels, truth_json, start;
  Seed seed{1};                    ///< --seed: "-1" and other negative text is bad usage (exit code 2)
  std::string detector = "noisy";  ///< --detector: noisy, exact or none (other text is bad usage)

  /// Declares --world, --truth, --truth-labels, --truth-json, --start, --seed and --detector.
  void add(boost::program_options::options_description& options);
  /// The sources and options of the session (start parsed: a validation_error naming `start`).
  session::SimulatedSources sources() const;
  session::SessionOptions session_options() const;
  /// Sets the simulation from the world's manifest (read now), seeded.
  void add_simulation(session::SessionOptions& options) const;
};

/// The simulated detector named by --detector: `noisy` (the documented noise model), `exact`
/// (noise-free) or `none` (std::nullopt), seeded with `seed`. Other text is bad usage (a
/// validation_error naming `detector`).
std::optional<sim::LabelDetectorOptions> detector_options(const std::string& name, std::uint64_t seed);

/// Every file a simulated session over `sources` reads (the scene's files and the truth's), for
/// a tool's output policy (OutputSet::add_inputs).
std::vector<std::filesystem::path> session_inputs(const session::SimulatedSources& sources);

}  // namespace qaview::tools
