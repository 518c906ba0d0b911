#pragma once
/// @file
/// One trial of Experiment I: a question asked in one ground-truth world from one start, answered
/// by several methods on the same world, each image judged from the truth (judge.hpp).
///
/// Methods (benchmarks/answering/README.md):
/// - `qaview`: the closed loop (session::Session with the default options: v* refined while driving);
/// - `qaview_sure`: the closed loop looking until sure with the simulated detector and its noise
///   model (TrialOptions::session.detector, seeded by Trial::seed): yes, no or cannot tell;
/// - `qaview_sure_exact`: the same with the noise-free detector;
/// - `prior_only`: v* on the prior M3D, driven to with only navigation failures fed back (the
///   depth sensor delivers nothing, so M3D never changes), the image taken on arrival;
/// - `nearest`: the viewpoint nearest the location's centre that faces it, the next one when
///   navigation fails (nearest.hpp), no scoring;
/// - `oracle`: full knowledge, no loop: every viewpoint outside `accessible: false` locations
///   scored on the TRUE world for what the judge rewards (the true targets' voxels when the
///   answer is "yes", the target's prior over the true occupied voxels when it is "no"), driven
///   to best first (the next one when navigation fails), image on arrival.
///
/// The single-view methods (qaview, prior_only, nearest, oracle) get a verdict too: the noisy
/// detector, run once on their image, finding the target is "yes", else "no" (no image: cannot
/// tell). Every method's verdict is judged against the truth (VerdictOutcome).

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "qaview/base/query.hpp"
#include "qaview/core/validation.hpp"
#include "qaview/execution/executor.hpp"
#include "qaview/experiment/judge.hpp"
#include "qaview/experiment/nearest.hpp"
#include "qaview/render/image.hpp"
#include "qaview/session/session.hpp"
#include "qaview/sim/true_world.hpp"

