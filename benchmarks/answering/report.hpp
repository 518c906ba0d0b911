#pragma once
// The records of Experiment I and what is made of them: the per-question and overall tallies,
// the printed table, the JSON summary (reference.json's `methods` and `questions`) and the
// issue's targets measured on the runs.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "qaview/experiment/judge.hpp"
#include "qaview/experiment/trial.hpp"

namespace qaview::experiment::bench {

/// One method's run on one scenario.
struct Record {
  std::string question, method, start, status;
  int index = 0;
  std::uint64_t seed = 0;
  bool truth_yes = false, decisive = false;
  std::vector<std::string> differs;  ///< where the truth differs from the prior near the target
  Verdict verdict;
  double sim_s = 0, path_m = 0, wall_s = 0;
  int goal_changes = 0;
  double load_s = 0, setup_s = 0, integrate_s = 0, score_s = 0;  ///< wall seconds of the parts
  std::size_t frames = 0;                                        ///< depth frames integrated
  VerdictOutcome answer;                                         ///< yes / no / cannot tell, judged
  double reachable_mass = 0, best_view_mass = 0;                 ///< of the scenario (TrialWorld)
};

nlohmann::json to_json(const Record& r);

/// Aggregates of one method over a set of runs; `answerable` = runs where the oracle was decisive
/// (every run when the oracle did not run).
struct Tally {
  int runs = 0, answered = 0, decisive = 0, answerable = 0, decisive_answerable = 0;
  double sim_s = 0, path_m = 0, goals = 0, wall_s = 0;
  /// Verdict counts over a set of runs (issue #24's metrics).
  struct Verdicts {
    int runs = 0, correct = 0, false_no = 0, false_yes = 0, cannot_tell = 0, decisive = 0;
    double images = 0, sim_s = 0;
    std::map<std::string, int> causes;  ///< cannot-tell causes (the status)
    void add(const Record& r);
    /// verdict_accuracy, false_no_rate, false_yes_rate, cannot_tell_rate (with its causes),
    /// decisive_rate, mean_images, mean_sim_time_s, runs.
    nlohmann::json to_json() const;
  };
  Verdicts on_answerable, on_all;
  void add(const Record& r, bool oracle_decisive);
  /// The paper's judge: decisive answer images over all runs.
  double rate() const { return runs ? static_cast<double>(decisive) / runs : 0; }
  /// The paper's judge's paper_decisive_rate, runs, mean_sim_time_s, mean_path_m and the rest,
  /// and the verdicts' metrics over the answerable runs (with `all_runs`).
  nlohmann::json to_json() const;
};

/// True for a run that could not be made (status `error: ...`); tallies and targets leave it out.
bool failed(const Record& r);

/// Question id (and `all`) -> method -> tally.
using Tallies = std::map<std::string, std::map<std::string, Tally>>;
Tallies tally(const std::vector<Record>& records);

/// The table printed at the end, methods in the order given.
std::string table(const std::vector<Record>& records, const std::vector<std::string>& methods);
/// The verdicts' table: per question and method, over the answerable runs: accuracy, false no,
/// false yes, cannot tell, decisive, images, simulated time.
std::string verdict_table(const std::vector<Record>& records, const std::vector<std::string>& methods);
/// Per question: the runs' mean reachable field mass and the best single view's share of it.
nlohmann::json coverage(const std::vector<Record>& records);

/// `methods` and `questions` of the report (method -> Tally::to_json()).
nlohmann::json summary(const std::vector<Record>& records);

/// The targets measured: qaview's decisive rate against the oracle's on the answerable
/// runs, qaview against prior-only where the truth differs from the prior near the target, the
/// simulated time against the oracle's (its drive straight to the best viewpoint); JSON and lines
/// for people.
nlohmann::json targets(const std::vector<Record>& records);
std::string targets_text(const nlohmann::json& targets);
/// The paper's targets (issue #11) of targets_text().
std::string paper_targets_text(const nlohmann::json& targets);

}  // namespace qaview::experiment::bench
