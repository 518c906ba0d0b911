#include "tool_support.hpp"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <charconv>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <exception>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>

#include "qaview/core/error.hpp"

namespace po = boost::program_options;

namespace qaview::tools {
namespace {

// The one piece of global state of a tool (never of the library): what the signal handler sets.
std::atomic<bool> g_cancel{false};
extern "C" void on_cancel_signal(int sig) {
  g_cancel.store(true);
  std::signal(sig, SIG_DFL);  // a second Ctrl-C ends the tool at once
}

/// Installs the handlers once (a second call would re-arm them after a first Ctrl-C).
void install_cancel_handlers() {
  static const bool installed = [] {
    std::signal(SIGINT, on_cancel_signal);
    std::signal(SIGTERM, on_cancel_signal);
    return true;
  }();
  (void)installed;
}

}  // namespace

int run(const char* tool, const std::function<int()>& body) {
  // Before any work: a Ctrl-C while the inputs still load sets the flag that the first check of
  // the long work reads (a shell starts a background command with SIGINT ignored until then).
  install_cancel_handlers();
  try {
    return body();
  } catch (const po::error& e) {
    std::cerr << tool << ": " << e.what() << "\n(try '" << tool << " --help')\n";
    return kUsage;
  } catch (const qaview::Cancelled&) {
    std::cerr << tool << ": cancelled\n";
    return kError;
  } catch (const qaview::Error& e) {
    std::cerr << tool << ": error: " << e.what() << "\n";
    return kError;
  } catch (const std::exception& e) {
    std::cerr << tool << ": internal error: " << e.what() << "\n";
    return kError;
  }
}

bool parse_command_line(int argc, char** argv, const po::options_description& options, po::variables_map& vm,
                        const po::positional_options_description* positional) {
  auto parser = po::command_line_parser(argc, argv).options(options);
  if (positional) parser.positional(*positional);
  po::store(parser.run(), vm);
  if (vm.count("help")) {
    std::cout << options << "\n";
    return false;
  }
  po::notify(vm);
  return true;
}

bool progress_wanted(bool forced) {
  return forced || ::isatty(STDERR_FILENO) == 1;
}

Progress stderr_progress(bool enabled) {
  Progress p;
  if (!enabled) return p;
  struct State {
    std::string stage;
    int last_percent = -1;
  };
  auto state = std::make_shared<State>();
  p.report = [state](std::string_view stage, double fraction) {
    const int percent = static_cast<int>(std::lround(std::clamp(fraction, 0.0, 1.0) * 100));
    if (stage == state->stage && percent == state->last_percent) return;
    if (stage != state->stage && !state->stage.empty()) std::fputc('\n', stderr);
    state->stage = std::string(stage);
    state->last_percent = percent;
    const int filled = percent / 5;
    std::fprintf(stderr, "\r%-24s [%-20s] %3d%%", state->stage.c_str(), std::string(filled, '#').c_str(), percent);
    if (percent >= 100) {
      std::fputc('\n', stderr);
      state->stage.clear();
    }
    std::fflush(stderr);
  };
  return p;
}

Progress tool_progress(bool forced) {
  Progress p = stderr_progress(progress_wanted(forced));
  install_cancel_handlers();
  p.cancel = &g_cancel;
  return p;
}

void validate(boost::any& out, const std::vector<std::string>& values, Seed*, int) {
  po::validators::check_first_occurrence(out);
  const std::string& s = po::validators::get_single_string(values);
  Seed seed;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), seed.value);
  if (s.empty() || ec != std::errc() || end != s.data() + s.size())
    throw po::validation_error(po::validation_error::invalid_option_value);
  out = seed;
}

void throw_if_invalid_option(const Validation& v, const std::vector<OptionName>& names, const char* owner) {
  if (!v) return;
  for (const OptionName& n : names)
    if (v->field == n.field) throw po::error(std::string("--") + n.option + ": " + v->reason);
  throw_if_invalid(v, owner);
}

namespace {

/// The whole of `text` as a finite number, else nullopt.
std::optional<double> finite_number(const std::string& text) {
  std::size_t used = 0;
  double v = 0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    return std::nullopt;
  }
  if (used == 0 || used != text.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

}  // namespace

std::vector<double> parse_numbers(const std::string& text, std::size_t count, const char* option) {
  std::vector<double> out;
  std::istringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    const auto v = finite_number(item);
    if (!v) throw po::validation_error(po::validation_error::invalid_option_value, option, text);
    out.push_back(*v);
  }
  if (out.size() != count || (!text.empty() && text.back() == ','))
    throw po::validation_error(po::validation_error::invalid_option_value, option, text);
  return out;
}

DepthStream parse_depth_stream(const std::string& text, const char* option) {
  const auto bad = [&](const std::string& why) {
    return po::error(std::string("--") + option + ": " + why + " (expected WIDTHxHEIGHT@HZ, e.g. 640x480@30; got '" +
                     text + "')");
  };
  const std::size_t x = text.find('x'), at = text.find('@');
  if (x == std::string::npos || at == std::string::npos || at < x) throw bad("malformed");
  const auto pixels = [&](const std::string& part, const char* what) {
    const bool digits =
        !part.empty() && std::all_of(part.begin(), part.end(), [](unsigned char c) { return std::isdigit(c) != 0; });
    if (!digits) throw bad(std::string("the ") + what + " is not a whole number");
    const double v = finite_number(part).value_or(0);
    if (v < 1 || v > 4096) throw bad(std::string("the ") + what + " must be in [1, 4096] pixels");
    return static_cast<int>(v);
  };
  DepthStream d;
  d.width = pixels(text.substr(0, x), "width");
  d.height = pixels(text.substr(x + 1, at - x - 1), "height");
  d.hz = finite_number(text.substr(at + 1)).value_or(0);
  if (!(d.hz > 0 && d.hz <= 1000)) throw bad("the rate must be a number of frames per second in (0, 1000]");
  return d;
}

execution::Pose2D parse_pose(const std::string& text, const char* option) {
  const auto p = parse_numbers(text, 3, option);
  return execution::Pose2D{p[0], p[1], p[2]};
}

}  // namespace qaview::tools
