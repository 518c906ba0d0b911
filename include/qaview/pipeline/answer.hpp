#pragma once
/// @file
/// The single easy entry point (in the spirit of OMPL's SimpleSetup): a scene and a question (or
/// a descriptor) in, the ranked viewpoints and v* out — question → P(z | q) → information fields
/// → P(I | v, z) → one score per viewpoint. A facade over the shared types of `base` (the
/// scene, the query and its parse, the combination), the language, the fields and the scorer.

#include <optional>
#include <string>
#include <vector>

#include "qaview/base/combination.hpp"
#include "qaview/base/query.hpp"
#include "qaview/base/scene.hpp"
#include "qaview/core/progress.hpp"
#include "qaview/language/question_parser.hpp"
#include "qaview/render/image.hpp"
#include "qaview/visibility/score_figure.hpp"
#include "qaview/visibility/viewpoint_scorer.hpp"
#include "qaview/world/information_field.hpp"

namespace qaview::pipeline {

/// Options of answer().
struct AnswerOptions {
  visibility::ScorerOptions scorer;                        ///< ray casting and scoring
  language::ParserOptions parser;                          ///< parsing a query that arrives unparsed
  base::Combination combination = base::Combination::Max;  ///< Eq. 3 (the paper)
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
  base::Combination combination = base::Combination::Max;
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

/// Scores the scene's viewpoints for the query (see the file comment): a question not parsed
/// yet is parsed once (base::parse_query with options.parser and the query's asker). An invalid
/// question returns at once with valid() false. Progress stages: "score". Throws the typed errors of its
/// steps, Cancelled.
AnswerResult answer(const base::Scene& scene, const base::Query& query, const AnswerOptions& options = {},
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
render::Image answer_figure(const base::Scene& scene, const AnswerResult& result,
                            const visibility::ScoreFigureOptions& options = {});

/// A summary for people: the descriptor and its field, the viewpoint counts, the timing and the
/// `top` best viewpoints, one per line.
std::string to_text(const AnswerResult& result, int top = 10);

/// One viewpoint's score as a JSON object (as in to_json's `viewpoints`).
std::string to_json(const visibility::ViewpointScore& score);

}  // namespace qaview::pipeline
