#pragma once
/// @file
/// Answering a past-tense question from the image memory (the paper's Sec. V-C, Fig. 6): the
/// question's descriptors are scored on the latest M3D over the *visited* viewpoints only (those
/// the memory holds an image of, as of a time), and the stored image of the best one is the
/// answer — at once, without driving. For comparison, the viewpoint the robot would drive to
/// now (v* over every viewpoint) is computed too.
///
/// With a detector (RecallOptions::detector) the stored images are looked at as the closed loop
/// looks at the ones it takes (docs/design/verdict.md): the answer is a verdict — yes when a
/// stored image of the location shows the target (and the answer says when it was taken), no
/// when the stored images rule out enough of the location's field mass, else cannot tell.
///
/// ```cpp
/// memory::RecallOptions o;
/// o.detector = &detector;  // e.g. a sim::SimulationDetector in simulation
/// const auto r = memory::recall(scene, memory, base::Query::ask("Was there food in the kitchen?"), o);
/// std::cout << memory::answer_line(r) << "\n";  // "Yes: food seen in kitchen (image taken 2026-...)"
/// ```

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "qaview/base/combination.hpp"
#include "qaview/base/query.hpp"
#include "qaview/base/scene.hpp"
#include "qaview/core/progress.hpp"
#include "qaview/core/validation.hpp"
#include "qaview/execution/detector.hpp"
#include "qaview/execution/presence.hpp"
#include "qaview/execution/robot.hpp"
#include "qaview/execution/verdict.hpp"
#include "qaview/language/question_parser.hpp"
#include "qaview/memory/image_memory.hpp"
#include "qaview/visibility/viewpoint_scorer.hpp"

namespace qaview::memory {

/// Options of recall().
struct RecallOptions {
  visibility::ScorerOptions scorer;                        ///< ray casting and scoring
  language::ParserOptions parser;                          ///< parsing a query that arrives unparsed
  base::Combination combination = base::Combination::Max;  ///< Eq. 3 (the paper)
  std::optional<double> at;                                ///< answer as of this time (UNIX seconds); nullopt: now
  /// Also score every viewpoint for `would_go` (costs a full scoring). A recall whose visited
  /// viewpoints see nothing scores them anyway, to name those that would (`would_see`).
  bool would_go = true;
  int would_see = 5;  ///< how many unvisited viewpoints that see the location to name, best first, >= 0
  /// Checks the stored images with this detector (not owned: it must outlive the call, and no
  /// other thread may use it meanwhile) and answers with a verdict (RecallResult::verdict) when
  /// it can see a descriptor's target. Null (the default): the stored image is the answer, as in
  /// the paper, and the verdict is `not_checked`.
  execution::Detector* detector = nullptr;
  /// The presence model of that verdict, as the closed loop's (defaults: prior 0.5, recall 0.9,
  /// "no" at P(present) <= 0.05, detections below confidence 0.5 ignored, the detection range
  /// 6 m, 15 m for a person; the field's observable cells those the `observable_views` best
  /// permitted viewpoints show, an image's cells a dense cast of `look_rays_h` × `look_rays_v`
  /// rays from where it was taken). A stored image is checked only when it would rule out at
  /// least `min_gain` of the field; at most `max_looks` (12) images are checked. The travel,
  /// candidate, re-framing and re-planning members do not apply to a recall.
  execution::PresenceOptions presence;
  Validation validate() const;
};

/// How a recall ended.
enum class RecallStatus {
  Answered,      ///< the stored image of the best visited viewpoint
  MemoryEmpty,   ///< no image recorded (as of `at`)
  NotVisible,    ///< no visited viewpoint sees the location (would_see names those that would)
  NotAQuestion,  ///< the parser found no question one viewpoint can answer
};

/// `answered`, `memory_empty`, `not_visible`, `not_a_question`.
std::string to_string(RecallStatus status);

/// Wall seconds of a recall.
struct RecallTiming {
  double parse_s = 0;     ///< descriptors
  double memory_s = 0;    ///< reading the latest records
  double score_s = 0;     ///< fields and scoring the visited viewpoints
  double would_go_s = 0;  ///< scoring every viewpoint (on another thread while the memory is read)
  double image_s = 0;     ///< reading the stored image
  double verdict_s = 0;   ///< reading the checked images and running the detector on them
  double total_s = 0;
};

/// The outcome of a recall.
struct RecallResult {
  RecallStatus status = RecallStatus::MemoryEmpty;
  std::string message;  ///< why, for people
  std::string question;
  /// False when the question was not in the past tense: answered from memory anyway, and said so.
  bool retrospective = true;
  std::optional<language::ParseResult> parse;
  std::vector<language::ScoredDescriptor> descriptors;  ///< P(z | q)
  std::vector<Observation> visited;                     ///< the latest record of each visited viewpoint
  visibility::ScoreResult scores;                       ///< the visited viewpoints' scores, best first
  std::optional<Observation> observation;               ///< the record of the best (Answered)
  std::optional<visibility::ViewpointScore> best;       ///< its score
  std::optional<render::Image> image;                   ///< its stored image (Answered)
  /// Visited viewpoints scored above `best` whose stored image could not be read (missing, or
  /// refused by ImageMemory::load_image): recall answered from the next one.
  std::vector<int> unreadable;
  std::optional<visibility::ViewpointScore> would_go;  ///< v* over every viewpoint now
  std::vector<visibility::ViewpointScore> would_see;   ///< unvisited viewpoints that see it, best first
  std::optional<double> at;                            ///< the time asked about
  /// The verdict (RecallOptions::detector): yes, no or cannot tell with P(present), the reason,
  /// and the stored images checked as `evidence`, best score first — each with its record's
  /// viewpoint and robot pose, `time_s` the UNIX time the image was taken (Observation::time),
  /// the target's detections in the location and the share of the field it saw. For a yes the
  /// decisive image is the first that shows the target, and it is the answer (`observation`,
  /// `best`, `image`); for a no the one that saw the most mass. A memory that is empty or holds
  /// no image of the location is "cannot tell" with the recall's message; without a detector, or
  /// with one that cannot see the target, `not_checked` and the reason.
  execution::VerdictReport verdict;
  RecallTiming timing;
  bool answered() const noexcept { return status == RecallStatus::Answered; }
};

/// Answers `query` from `memory` on `scene` (its M3D should be the robot's latest: load the
/// scene with the memory's m3d_path() as octomap when it exists). Throws InvalidArgument for
/// invalid options or an `at` in the future, the memory's IoError (or FormatError) when no
/// visited viewpoint that sees the location has a readable image (a missing one gives way to the
/// next best: `unreadable`), Cancelled; every other outcome is a status.
RecallResult recall(const base::Scene& scene, const ImageMemory& memory, const base::Query& query,
                    const RecallOptions& options = {}, const Progress& progress = {});

/// Answers many recalls on one scene: the scorer over every viewpoint of the map is built once,
/// with its visibility index (P(x | v) does not depend on the question: cast once, about a second
/// on the example building), so a recall costs the fields, a sparse sum per viewpoint, the
/// memory's query and the image — and would-go comes free; the fields are kept, so a question
/// asked again costs only the sums. For a robot stack or a server that
/// answers past-tense questions as they come. Holds a reference to the scene (which must outlive
/// it); recall() is const and may run concurrently (one ImageMemory per thread).
class Recaller {
public:
  /// Throws InvalidArgument for invalid scorer options; Cancelled while building the index.
  explicit Recaller(const base::Scene& scene, const visibility::ScorerOptions& scorer = {}, bool index = true,
                    const Progress& progress = {});
  ~Recaller();
  Recaller(Recaller&&) noexcept;

