// Experiment I in simulation (issue #11): do the images the robot returns answer the paper's five
// questions? Each question over ground-truth worlds with the true answer alternating yes / no,
// answered by qaview's closed loop, prior-only, nearest and the oracle on the same world; each
// image judged from the truth (qaview/experiment/judge.hpp). Prints one line per run, the table
// and the targets; --json writes the report after every scenario (an interrupted run keeps what
// it measured), --figures the Fig. 3 grid, Fig. 4 runs and the Fig. 5 bars; --jobs N runs N
// scenarios at once (default: the cores online; the results do not depend on it). README.md beside.
// Run: <build>/benchmarks/answering/bench_answering [--runs-per-question N] [--first-seed K]
//      [--questions Q1,Q2] [--methods qaview,oracle] [--json OUT.json] [--figures DIR] [--work DIR]
//      [--max-wall-s S] [--jobs N]
#include <unistd.h>

#include <algorithm>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <functional>
#include <iterator>
#include <map>
#include <mutex>
#include <optional>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "bench_support.hpp"
#include "figures.hpp"
#include "qaview/core/atomic_file.hpp"
#include "qaview/core/error.hpp"
#include "qaview/core/stopwatch.hpp"
#include "qaview/execution/trace.hpp"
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
  double max_wall_s = 0;                                                     // 0: no limit
  int jobs = static_cast<int>(std::max(1L, sysconf(_SC_NPROCESSORS_ONLN)));  // scenarios at once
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
    else if (s == "--jobs" && more)
      a.jobs = std::max(1, std::atoi(argv[++i]));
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

/// Whether the run is a candidate for a Fig. 4 picture: qaview and prior-only on Q2 runs with
/// the lab's door closed and on Q3 runs (the whiteboard). The first two candidate scenarios of
/// each question, in scenario order, get theirs written.
bool figure_candidate(const Scenario& s, const std::string& method) {
  if (method != "qaview" && method != "prior_only") return false;
  const auto& q = s.question.id;
  if (q == "Q2")
    return std::any_of(s.differs.begin(), s.differs.end(),
                       [](const std::string& d) { return d == "door_robotics_lab closed"; });
  return q == "Q3";
}

/// What one scenario produced, handed in scenario order to the report.
struct ScenarioOutcome {
  json scenario;
  std::vector<Record> records;
  std::vector<std::string> lines;                              ///< one printed line per method run
  std::vector<std::pair<std::string, render::Image>> figures;  ///< file stem -> Fig. 4 picture
  /// Fig. 3's image: qaview_sure's decisive image with its boxes and verdict (qaview's image
  /// when qaview_sure did not run).
  std::optional<GridCell> grid_cell;
  bool truth_yes = false;
  std::string descriptor;
};

