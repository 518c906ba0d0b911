#pragma once
// Shared plumbing of the qaview-* tools: error-to-exit-code mapping and a
// stderr progress printer. Tools keep no logic of their own beyond this.

#include <boost/program_options.hpp>
#include <cstdint>
#include <functional>
#include <initializer_list>
#include <string>
#include <vector>

#include "qaview/core/progress.hpp"
#include "qaview/core/validation.hpp"
#include "qaview/execution/robot.hpp"

namespace qaview::tools {

/// Exit codes shared by every tool.
enum ExitCode : int {
  kOk = 0,
  kError = 1,
  kUsage = 2,
  kNotAQuestion = 3,  ///< the text is not a question one viewpoint can answer (qaview-parse, qaview-score)
  kNotAnswered = 4,   ///< a valid question the robot could not answer (qaview-ask: the reason on stderr)
};

/// Runs `body` and maps exceptions to exit codes: qaview::Error → 1 (message on stderr, prefixed
/// with the tool name), bad options → 2 (with the usage hint), anything else → 1. Installs the
/// SIGINT / SIGTERM handlers of tool_progress() first, so that a Ctrl-C while the inputs still
/// load cancels the work at its first check.
int run(const char* tool, const std::function<int()>& body);

/// Parses the command line; prints `options` and returns false when --help was given.
/// Throws boost::program_options errors for bad usage (run() maps them to exit code 2).
bool parse_command_line(int argc, char** argv, const boost::program_options::options_description& options,
                        boost::program_options::variables_map& vm,
                        const boost::program_options::positional_options_description* positional = nullptr);

/// A Progress that draws a one-line progress bar on stderr when `enabled`
/// (use progress_wanted() to decide) and does nothing otherwise.
Progress stderr_progress(bool enabled);

/// True when progress should be shown: `forced` (the --progress flag) or stderr is a terminal.
bool progress_wanted(bool forced);

/// The progress of a tool's long work: a bar on stderr when progress_wanted(forced), and a cancel
/// flag that SIGINT and SIGTERM set (their handlers installed once, by run() or this call), so
/// Ctrl-C stops the work with qaview::Cancelled and no output is committed.
Progress tool_progress(bool forced);

/// `count` comma-separated numbers ("X,Y" or "X,Y,THETA"), finite; a boost::program_options
/// validation_error naming `option` otherwise.
std::vector<double> parse_numbers(const std::string& text, std::size_t count, const char* option);

/// A pose "X,Y,THETA" (map-frame metres and radians) of parse_numbers(): a
/// boost::program_options validation_error naming `option` otherwise.
execution::Pose2D parse_pose(const std::string& text, const char* option);

/// A depth camera's stream: its image size and frame rate.
struct DepthStream {
  int width = 0, height = 0;  ///< pixels, in [1, 4096]
  double hz = 0;              ///< frames per second, in (0, 1000]
};
/// "WIDTHxHEIGHT@HZ" (e.g. "640x480@30"); bad usage otherwise (a boost::program_options error
/// naming `option` and the expected form).
DepthStream parse_depth_stream(const std::string& text, const char* option);

/// A `--seed` value: an unsigned 64-bit integer written in decimal. "-1" and other negative or
/// out-of-range text is a usage error (boost would wrap "-1" to 2^64 - 1).
struct Seed {
  std::uint64_t value = 0;
};
/// boost::program_options' parser of Seed (found by argument-dependent lookup).
void validate(boost::any& out, const std::vector<std::string>& values, Seed*, int);

/// The command-line option that sets an options struct's field, for messages.
struct OptionName {
  const char* field;   ///< validate()'s name, e.g. `burn_in`
  const char* option;  ///< without the dashes, e.g. `burn-in`
};
/// When `v` holds a reason: a usage error (exit code 2) naming the option that set the field when
/// `names` lists it (`--burn-in: must be in [0, sweeps) ...`), else InvalidArgument(`owner::field`).
void throw_if_invalid_option(const Validation& v, const std::vector<OptionName>& names, const char* owner);

}  // namespace qaview::tools