  /// As memory::recall() (the same result: the visited viewpoints are picked from the scores of
  /// every viewpoint), with the scorer options given at construction (options.scorer is
  /// not used).
  RecallResult recall(const ImageMemory& memory, const base::Query& query, const RecallOptions& options = {},
                      const Progress& progress = {}) const;

private:
  const base::Scene& scene_;
  std::unique_ptr<visibility::ViewpointScorer> scorer_;
  /// The information fields computed so far: the scene's M3D does not change under a Recaller,
  /// so a question asked again costs only the sums.
  struct FieldCache;
  std::unique_ptr<FieldCache> fields_;
};

/// The result as JSON: `status`, `message`, `question`, `retrospective`, `descriptor` (the most
/// probable: location, target, probability), `descriptors`, `viewpoint` ({viewpoint_id, place_id,
/// x, y, theta, score} of the best visited viewpoint, or null), `time` (ISO 8601 of its image, or
/// null), `image` (`image_path`, or null), `record` (the stored record), `would_go` (a viewpoint
/// or null), `would_see`, `visited` (how many), `at` (ISO 8601 or null), `timing`, and the
/// verdict's members as in the trace JSON (`answer`, `verdict`, `p_present`, `prior_present`,
/// `reason`, `target`, `mass_seen`, `evidence` with each image's `time` in ISO 8601 and
/// `time_s` in UNIX seconds, `dropped_detections`). Members sorted by name. Documented in
/// docs/formats/recall-json.md.
std::string to_json(const RecallResult& result, const std::string& image_path = {});

/// One line that answers the question: "Yes: food seen in kitchen (image taken
/// 2026-12-21T11:57:34.761Z at viewpoint 5458, 1 of 3 stored images checked)", "No: no food seen
/// in kitchen (P(present) = 0.021 after 4 stored images, taken 2026-... to 2026-...)", "Cannot
/// tell whether ...: the reason", or without a verdict "Image of viewpoint 5458 taken ... (score
/// ...; not checked: the reason)" and "No answer: the status: the message".
std::string answer_line(const RecallResult& result);

/// A summary for people: the answer line, status, descriptor, the best visited viewpoint, its
/// time, would-go.
std::string to_text(const RecallResult& result);

/// The paper's Fig. 6: the map, the path the records trace (`path`, in time order) with arrows
/// for its direction, the visited viewpoints as small arrows coloured by score, the chosen
/// viewpoint's field of view, the would-go viewpoint in another colour, the location outlined,
/// and the retrieved image beside. Throws InvalidArgument for a result that scored nothing.
render::Image recall_figure(const base::Scene& scene, const RecallResult& result,
                            const std::vector<execution::Pose2D>& path);

/// The path driven up to `at`, for recall_figure: the memory's track (the recorder keeps it), or
/// when it has none the robot poses of the records in time order.
std::vector<execution::Pose2D> recorded_path(const ImageMemory& memory, std::optional<double> at = std::nullopt);

}  // namespace qaview::memory
