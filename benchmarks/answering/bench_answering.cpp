// Experiment I in simulation (issue #11): do the images the robot returns answer the paper's five
// questions? Each question over ground-truth worlds with the true answer alternating yes / no,
// answered by qaview's closed loop, prior-only, nearest and the oracle on the same world; each
// image judged from the truth (qaview/experiment/judge.hpp). Prints one line per run, the table
// and the targets; --json writes the report after every scenario (an interrupted run keeps what
// it measured), --figures the Fig. 3 grid, Fig. 4 runs and the Fig. 5 bars. README.md beside.
// Run: <build>/benchmarks/answering/bench_answering [--runs-per-question N] [--first-seed K]
//      [--questions Q1,Q2] [--methods qaview,oracle] [--json OUT.json] [--figures DIR] [--work DIR]
//      [--max-wall-s S]
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <sstream>

#include <nlohmann/json.hpp>

#include "bench_support.hpp"
#include "figures.hpp"
#include "qaview/core/atomic_file.hpp"
#include "qaview/core/error.hpp"
#include "qaview/core/stopwatch.hpp"
#include "qaview/experiment/trial.hpp"
#include "qaview/render/image.hpp"
#include "report.hpp"
#include "scenarios.hpp"

using namespace qaview;
using namespace qaview::experiment::bench;
using json = nlohmann::json;
namespace fs = std::filesystem;

namespace {

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream in(s);
  for (std::string item; std::getline(in, item, ',');)
    if (!item.empty()) out.push_back(item);
  return out;
}

struct Args {
  int runs = 20;
  std::uint64_t first_seed = 1;
  std::string json_path, figures, work;
  double max_wall_s = 0;  // 0: no limit
  std::vector<std::string> questions = question_ids(), methods;
};

bool parse(int argc, char** argv, Args& a) {
  for (auto m : experiment::all_methods()) a.methods.push_back(experiment::to_string(m));
  for (int i = 1; i < argc; ++i) {
    const std::string s = argv[i];
    const bool more = i + 1 < argc;
    if (s == "--runs-per-question" && more)
      a.runs = std::max(1, std::atoi(argv[++i]));
    else if (s == "--first-seed" && more)
      a.first_seed = std::strtoull(argv[++i], nullptr, 10);
    else if (s == "--json" && more)
      a.json_path = argv[++i];
    else if (s == "--figures" && more)
      a.figures = argv[++i];
    else if (s == "--work" && more)
      a.work = argv[++i];
    else if (s == "--max-wall-s" && more)
      a.max_wall_s = std::atof(argv[++i]);
    else if (s == "--questions" && more)
      a.questions = split(argv[++i]);
    else if (s == "--methods" && more)
      a.methods = split(argv[++i]);
    else
      return false;
  }
  return true;
}

/// Whether the run gets its Fig. 4 picture: qaview and prior-only on the first two Q2 runs with
/// the lab's door closed and the first two Q3 runs (the whiteboard).
bool wants_figure(const Scenario& s, const std::string& method, std::map<std::string, int>& drawn) {
  if (method != "qaview" && method != "prior_only") return false;
  const auto& q = s.question.id;
  if (q == "Q2") {
    const bool closed = std::any_of(s.differs.begin(), s.differs.end(),
                                    [](const std::string& d) { return d == "door_robotics_lab closed"; });
    if (!closed) return false;
  } else if (q != "Q3") {
    return false;
  }
  return drawn[q + "_" + std::to_string(s.index)] > 0 || drawn[q] < 2;
}

}  // namespace

