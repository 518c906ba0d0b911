// A CI-sized Experiment I: the stapler question (Q5) in two worlds whose printer room the prior
// describes rightly (door open, no visitor in it), one with the stapler and one without, the
// robot starting in the corridor in front of the printer room's door so that the runs are short.
// Every method answers the first, qaview and nearest the second; the scenario's truth holds,
// the oracle's and qaview's images are decisive, prior-only integrates no depth frame, and every
// verdict agrees with its measurements. (The full experiment: benchmarks/answering/bench_answering.)
#include <catch2/catch.hpp>

#include <unistd.h>
#include <algorithm>
#include <filesystem>
#include <map>
#include <numbers>

#include "building_generator.hpp"
#include "qaview/core/error.hpp"
#include "qaview/experiment/trial.hpp"
#include "qaview/sim/true_world.hpp"
#include "qaview/world/knowledge_base.hpp"
#include "scenarios.hpp"

using namespace qaview;
namespace fs = std::filesystem;

namespace {

/// The first seed from which two consecutive worlds have the printer room's door open and no
/// visitor standing in it.
std::uint64_t seed_with_open_printer_room() {
  const fs::path data = QAVIEW_EXAMPLE_DATA_DIR;
  const auto tables = world::read_knowledge_base_csv(data / "people.csv", data / "locations.csv", data / "targets.csv");
  auto open = [&](std::uint64_t seed) {
    examples::BuildingOptions o;
    o.seed = seed;
    const auto b = examples::generate_building(tables, o);
    const bool closed = std::find(b.truth.closed_doors.begin(), b.truth.closed_doors.end(), "door_printer_room") !=
                        b.truth.closed_doors.end();
    const bool visitor = std::any_of(b.truth.people_present.begin(), b.truth.people_present.end(),
                                     [](const auto& p) { return p.doorway == "door_printer_room"; });
    return !closed && !visitor;
  };
  for (std::uint64_t s = 1;; ++s)
    if (open(s) && open(s + 1)) return s;
}

void check_verdict(const experiment::MethodOutcome& out, const experiment::JudgeOptions& judge) {
  INFO(experiment::to_string(out.method) << ": " << out.result.message);
  REQUIRE(out.result.answered());
  REQUIRE(out.frame);
  const auto& v = out.verdict;
  if (v.truth_yes)
    CHECK(v.decisive == (v.target_pixels >= judge.min_target_pixels));
  else
    CHECK(v.decisive == (v.prior_mass_shown >= judge.min_prior_mass_fraction));
  CHECK(v.prior_mass_shown >= 0);
  CHECK(v.prior_mass_shown <= 1);
  CHECK(v.true_mass_shown >= 0);
  CHECK(v.true_mass_shown <= 1);
}

}  // namespace

TEST_CASE("small experiment: the stapler question with and without the stapler", "[experiment]") {
  const fs::path dir = fs::temp_directory_path() / ("qaview-test-small-experiment-" + std::to_string(getpid()));
  experiment::bench::ScenarioMaker maker(dir, seed_with_open_printer_room());
  const experiment::TrialOptions options;
  for (int i = 0; i < 2; ++i) {
    auto s = maker.make("Q5", i);
    INFO("run " << i << " seed " << s.seed);
    const bool yes = i == 0;
    CHECK(s.trial.truth_yes == yes);
    CHECK(s.start == "reception");
    // The corridor, 0.9 m in front of the printer room's door (x 30.85 .. 31.75 at y = 4.4), facing it.
    s.trial.start = execution::Pose2D{31.3, 5.3, -std::numbers::pi / 2};
    const auto truth = sim::TrueWorld::load(s.trial.world.parent_path() / "truth.bt");
    if (yes) {
      REQUIRE(s.trial.targets == std::vector<std::string>{"stapler_printer_room"});
      CHECK(truth.labels().find_instance("stapler_printer_room"));
    } else {
      CHECK(s.trial.targets.empty());
    }
    // Every method but the noisy look-until-sure (the noise-free one runs the same loop) on the
    // "yes" world; qaview, look-until-sure noise-free and nearest on the "no" one (the test's
    // time, also under the sanitizers).
    using experiment::Method;
    const auto methods = yes ? std::vector<Method>{Method::Qaview, Method::QaviewSureExact, Method::PriorOnly,
                                                   Method::Nearest, Method::Oracle}
                             : std::vector<Method>{Method::Qaview, Method::QaviewSureExact, Method::Nearest};
    std::map<Method, experiment::MethodOutcome> outcomes;
    for (const auto method : methods) {
      INFO(experiment::to_string(method));
      const auto& out = outcomes[method] = experiment::run_method(s.trial, method, options);
      check_verdict(out, options.judge);
      if (method == Method::Qaview || method == Method::Oracle) {
        CHECK(out.verdict.decisive);
      } else if (method == Method::QaviewSure || method == Method::QaviewSureExact) {
        // Looks until sure: the noise-free detector's verdict is the truth, with a decisive image
        // (the stapler in view and inside the frame, or the printer room's field shown).
        CHECK(out.result.timing.frames > 0);
        CHECK(out.answer.images >= 1);
        CHECK(out.answer.images == out.result.verdict.evidence.size());
        if (method == Method::QaviewSureExact) {
          CHECK(out.answer.correct);
          CHECK(out.answer.decisive);
          CHECK(out.answer.verdict == (yes ? execution::Verdict::Yes : execution::Verdict::No));
        }
      } else {
        // Prior-only and nearest integrate no depth frame, so their M3D never changes.
        CHECK(out.result.discovered.empty());
        CHECK(out.result.timing.frames == 0);
      }
      if (method == experiment::Method::Qaview) CHECK(out.result.timing.frames > 0);
    }
    // The paper's loop is look-until-sure's run up to its first image: the outcome taken from
    // its single_view is the one driven on its own.
    const auto world = experiment::load_trial_world(s.trial, options);
    const auto& sure = outcomes.at(Method::QaviewSureExact);
    REQUIRE(sure.result.single_view);
    const auto derived = experiment::single_view_outcome(s.trial, world, sure, options);
    const auto& alone = outcomes.at(Method::Qaview);
    CHECK(derived.result.status == alone.result.status);
    CHECK(derived.result.sim_time_s == alone.result.sim_time_s);
    CHECK(derived.result.distance_m == alone.result.distance_m);
    CHECK(derived.result.path.size() == alone.result.path.size());
    CHECK(derived.result.steps.size() == alone.result.steps.size());
    CHECK(derived.result.goal_changes == alone.result.goal_changes);
    CHECK(derived.result.timing.frames == alone.result.timing.frames);
    CHECK(derived.result.discovered.size() == alone.result.discovered.size());
    REQUIRE(derived.result.final_viewpoint);
    CHECK(derived.result.final_viewpoint->viewpoint_id == alone.result.final_viewpoint->viewpoint_id);
    CHECK(derived.result.image->stamp == alone.result.image->stamp);
    CHECK(derived.result.verdict.verdict == execution::Verdict::NotChecked);
    CHECK(derived.verdict.decisive == alone.verdict.decisive);
    CHECK(derived.verdict.target_pixels == alone.verdict.target_pixels);
    CHECK(derived.answer.verdict == alone.answer.verdict);
    CHECK(derived.answer.decisive == alone.answer.decisive);
    CHECK_THROWS_AS(experiment::single_view_outcome(s.trial, world, alone, options), InvalidArgument);
  }
  fs::remove_all(dir);
}
