#include "report.hpp"

#include <cstdio>
#include <set>
#include <utility>

namespace qaview::experiment::bench {

using json = nlohmann::json;

json to_json(const Record& r) {
  return {{"question", r.question},
          {"index", r.index},
          {"seed", r.seed},
          {"method", r.method},
          {"start", r.start},
          {"truth", r.truth_yes ? "yes" : "no"},
          {"differs", r.differs},
          {"status", r.status},
          {"decisive", r.decisive},
          {"target_pixels", r.verdict.target_pixels},
          {"prior_mass_shown", r.verdict.prior_mass_shown},
          {"true_mass_shown", r.verdict.true_mass_shown},
          {"sim_time_s", r.sim_s},
          {"path_m", r.path_m},
          {"goal_changes", r.goal_changes},
          {"wall_s", r.wall_s},
          {"load_s", r.load_s},
          {"setup_s", r.setup_s},
          {"integrate_s", r.integrate_s},
          {"score_s", r.score_s},
          {"frames", r.frames}};
}

void Tally::add(const Record& r, bool oracle_decisive) {
  ++runs;
  answered += r.status == "answered";
  decisive += r.decisive;
  answerable += oracle_decisive;
  decisive_answerable += oracle_decisive && r.decisive;
  sim_s += r.sim_s;
  path_m += r.path_m;
  goals += r.goal_changes;
  wall_s += r.wall_s;
}

json Tally::to_json() const {
  const double n = runs ? runs : 1;
  return {{"runs", runs},
          {"answered", answered},
          {"decisive", decisive},
          {"decisive_rate", rate()},
          {"answerable_runs", answerable},
          {"decisive_on_answerable", decisive_answerable},
          {"mean_sim_time_s", sim_s / n},
          {"mean_path_m", path_m / n},
          {"mean_goal_changes", goals / n},
          {"mean_wall_s", wall_s / n}};
}

namespace {

using RunKey = std::pair<std::string, int>;  // (question, index)

std::map<RunKey, const Record*> by_method(const std::vector<Record>& records, const std::string& method) {
  std::map<RunKey, const Record*> out;
  for (const auto& r : records)
    if (r.method == method) out[{r.question, r.index}] = &r;
  return out;
}

}  // namespace

bool failed(const Record& r) {
  return r.status.rfind("error", 0) == 0;
}

Tallies tally(const std::vector<Record>& records) {
  const auto oracle = by_method(records, "oracle");
  Tallies t;
  for (const auto& r : records) {
    if (failed(r)) continue;  // the scenario could not be run (e.g. a start the truth refuses)
    const auto it = oracle.find({r.question, r.index});
    const bool od = it == oracle.end() ? true : it->second->decisive;
    t[r.question][r.method].add(r, od);
    t["all"][r.method].add(r, od);
  }
  return t;
}

std::string table(const std::vector<Record>& records, const std::vector<std::string>& methods) {
  const auto t = tally(records);
  std::string out;
  char line[512];
  std::snprintf(line, sizeof line, "%-5s %-11s %5s %6s %9s %8s %12s %9s %8s %7s %7s %7s\n", "q", "method", "runs",
                "answ", "decisive", "rate", "dec/answ'ble", "vs oracle", "sim s", "path m", "goals", "wall s");
  out += line;
  for (const auto& [q, by] : t) {
    const auto o = by.find("oracle");
    for (const auto& m : methods) {
      const auto it = by.find(m);
      if (it == by.end()) continue;
      const Tally& x = it->second;
      const double n = x.runs ? x.runs : 1;
      const double vs = o != by.end() && o->second.decisive_answerable
                            ? static_cast<double>(x.decisive_answerable) / o->second.decisive_answerable
                            : 0;
      std::snprintf(line, sizeof line, "%-5s %-11s %5d %6d %9d %7.0f%% %6d / %-4d %8.2f %8.1f %7.1f %7.2f %7.1f\n",
                    q.c_str(), m.c_str(), x.runs, x.answered, x.decisive, 100 * x.rate(), x.decisive_answerable,
                    x.answerable, vs, x.sim_s / n, x.path_m / n, x.goals / n, x.wall_s / n);
      out += line;
    }
  }
  return out;
}

json summary(const std::vector<Record>& records) {
  json all = json::object(), per_q = json::object();
  for (const auto& [q, by] : tally(records)) {
    json j;
    for (const auto& [m, x] : by) j[m] = x.to_json();
    (q == "all" ? all : per_q[q]) = j;
  }
  return {{"methods", all}, {"questions", per_q}};
}

json targets(const std::vector<Record>& records) {
  const auto qa = by_method(records, "qaview"), prior = by_method(records, "prior_only"),
             oracle = by_method(records, "oracle");
  int answerable = 0, qa_dec = 0, or_dec = 0;       // runs the oracle answers decisively
  int differ = 0, differ_qa = 0, differ_prior = 0;  // runs where the truth differs near the target
  int timed = 0;                                    // runs both qaview and the oracle answered
  double qa_time = 0, or_time = 0;
  int errors = 0;
  for (const auto& r : records) errors += failed(r);
  for (const auto& [key, q] : qa) {
    if (failed(*q)) continue;
    const auto o = oracle.find(key);
    if (o != oracle.end() && o->second->decisive) {
      ++answerable;
      ++or_dec;
      qa_dec += q->decisive;
    }
    if (o != oracle.end() && q->status == "answered" && o->second->status == "answered") {
      ++timed;
      qa_time += q->sim_s;
      or_time += o->second->sim_s;
    }
    const auto p = prior.find(key);
    if (!q->differs.empty() && p != prior.end() && (o == oracle.end() || o->second->decisive)) {
      ++differ;
      differ_qa += q->decisive;
      differ_prior += p->second->decisive;
    }
  }
  json t;
  t["method_runs_failed"] = errors;
  t["answerable_runs"] = answerable;
  t["qaview_decisive_on_answerable"] = qa_dec;
  t["oracle_decisive_on_answerable"] = or_dec;
  t["qaview_vs_oracle"] = or_dec ? static_cast<double>(qa_dec) / or_dec : 0.0;
  t["qaview_vs_oracle_target"] = 0.95;
  t["differs_runs"] = differ;
  t["differs_qaview_decisive"] = differ_qa;
  t["differs_prior_only_decisive"] = differ_prior;
  t["runs_timed"] = timed;
  t["qaview_mean_sim_time_s"] = timed ? qa_time / timed : 0.0;
  t["oracle_mean_sim_time_s"] = timed ? or_time / timed : 0.0;
  t["sim_time_vs_oracle"] = or_time > 0 ? qa_time / or_time : 0.0;
  t["sim_time_vs_oracle_target"] = 1.25;
  return t;
}

std::string targets_text(const json& t) {
  char line[1024];
  std::snprintf(line, sizeof line,
                "target 1: qaview decisive on %d of the %d runs the oracle answers decisively = %.1f %% of the "
                "oracle (target >= 95 %%)\n"
                "target 2: where the truth differs from the prior near the target (answerable, %d runs): qaview "
                "decisive %d, prior-only %d (difference %+d)\n"
                "target 3: mean simulated time, runs both answered (%d): qaview %.1f s, oracle %.1f s = %.2f x "
                "(target <= 1.25 x)\n",
                t.at("qaview_decisive_on_answerable").get<int>(), t.at("answerable_runs").get<int>(),
                100 * t.at("qaview_vs_oracle").get<double>(), t.at("differs_runs").get<int>(),
                t.at("differs_qaview_decisive").get<int>(), t.at("differs_prior_only_decisive").get<int>(),
                t.at("differs_qaview_decisive").get<int>() - t.at("differs_prior_only_decisive").get<int>(),
                t.at("runs_timed").get<int>(), t.at("qaview_mean_sim_time_s").get<double>(),
                t.at("oracle_mean_sim_time_s").get<double>(), t.at("sim_time_vs_oracle").get<double>());
  return line;
}

}  // namespace qaview::experiment::bench
