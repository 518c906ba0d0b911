#include "report.hpp"

#include <cstdio>
#include <set>
#include <utility>

#include "scenarios.hpp"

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
          {"frames", r.frames},
          {"verdict", execution::to_string(r.answer.verdict)},
          {"verdict_correct", r.answer.correct},
          {"verdict_decisive", r.answer.decisive},
          {"images", r.answer.images},
          {"answer_target_pixels", r.answer.target_pixels},
          {"answer_target_inside", r.answer.target_inside},
          {"union_shown", r.answer.union_shown},
          {"cannot_tell_cause", r.answer.cause},
          {"reachable_mass", r.reachable_mass},
          {"best_view_mass", r.best_view_mass}};
}

void Tally::Verdicts::add(const Record& r) {
  ++runs;
  correct += r.answer.correct;
  false_no += r.truth_yes && r.answer.verdict == execution::Verdict::No;
  false_yes += !r.truth_yes && r.answer.verdict == execution::Verdict::Yes;
  const bool undecided =
      r.answer.verdict == execution::Verdict::CannotTell || r.answer.verdict == execution::Verdict::NotChecked;
  cannot_tell += undecided;
  if (undecided) ++causes[r.status];
  decisive += r.answer.decisive;
  images += static_cast<double>(r.answer.images);
  sim_s += r.sim_s;
}

json Tally::Verdicts::to_json() const {
  const double n = runs ? runs : 1;
  return {{"runs", runs},
          {"verdict_accuracy", correct / n},
          {"false_no_rate", false_no / n},
          {"false_yes_rate", false_yes / n},
          {"cannot_tell_rate", cannot_tell / n},
          {"cannot_tell_causes", causes},
          {"decisive_rate", decisive / n},
          {"mean_images", images / n},
          {"mean_sim_time_s", sim_s / n}};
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
  on_all.add(r);
  if (oracle_decisive) on_answerable.add(r);
}