namespace qaview::experiment {

/// A way of choosing the viewpoint whose image answers the question.
enum class Method { Qaview, QaviewSure, QaviewSureExact, PriorOnly, Nearest, Oracle };
/// `qaview`, `qaview_sure`, `qaview_sure_exact`, `prior_only`, `nearest`, `oracle`.
std::string to_string(Method method);
/// Every method, in report order.
std::vector<Method> all_methods();

/// One question in one world. The truth files lie beside `world` (qaview-make-building's names).
struct Trial {
  std::filesystem::path world;       ///< world.yaml (with truth.bt, truth.labels, truth.json beside it)
  std::filesystem::path topomap;     ///< viewpoints (empty: built from the world, which is slow)
  base::Query query;                 ///< the question asked
  world::Descriptor judged;          ///< the descriptor the judge weighs (location, target) on the prior and truth
  bool truth_yes = false;            ///< the true answer
  std::vector<std::string> targets;  ///< label instances of the true targets ("yes" only)
  std::optional<execution::Pose2D> start;  ///< the robot's start; default: session::default_starts()
  std::uint64_t seed = 0;                  ///< seed of the detector's noise (LabelDetectorOptions::seed)
};

/// Options of a trial. Defaults: the paper's scoring and robot, the documented judge.
struct TrialOptions {
  session::SessionOptions session;  ///< the scene, the closed loop and the simulation (all methods)
  JudgeOptions judge;
  /// A decisive "no" shows at least this fraction of the reachable field mass, in (0, 1].
  double union_fraction = 0.9;
  NearestOptions nearest;  ///< the `nearest` baseline
  bool figure = false;     ///< also draw execution::run_figure() of every run (MethodOutcome::figure)
  /// std::nullopt when valid, else the field at fault (`session.executor.hysteresis`, `judge.max_distance_m`).
  Validation validate() const;
};

/// A method's verdict judged against the truth, and whether its images decide the question:
/// truth "yes" — its answer image (the decisive one of look-until-sure) shows >= the judge's
/// min_target_pixels of a true target with that target's box inside the frame; truth "no" — all
/// its images together show >= TrialOptions::union_fraction of the prior field's mass that the
/// accessible viewpoints can see in the true world (TrialWorld::reachable_columns).
struct VerdictOutcome {
  execution::Verdict verdict = execution::Verdict::CannotTell;
  bool correct = false;           ///< yes on a "yes" truth, no on a "no" truth
  bool decisive = false;          ///< see above
  std::size_t images = 0;         ///< images taken (evidence; 1 for a single-view answer)
  std::size_t target_pixels = 0;  ///< of the answer image (truth "yes")
  bool target_inside = false;     ///< the target's box inside the answer image's frame (truth "yes")
  double union_shown = 0;  ///< fraction of the reachable field mass all images show together (truth "no"), [0, 1]
  std::string cause;       ///< why it could not tell (the status and its reason), else empty
};

/// What one method did on one trial.
struct MethodOutcome {
  Method method = Method::Qaview;
  execution::ExecutorResult result;     ///< the run (status, path, sim time, goal changes, timing)
  std::optional<sim::RgbFrame> frame;   ///< the returned image with its labels (answered runs)
  Verdict verdict;                      ///< the judge's verdict on the answer image (not decisive without one)
  VerdictOutcome answer;                ///< the method's yes / no / cannot tell, judged
  double wall_s = 0;                    ///< wall seconds of the method (see run_method() for the loading)
  std::optional<render::Image> figure;  ///< the run's Fig. 4 picture (TrialOptions::figure, a scored run)
};

/// What every method of one trial uses, loaded once: the prior scene, the true world (the
/// oracle's M3D and the simulated robot's world), the true targets and the judge's fields.
struct TrialWorld {
  base::Scene prior;                            ///< W, the prior M3D and the viewpoints
  std::shared_ptr<const sim::TrueWorld> truth;  ///< truth.bt with its labels
  std::vector<sim::InstanceId> targets;         ///< Trial::targets as label instances
  world::InformationField prior_field;          ///< the judged descriptor on the prior (where the target would be)
  world::InformationField true_field;           ///< the same on the truth
  /// The columns (judge.hpp's column_of) of the location the accessible viewpoints' rays see in
  /// the true world (within the camera's range), sorted: what any method could show.
  std::vector<std::uint32_t> reachable_columns;
  double reachable_mass = 0;  ///< the prior field's mass fraction on them
  /// The most prior field mass (fraction) the columns one accessible viewpoint sees hold: below
  /// reachable_mass when no single view covers all that can be seen.
  double best_view_mass = 0;
  double load_s = 0;  ///< wall seconds of load_trial_world()
};

/// Loads what the trial's methods share. Throws the loaders' typed errors, InvalidArgument for a
/// trial without a world or an unknown target instance (`targets`).
TrialWorld load_trial_world(const Trial& trial, const TrialOptions& options = {});

/// Runs `method` on `trial` in `world` (load_trial_world() of the same trial and options): a
/// fresh simulated robot, the question answered, the image judged. Throws InvalidArgument for
/// invalid options or a start where the robot does not fit (`start`); Cancelled never (a set
/// cancel flag is a status). MethodOutcome::wall_s excludes the shared loading.
MethodOutcome run_method(const Trial& trial, const TrialWorld& world, Method method, const TrialOptions& options = {},
                         const std::atomic<bool>* cancel = nullptr);

/// Method::Qaview's outcome taken from a look-until-sure run of the same trial (Method::QaviewSure
/// or QaviewSureExact): its ExecutorResult::single_view, judged as run_method() judges the
/// single-view loop. Up to its first image a run with a detector is the run without one, so this
/// is that run without driving it again (MethodOutcome::wall_s: the wall time to the first image
/// plus the judging). Throws InvalidArgument (`sure`) when `sure` took no image.
MethodOutcome single_view_outcome(const Trial& trial, const TrialWorld& world, const MethodOutcome& sure,
                                  const TrialOptions& options = {});

/// The same, loading the trial's world first (MethodOutcome::wall_s includes it).
MethodOutcome run_method(const Trial& trial, Method method, const TrialOptions& options = {},
                         const std::atomic<bool>* cancel = nullptr);

}  // namespace qaview::experiment