/// Makes scenario (q, i) and runs every method on it.
ScenarioOutcome run_scenario(ScenarioMaker& maker, const std::string& q, int i, const Args& args,
                             const experiment::TrialOptions& options,
                             const std::map<std::string, experiment::Method>& by_name) {
  ScenarioOutcome out;
  const Stopwatch make_watch;
  const auto s = maker.make(q, i);
  out.truth_yes = s.trial.truth_yes;
  out.descriptor = s.question.judged.location + " " + s.question.judged.target;
  out.scenario = {{"question", q},
                  {"index", i},
                  {"text", s.question.text},
                  {"seed", s.seed},
                  {"truth", s.trial.truth_yes ? "yes" : "no"},
                  {"start", s.start},
                  {"targets", s.trial.targets},
                  {"forced", s.changes},
                  {"differs", s.differs},
                  {"make_s", make_watch.seconds()}};
  // What the methods share, loaded once (a failure is every method's).
  std::optional<experiment::TrialWorld> world;
  std::string load_error;
  try {
    world.emplace(experiment::load_trial_world(s.trial, options));
    out.scenario["load_s"] = world->load_s;
  } catch (const Error& e) {
    load_error = std::string("error: ") + e.what();
  }
  // The paper's loop (qaview) is the prefix of look-until-sure (qaview_sure) up to its first
  // image: when both run, qaview's outcome is taken from qaview_sure's single_view
  // (experiment::single_view_outcome) instead of driving the same run again.
  std::vector<std::string> order = args.methods;
  const auto at = [&](const std::string& m) { return std::find(order.begin(), order.end(), m); };
  const bool derive = at("qaview") != order.end() && at("qaview_sure") != order.end();
  if (derive) {
    order.erase(at("qaview"));
    order.insert(std::next(at("qaview_sure")), "qaview");
  }
  std::optional<experiment::MethodOutcome> sure;
  for (const auto& m : order) {
    auto o = options;
    o.figure = !args.figures.empty() && figure_candidate(s, m);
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
        auto run = derive && m == "qaview" && sure && sure->result.single_view
                       ? experiment::single_view_outcome(s.trial, *world, *sure, o)
                       : experiment::run_method(s.trial, *world, by_name.at(m), o);
        if (m == "qaview_sure") sure = run;
        r.status = execution::to_string(run.result.status);
        r.verdict = run.verdict;
        r.decisive = run.verdict.decisive;
        r.sim_s = run.result.sim_time_s;
        r.path_m = run.result.distance_m;
        r.goal_changes = run.result.goal_changes;
        r.wall_s = run.wall_s;
        r.load_s = run.wall_s - run.result.timing.wall_s;
        r.setup_s = run.result.timing.setup_s;
        r.integrate_s = run.result.timing.integrate_s;
        r.score_s = run.result.timing.score_s;
        r.frames = run.result.timing.frames;
        r.answer = run.answer;
        r.reachable_mass = world->reachable_mass;
        r.best_view_mass = world->best_view_mass;
        if (run.figure) out.figures.emplace_back(q + "_" + std::to_string(i) + "_" + m, std::move(*run.figure));
        if (m == "qaview_sure" && run.result.verdict.decisive >= 0) {
          const auto& e = run.result.verdict.evidence[static_cast<std::size_t>(run.result.verdict.decisive)];
          out.grid_cell = GridCell{execution::evidence_figure(e), execution::to_string(run.result.verdict.verdict)};
        } else if (m == "qaview_sure") {
          out.grid_cell =
              GridCell{render::Image(320, 240, {225, 225, 225}), execution::to_string(run.result.verdict.verdict)};
        } else if (run.frame && m == "qaview" && !out.grid_cell) {
          out.grid_cell = GridCell{run.frame->camera.image, {}};
        }
      } catch (const Error& e) {
        r.status = std::string("error: ") + e.what();
      }
    }
    char line[512];
    std::snprintf(line, sizeof line,
                  "%s #%d seed %llu %-9s truth %s %-10s %-12s dec %d px %5zu prior %.2f true %.2f sim %5.1f s path "
                  "%4.1f m goals %2d wall %5.1f s (load %.1f setup %.1f integrate %.1f score %.1f, %zu frames) "
                  "verdict %s (%s, %zu images)%s%s\n",
                  q.c_str(), i, static_cast<unsigned long long>(s.seed), s.start.c_str(), r.truth_yes ? "yes" : "no ",
                  m.c_str(), r.status.substr(0, 40).c_str(), r.decisive, r.verdict.target_pixels,
                  r.verdict.prior_mass_shown, r.verdict.true_mass_shown, r.sim_s, r.path_m, r.goal_changes, r.wall_s,
                  r.load_s, r.setup_s, r.integrate_s, r.score_s, r.frames,
                  execution::to_string(r.answer.verdict).c_str(), r.answer.decisive ? "decisive" : "not decisive",
                  r.answer.images,
                  s.differs.empty() ? "" : "  differs: ", s.differs.empty() ? "" : s.differs.front().c_str());
    out.lines.push_back(line);
    out.records.push_back(std::move(r));
  }
  return out;
}

/// Runs the scenarios on `jobs` threads, hands each outcome to `report` in scenario order (on
/// the calling thread) and starts no scenario once `cut()` says so. Returns whether it did cut.
/// The scenarios are independent (their own world folders and loaded worlds), so an outcome does
/// not depend on the number of jobs.
bool run_scenarios(const std::vector<std::pair<std::string, int>>& order, int jobs,
                   const std::function<ScenarioOutcome(const std::string&, int)>& run, const std::function<bool()>& cut,
                   const std::function<void(ScenarioOutcome&)>& report) {
  std::mutex mutex;
  std::condition_variable done;
  std::vector<std::optional<ScenarioOutcome>> outcomes(order.size());
  std::exception_ptr failure;
  std::size_t next = 0, started = 0;
  bool stop = false;
  auto work = [&] {
    for (;;) {
      std::size_t k;
      {
        std::lock_guard lock(mutex);
        if (stop || next == order.size()) return;
        if (cut()) {
          stop = true;
          done.notify_all();
          return;
        }
        k = next++;
        ++started;
      }
      try {
        auto outcome = run(order[k].first, order[k].second);
        std::lock_guard lock(mutex);
        outcomes[k] = std::move(outcome);
      } catch (...) {
        std::lock_guard lock(mutex);
        if (!failure) failure = std::current_exception();
        stop = true;
      }
      done.notify_all();
    }
  };
  std::vector<std::thread> threads;
  for (int t = 0; t < jobs; ++t) threads.emplace_back(work);
  std::size_t reported = 0;
  for (;;) {
    std::unique_lock lock(mutex);
    done.wait(lock, [&] {
      return (reported < order.size() && outcomes[reported]) || failure || (stop && reported == started) ||
             reported == order.size();
    });
    if (failure || reported == order.size() || !outcomes[reported]) break;
    ScenarioOutcome outcome = std::move(*outcomes[reported]);
    outcomes[reported].reset();
    lock.unlock();
    report(outcome);
    ++reported;
  }
  for (auto& t : threads) t.join();
  if (failure) std::rethrow_exception(failure);
  return reported < order.size();
}

}  // namespace

