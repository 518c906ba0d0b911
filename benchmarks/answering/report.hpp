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
};

nlohmann::json to_json(const Record& r);

/// Aggregates of one method over a set of runs; `answerable` = runs where the oracle was decisive
/// (every run when the oracle did not run).
struct Tally {
  int runs = 0, answered = 0, decisive = 0, answerable = 0, decisive_answerable = 0;
  double sim_s = 0, path_m = 0, goals = 0, wall_s = 0;
  void add(const Record& r, bool oracle_decisive);
  double rate() const { return runs ? static_cast<double>(decisive) / runs : 0; }
  /// decisive_rate, runs, mean_sim_time_s, mean_path_m and the rest.
  nlohmann::json to_json() const;
};

/// True for a run that could not be made (status `error: ...`); tallies and targets leave it out.
bool failed(const Record& r);

/// Question id (and `all`) -> method -> tally.
using Tallies = std::map<std::string, std::map<std::string, Tally>>;
Tallies tally(const std::vector<Record>& records);

/// The table printed at the end, methods in the order given.
std::string table(const std::vector<Record>& records, const std::vector<std::string>& methods);

/// `methods` and `questions` of the report (method -> Tally::to_json()).
nlohmann::json summary(const std::vector<Record>& records);

/// The targets measured: qaview's decisive rate against the oracle's on the answerable
/// runs, qaview against prior-only where the truth differs from the prior near the target, the
/// simulated time against the oracle's (its drive straight to the best viewpoint); JSON and lines
/// for people.
nlohmann::json targets(const std::vector<Record>& records);
std::string targets_text(const nlohmann::json& targets);

}  // namespace qaview::experiment::bench
