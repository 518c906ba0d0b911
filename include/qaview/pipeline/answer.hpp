#pragma once
/// @file
/// The single easy entry point (in the spirit of OMPL's SimpleSetup): a scene and a question (or
/// a descriptor) in, the ranked viewpoints and v* out — question → P(z | q) → information fields
/// → P(I | v, z) → one score per viewpoint.

#include <optional>
#include <string>
#include <vector>

#include "qaview/core/progress.hpp"
#include "qaview/language/question_parser.hpp"
#include "qaview/pipeline/scene.hpp"
#include "qaview/render/image.hpp"
#include "qaview/visibility/score_figure.hpp"
#include "qaview/visibility/viewpoint_scorer.hpp"
#include "qaview/world/information_field.hpp"

namespace qaview::pipeline {

/// What to score: a question, parsed against the scene's knowledge base, or a descriptor.
struct Query {
  std::string question;                         ///< parsed when not empty (needs a world)
  std::optional<world::Descriptor> descriptor;  ///< used when `question` is empty
  std::string asker;                            ///< who asks (a person of D), for "my office"; may be empty

  static Query ask(std::string question) { return Query{std::move(question), std::nullopt, {}}; }
  static Query about(world::Descriptor z) { return Query{{}, std::move(z), {}}; }
};

/// How the descriptors' scores P(I | v, z) and probabilities P(z | q) make one score per viewpoint.
enum class Combination {
  Max,   ///< the paper's Eq. 3: max over z of P(I | v, z) · P(z | q)
  Sum,   ///< Eq. 2: Σ over z of P(I | v, z) · P(z | q)
  Best,  ///< only the most probable descriptor: P(I | v, z*) (unweighted)
};

/// `max`, `sum`, `best`.
std::string to_string(Combination combination);

/// Options of answer().
struct AnswerOptions {
  visibility::ScorerOptions scorer;            ///< ray casting and scoring
  language::ParserOptions parser;              ///< question parsing
  Combination combination = Combination::Max;  ///< Eq. 3 (the paper)
};

/// One descriptor that was scored.
struct DescriptorScore {
  world::Descriptor descriptor;
  double probability = 1.0;      ///< P(z | q) (1 for a given descriptor)
  std::size_t field_voxels = 0;  ///< voxels with P(I | x, z) > 0
  double field_weight = 0;       ///< their total weight
  visibility::ScoreStatus status = visibility::ScoreStatus::Ok;
  std::optional<visibility::ViewpointScore> best;  ///< this descriptor's own v*
};

/// Wall-clock seconds of answer().
struct AnswerTiming {
  double load_s = 0;    ///< loading the scene (Scene::load_seconds)
  double parse_s = 0;   ///< parsing the question
  double field_s = 0;   ///< information fields
  double caster_s = 0;  ///< building the ray caster (mesh + BVH)
  double score_s = 0;   ///< scoring and combining
  double total_s = 0;
};

/// The answer: the ranking of every viewpoint and v*.
struct AnswerResult {
  std::optional<language::ParseResult> parse;  ///< the parse, when a question was asked
  std::vector<DescriptorScore> descriptors;    ///< the descriptors scored, most probable first
  Combination combination = Combination::Max;
  /// The combined ranking: ViewpointScore::score is the combined score; `visible` counts the
  /// voxels of the descriptor that gives it. status / message / best as visibility::ScoreResult.
  visibility::ScoreResult score;
  AnswerTiming timing;
  std::size_t rays_per_viewpoint = 0;  ///< the camera's rays_h · rays_v
  visibility::ScorerOptions scorer;    ///< the options it was scored with
  /// False when the question is not one a viewpoint can answer (see parse->verdict / reason);
  /// nothing was scored then.
  bool valid() const noexcept { return !parse || parse->valid; }
};

/// The descriptors a query asks about, with P(z | q): the given descriptor (probability 1), or
/// the parse's descriptors; an invalid parse gives none. Throws InvalidArgument when a question
/// is asked of a scene without a world (no knowledge base) or the query is empty.
std::vector<language::ScoredDescriptor> query_descriptors(const Scene& scene, const Query& query,
                                                          const language::ParserOptions& parser,
                                                          std::optional<language::ParseResult>* parse = nullptr);

/// P(I | x, z) on `voxels` for one descriptor of the scene: over the world's location and target
/// priors, or over the scene's region (`any` = uniform; other targets need the world's priors).
/// A state of a place (a target of kind `state`: "Was the breakout area occupied?") without a
/// prior of its own shows in whoever is there: it is weighed by the `person` prior.
/// Throws InvalidArgument for an unknown location or a target without a prior.
world::InformationField scene_field(const Scene& scene, const world::VoxelMap& voxels, const world::Descriptor& z);
/// What scene_field() computes once per descriptor (the location's cells, the target's prior):
/// world::compute_information_field(voxels, scene.map.geometry(), scene_field_inputs(scene, z))
/// equals scene_field(scene, voxels, z). Throws as scene_field().
world::FieldInputs scene_field_inputs(const Scene& scene, const world::Descriptor& z);
/// The descriptor whose prior scene_field() weighs `z` with (z itself, or the `person` prior's for
/// a state target): descriptors with the same one have the same field.
world::Descriptor field_descriptor(const Scene& scene, const world::Descriptor& z);

/// Combines per-descriptor results (one per descriptor, over the same viewpoints, in the same
/// order as `probabilities`) into one ranking by `combination`.
visibility::ScoreResult combine_scores(const std::vector<visibility::ScoreResult>& results,
                                       const std::vector<double>& probabilities, Combination combination);

/// Scores the scene's viewpoints for the query (see the file comment). An invalid question
/// returns at once with valid() false. Progress stages: "score". Throws the typed errors of its
/// steps, Cancelled.
AnswerResult answer(const Scene& scene, const Query& query, const AnswerOptions& options = {},
                    const Progress& progress = {});

/// The result as JSON: `valid`, `status` (`not_a_question` when not valid), `message`, `parse`
/// (language::to_json's object, when a question was asked), `combination`, `descriptors`,
/// `location`, `target` and `field` (of the most probable descriptor), `best` (v* or null),
/// `viewpoints` (every one, best first), `places`, `rays`, `timing`, `options`; members sorted
/// by name. Every member: docs/formats/score-json.md.
std::string to_json(const AnswerResult& result);

/// The paper's Fig. 4 for the answer: visibility::render_score_figure over the scene's map with
/// the location of the most probable descriptor outlined. Throws InvalidArgument for an invalid
/// result (nothing was scored) or invalid options.
render::Image answer_figure(const Scene& scene, const AnswerResult& result,
                            const visibility::ScoreFigureOptions& options = {});

/// A summary for people: the descriptor and its field, the viewpoint counts, the timing and the
/// `top` best viewpoints, one per line.
std::string to_text(const AnswerResult& result, int top = 10);

/// One viewpoint's score as a JSON object (as in to_json's `viewpoints`).
std::string to_json(const visibility::ViewpointScore& score);

}  // namespace qaview::pipeline