int main(int argc, char** argv) {
  Args args;
  if (!parse(argc, argv, args)) {
    std::fprintf(stderr,
                 "usage: bench_answering [--runs-per-question N] [--first-seed K] [--questions Q1,..] "
                 "[--methods qaview,prior_only,nearest,oracle] [--json OUT.json] [--figures DIR] [--work DIR] "
                 "[--max-wall-s S]\n");
    return 2;
  }
  std::map<std::string, experiment::Method> by_name;
  for (auto m : experiment::all_methods()) by_name[experiment::to_string(m)] = m;
  for (const auto& m : args.methods)
    if (!by_name.count(m)) {
      std::fprintf(stderr, "bench_answering: unknown method '%s'\n", m.c_str());
      return 2;
    }
  try {
    const fs::path dir = args.work.empty()
                             ? fs::temp_directory_path() / ("qaview-bench-answering-" + std::to_string(getpid()))
                             : fs::path(args.work);
    if (!args.figures.empty()) fs::create_directories(args.figures);
    ScenarioMaker maker(dir, args.first_seed);
    experiment::TrialOptions options;
    std::vector<Record> records;
    json report;
    report["machine"] = {{"cores_online", sysconf(_SC_NPROCESSORS_ONLN)},
                         {"load_average_start", bench::load_average()}};
    report["options"] = {{"runs_per_question", args.runs},
                         {"first_seed", args.first_seed},
                         {"min_target_pixels", options.judge.min_target_pixels},
                         {"min_prior_mass_fraction", options.judge.min_prior_mass_fraction},
                         {"max_distance_m", options.judge.max_distance_m}};
    json scenarios = json::array();
    std::map<std::string, GridColumn> grid;
    std::map<std::string, int> drawn;
    const Stopwatch total;
    const double cpu0 = bench::cpu_now();
    bool cut = false;
    // Runs outermost, so that a cut-short experiment has runs of every question.
    for (int i = 0; i < args.runs && !cut; ++i) {
      for (const auto& q : args.questions) {
        if (args.max_wall_s > 0 && total.seconds() > args.max_wall_s) {
          cut = true;
          break;
        }
        const auto s = maker.make(q, i);
        auto& column = grid[q];
        column.question = q;
        column.descriptor = s.question.judged.location + " " + s.question.judged.target;
        scenarios.push_back({{"question", q},
                             {"index", i},
                             {"text", s.question.text},
                             {"seed", s.seed},
                             {"truth", s.trial.truth_yes ? "yes" : "no"},
                             {"start", s.start},
                             {"targets", s.trial.targets},
                             {"forced", s.changes},
                             {"differs", s.differs}});
        // What the methods share, loaded once (a failure is every method's).
        std::optional<experiment::TrialWorld> world;
        std::string load_error;
        try {
          world.emplace(experiment::load_trial_world(s.trial, options));
        } catch (const Error& e) {
          load_error = std::string("error: ") + e.what();
        }
        for (const auto& m : args.methods) {
          auto o = options;
          o.figure = !args.figures.empty() && wants_figure(s, m, drawn);
          Record r;
          r.question = q;
          r.index = i;
          r.seed = s.seed;
          r.method = m;
          r.start = s.start;
          r.truth_yes = s.trial.truth_yes;
          r.differs = s.differs;
          if (!world) {
            r.status = load_error;
          } else {
            try {
              const auto out = experiment::run_method(s.trial, *world, by_name.at(m), o);
              r.status = execution::to_string(out.result.status);
              r.verdict = out.verdict;
              r.decisive = out.verdict.decisive;
              r.sim_s = out.result.sim_time_s;
              r.path_m = out.result.distance_m;
              r.goal_changes = out.result.goal_changes;
              r.wall_s = out.wall_s;
              r.load_s = out.wall_s - out.result.timing.wall_s;
              r.setup_s = out.result.timing.setup_s;
              r.integrate_s = out.result.timing.integrate_s;
              r.score_s = out.result.timing.score_s;
              r.frames = out.result.timing.frames;
              const std::string stem = q + "_" + std::to_string(i) + "_" + m;
              if (out.figure) {
                render::write_png(fs::path(args.figures) / ("fig4_" + stem + ".png"), *out.figure);
                if (drawn[q + "_" + std::to_string(i)]++ == 0) ++drawn[q];
              }
              if (out.frame && m == "qaview") {
                auto& cell = s.trial.truth_yes ? column.yes : column.no;
                if (cell.size() < 2) cell.push_back(out.frame->camera.image);
              }
            } catch (const Error& e) {
              r.status = std::string("error: ") + e.what();
            }
          }
          records.push_back(r);
          std::printf(
              "%s #%d seed %llu %-9s truth %s %-10s %-12s dec %d px %5zu prior %.2f true %.2f sim %5.1f s path "
              "%4.1f m goals %2d wall %5.1f s (load %.1f setup %.1f integrate %.1f score %.1f, %zu frames)%s%s\n",
              q.c_str(), i, static_cast<unsigned long long>(s.seed), s.start.c_str(), r.truth_yes ? "yes" : "no ",
              m.c_str(), r.status.substr(0, 40).c_str(), r.decisive, r.verdict.target_pixels,
              r.verdict.prior_mass_shown, r.verdict.true_mass_shown, r.sim_s, r.path_m, r.goal_changes, r.wall_s,
              r.load_s, r.setup_s, r.integrate_s, r.score_s, r.frames,
              s.differs.empty() ? "" : "  differs: ", s.differs.empty() ? "" : s.differs.front().c_str());
          std::fflush(stdout);
        }
        if (!args.json_path.empty()) {
          json rs = json::array();
          for (const auto& r : records) rs.push_back(to_json(r));
          report["runs"] = rs;
          report["scenarios"] = scenarios;
          const auto sum = summary(records);
          report["methods"] = sum.at("methods");
          report["questions"] = sum.at("questions");
          report["targets"] = targets(records);
          report["wall_s"] = total.seconds();
          report["cpu_s"] = bench::cpu_now() - cpu0;
          report["machine"]["load_average_end"] = bench::load_average();
          report["cut_short_by_max_wall_s"] = cut;
          write_text_atomically(args.json_path, report.dump(2) + "\n");
        }
      }
    }
    if (cut && !args.json_path.empty()) {
      report["cut_short_by_max_wall_s"] = true;
      write_text_atomically(args.json_path, report.dump(2) + "\n");
    }
    std::printf("\n%s", table(records, args.methods).c_str());
    std::printf("%s", targets_text(targets(records)).c_str());
    std::printf("total: %zu method runs on %zu scenarios in %.1f s wall, %.1f s CPU; load average %.2f%s\n",
                records.size(), scenarios.size(), total.seconds(), bench::cpu_now() - cpu0, bench::load_average(),
                cut ? " (cut short by --max-wall-s)" : "");
    if (!args.figures.empty()) {
      render::write_png(fs::path(args.figures) / "fig5_bars.png", bars_figure(records, args.methods));
      std::vector<GridColumn> columns;
      for (const auto& q : args.questions)
        if (grid.count(q)) columns.push_back(grid.at(q));
      render::write_png(fs::path(args.figures) / "fig3_grid.png", grid_figure(columns));
    }
    if (args.work.empty()) fs::remove_all(dir);
  } catch (const Error& e) {
    std::fprintf(stderr, "bench_answering: %s\n", e.what());
    return 1;
  }
  return 0;
}