int main(int argc, char** argv) {
  Args args;
  if (!parse(argc, argv, args)) {
    std::fprintf(stderr,
                 "usage: bench_answering [--runs-per-question N] [--first-seed K] [--questions Q1,..] "
                 "[--methods qaview,prior_only,nearest,oracle] [--json OUT.json] [--figures DIR] [--work DIR] "
                 "[--max-wall-s S] [--jobs N]\n");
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
    const experiment::TrialOptions options;
    std::vector<Record> records;
    json report;
    report["machine"] = {{"cores_online", sysconf(_SC_NPROCESSORS_ONLN)},
                         {"load_average_start", bench::load_average()}};
    report["options"] = {{"runs_per_question", args.runs},
                         {"first_seed", args.first_seed},
                         {"min_target_pixels", options.judge.min_target_pixels},
                         {"min_prior_mass_fraction", options.judge.min_prior_mass_fraction},
                         {"max_distance_m", options.judge.max_distance_m},
                         {"union_fraction", options.union_fraction},
                         {"jobs", args.jobs}};
    json scenarios = json::array();
    std::map<std::string, GridColumn> grid;
    std::map<std::string, int> drawn;  // question -> scenarios whose Fig. 4 pictures were written
    const Stopwatch total;
    const double cpu0 = bench::cpu_now();
    // Runs outermost, so that a cut-short experiment has runs of every question.
    std::vector<std::pair<std::string, int>> order;
    for (int i = 0; i < args.runs; ++i)
      for (const auto& q : args.questions) order.emplace_back(q, i);
    const auto write_report = [&](bool cut) {
      json rs = json::array();
      for (const auto& r : records) rs.push_back(to_json(r));
      report["runs"] = rs;
      report["scenarios"] = scenarios;
      const auto sum = summary(records);
      report["methods"] = sum.at("methods");
      report["questions"] = sum.at("questions");
      report["targets"] = targets(records);
      report["coverage"] = coverage(records);
      report["wall_s"] = total.seconds();
      report["cpu_s"] = bench::cpu_now() - cpu0;
      report["machine"]["load_average_end"] = bench::load_average();
      report["cut_short_by_max_wall_s"] = cut;
      write_text_atomically(args.json_path, report.dump(2) + "\n");
    };
    const bool cut = run_scenarios(
        order, args.jobs,
        [&](const std::string& q, int i) { return run_scenario(maker, q, i, args, options, by_name); },
        [&] { return args.max_wall_s > 0 && total.seconds() > args.max_wall_s; },
        [&](ScenarioOutcome& o) {
          const std::string q = o.scenario["question"];
          for (const auto& line : o.lines) std::fputs(line.c_str(), stdout);
          std::fflush(stdout);
          if (!o.figures.empty() && drawn[q]++ < 2)
            for (const auto& [stem, image] : o.figures)
              render::write_png(fs::path(args.figures) / ("fig4_" + stem + ".png"), image);
          auto& column = grid[q];
          column.question = q;
          column.descriptor = o.descriptor;
          auto& cell = o.truth_yes ? column.yes : column.no;
          if (o.grid_cell && cell.size() < 2) cell.push_back(std::move(*o.grid_cell));
          scenarios.push_back(std::move(o.scenario));
          records.insert(records.end(), o.records.begin(), o.records.end());
          if (!args.json_path.empty()) write_report(false);
        });
    if (cut && !args.json_path.empty()) write_report(true);
    std::printf("\n%s", table(records, args.methods).c_str());
    std::printf("\nverdicts on the answerable runs:\n%s", verdict_table(records, args.methods).c_str());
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