json Tally::to_json() const {
  const double n = runs ? runs : 1;
  json j = on_answerable.to_json();
  j.erase("runs");
  j.update({{"runs", runs},
            {"answered", answered},
            {"decisive", decisive},
            {"paper_decisive_rate", rate()},
            {"answerable_runs", answerable},
            {"decisive_on_answerable", decisive_answerable},
            {"mean_path_m", path_m / n},
            {"mean_goal_changes", goals / n},
            {"mean_wall_s", wall_s / n},
            {"all_runs", on_all.to_json()}});
  return j;  // mean_sim_time_s: over the answerable runs (all_runs: over every run)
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

std::string verdict_table(const std::vector<Record>& records, const std::vector<std::string>& methods) {
  const auto t = tally(records);
  std::string out;
  char line[512];
  std::snprintf(line, sizeof line, "%-5s %-17s %5s %9s %8s %9s %11s %9s %7s %7s\n", "q", "method", "answ'ble",
                "accuracy", "false no", "false yes", "cannot tell", "decisive", "images", "sim s");
  out += line;
  for (const auto& [q, by] : t)
    for (const auto& m : methods) {
      const auto it = by.find(m);
      if (it == by.end()) continue;
      const auto& v = it->second.on_answerable;
      const double n = v.runs ? v.runs : 1;
      std::snprintf(line, sizeof line, "%-5s %-17s %8d %8.0f%% %7.0f%% %8.0f%% %10.0f%% %8.0f%% %7.2f %7.1f\n",
                    q.c_str(), m.c_str(), v.runs, 100 * v.correct / n, 100 * v.false_no / n, 100 * v.false_yes / n,
                    100 * v.cannot_tell / n, 100 * v.decisive / n, v.images / n, v.sim_s / n);
      out += line;
    }
  return out;
}

json coverage(const std::vector<Record>& records) {
  std::map<std::string, std::pair<double, double>> sum;  // question -> (reachable, best view)
  std::map<std::string, std::set<int>> runs;
  for (const auto& r : records) {
    if (failed(r) || !runs[r.question].insert(r.index).second) continue;
    sum[r.question].first += r.reachable_mass;
    sum[r.question].second += r.reachable_mass > 0 ? r.best_view_mass / r.reachable_mass : 0.0;
  }
  json out = json::object();
  for (const auto& [q, s] : sum) {
    const double n = static_cast<double>(runs[q].size());
    out[q] = {
        {"runs", runs[q].size()}, {"mean_reachable_mass", s.first / n}, {"mean_best_single_view_share", s.second / n}};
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

namespace {

/// Issue #24's targets: look-until-sure's verdicts on the answerable runs, the noise-free
/// detector's, the decisive rate against the single-view oracle's (the multi-view questions and
/// the paper's five apart), and the simulated time against today's loop on the same runs.
json verdict_targets(const std::vector<Record>& records) {
  const auto oracle = by_method(records, "oracle"), qa = by_method(records, "qaview");
  const auto answerable = [&](const RunKey& k) {
    const auto o = oracle.find(k);
    return o == oracle.end() || (!failed(*o->second) && o->second->decisive);
  };
  json t;
  for (const char* m : {"qaview_sure", "qaview_sure_exact"}) {
    Tally::Verdicts v;
    int cannot_tell_answerable = 0, cannot_tell_without_cause = 0;
    int multi = 0, multi_dec = 0, multi_oracle = 0, paper = 0, paper_dec = 0, paper_oracle = 0;
    double sure_time = 0, loop_time = 0;
    int timed = 0;
    for (const auto& [k, r] : by_method(records, m)) {
      if (failed(*r)) continue;
      const bool undecided = r->answer.verdict == execution::Verdict::CannotTell;
      if (undecided && r->answer.cause.empty()) ++cannot_tell_without_cause;
      const auto q = qa.find(k);
      if (q != qa.end() && !failed(*q->second)) {
        ++timed;
        sure_time += r->sim_s;
        loop_time += q->second->sim_s;
      }
      if (!answerable(k)) continue;
      v.add(*r);
      cannot_tell_answerable += undecided;
      const auto o = oracle.find(k);
      const bool od = o != oracle.end() && o->second->answer.decisive;
      if (multi_view(k.first)) {
        ++multi;
        multi_dec += r->answer.decisive;
        multi_oracle += od;
      } else {
        ++paper;
        paper_dec += r->answer.decisive;
        paper_oracle += od;
      }
    }
    json j = v.to_json();
    j["cannot_tell_on_answerable"] = cannot_tell_answerable;
    j["cannot_tell_without_cause"] = cannot_tell_without_cause;
    j["multi_view_runs"] = multi;
    j["multi_view_decisive_rate"] = multi ? static_cast<double>(multi_dec) / multi : 0.0;
    j["multi_view_oracle_decisive_rate"] = multi ? static_cast<double>(multi_oracle) / multi : 0.0;
    j["paper_runs"] = paper;
    j["paper_decisive_rate"] = paper ? static_cast<double>(paper_dec) / paper : 0.0;
    j["paper_oracle_decisive_rate"] = paper ? static_cast<double>(paper_oracle) / paper : 0.0;
    j["runs_timed"] = timed;
    j["sim_time_vs_qaview"] = loop_time > 0 ? sure_time / loop_time : 0.0;
    t[m] = j;
  }
  t["targets"] = {{"qaview_sure_accuracy", 0.97},
                  {"qaview_sure_false_no", 0.02},
                  {"qaview_sure_false_yes", 0.02},
                  {"qaview_sure_exact_accuracy", 1.0},
                  {"multi_view_decisive_over_oracle", 0.10},
                  {"sim_time_vs_qaview", 1.5}};
  return t;
}

}  // namespace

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
  t["verdicts"] = verdict_targets(records);
  return t;
}

std::string targets_text(const json& t) {
  std::string out = paper_targets_text(t);
  const json& v = t.at("verdicts");
  char line[2048];
  const json& s = v.at("qaview_sure");
  const json& e = v.at("qaview_sure_exact");
  const auto pct = [](const json& j, const char* k) { return 100 * j.at(k).get<double>(); };
  std::snprintf(line, sizeof line,
                "verdict target 1: qaview_sure on %d answerable runs: accuracy %.1f %% (>= 97 %%), false no %.1f %% "
                "(<= 2 %%), false yes %.1f %% (<= 2 %%), cannot tell %.1f %%\n"
                "verdict target 2: qaview_sure_exact on %d answerable runs: accuracy %.1f %% (= 100 %%), cannot tell "
                "on answerable runs %d, without a cause %d (both 0)\n"
                "verdict target 3: decisive, multi-view questions (%d runs): qaview_sure %.1f %%, oracle %.1f %% "
                "(>= oracle + 10 points); the paper's five (%d runs): qaview_sure %.1f %%, oracle %.1f %% (>= "
                "oracle)\n"
                "verdict target 4: mean simulated time against today's loop on the same runs: qaview_sure %.2f x, "
                "qaview_sure_exact %.2f x (<= 1.5 x)\n",
                s.at("runs").get<int>(), pct(s, "verdict_accuracy"), pct(s, "false_no_rate"), pct(s, "false_yes_rate"),
                pct(s, "cannot_tell_rate"), e.at("runs").get<int>(), pct(e, "verdict_accuracy"),
                e.at("cannot_tell_on_answerable").get<int>(), e.at("cannot_tell_without_cause").get<int>(),
                s.at("multi_view_runs").get<int>(), pct(s, "multi_view_decisive_rate"),
                pct(s, "multi_view_oracle_decisive_rate"), s.at("paper_runs").get<int>(), pct(s, "paper_decisive_rate"),
                pct(s, "paper_oracle_decisive_rate"), s.at("sim_time_vs_qaview").get<double>(),
                e.at("sim_time_vs_qaview").get<double>());
  return out + line;
}

std::string paper_targets_text(const json& t) {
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
