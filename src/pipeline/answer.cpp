#include "qaview/pipeline/answer.hpp"

#include <iomanip>
#include <sstream>

#include "qaview/base/scene_field.hpp"
#include "qaview/core/error.hpp"
#include "qaview/core/stopwatch.hpp"

namespace qaview::pipeline {

AnswerResult answer(const base::Scene& scene, const base::Query& query, const AnswerOptions& options,
                    const Progress& progress) {
  const Stopwatch total;
  AnswerResult result;
  result.combination = options.combination;
  result.timing.load_s = scene.load_seconds;
  result.rays_per_viewpoint =
      static_cast<std::size_t>(scene.camera.rays_h) * static_cast<std::size_t>(scene.camera.rays_v);
  result.scorer = options.scorer;
  Stopwatch lap;
  const base::Query parsed = base::parse_query(scene, query, options.parser);
  result.parse = parsed.parse;
  auto descriptors = base::query_descriptors(parsed);
  result.timing.parse_s = lap.restart();
  if (!result.valid()) {
    result.timing.total_s = total.seconds();
    return result;
  }
  if (options.combination == base::Combination::Best) descriptors.resize(1);

  std::vector<world::InformationField> fields;
  for (const auto& d : descriptors) fields.push_back(base::scene_field(scene, scene.voxels, d.descriptor()));
  result.timing.field_s = lap.restart();

  const visibility::ViewpointScorer scorer(scene.voxels, scene.topomap.viewpoints(), scene.camera, options.scorer);
  result.timing.caster_s = lap.restart();

  std::vector<visibility::ScoreResult> per_z;
  std::vector<double> probabilities;
  for (std::size_t k = 0; k < descriptors.size(); ++k) {
    per_z.push_back(scorer.score(fields[k], progress));
    probabilities.push_back(descriptors[k].score);
    DescriptorScore ds;
    ds.descriptor = descriptors[k].descriptor();
    ds.probability = descriptors[k].score;
    ds.field_voxels = fields[k].voxels.size();
    ds.field_weight = fields[k].total_weight;
    ds.status = per_z.back().status;
    ds.best = per_z.back().best;
    result.descriptors.push_back(std::move(ds));
  }
  result.score = base::combine_scores(per_z, probabilities, options.combination);
  result.timing.score_s = lap.restart();
  result.timing.total_s = total.seconds();
  return result;
}

std::string to_text(const AnswerResult& r, int top) {
  std::ostringstream out;
  if (!r.valid()) {
    out << "not a question one viewpoint can answer (" << language::to_string(r.parse->verdict)
        << "): " << r.parse->reason << "\n";
    return out.str();
  }
  const auto& s = r.score;
  const auto& z = r.descriptors.front();
  out << std::fixed << std::setprecision(4);
  out << "location " << z.descriptor.location << ", target " << z.descriptor.target << ": " << z.field_voxels
      << " voxels with P > 0; " << s.ranked.size() << " viewpoints, " << s.stats.viewpoints_cast << " cast, "
      << s.stats.viewpoints_pruned << " pruned, " << s.stats.rays_cast << " rays\n";
  out << "time: load " << r.timing.load_s << " s, caster " << r.timing.caster_s << " s, score " << s.stats.seconds
      << " s, total " << r.timing.load_s + r.timing.total_s << " s\n";
  for (int k = 0; k < top && k < static_cast<int>(s.ranked.size()); ++k) {
    const auto& v = s.ranked[static_cast<std::size_t>(k)];
    out << std::setw(3) << k + 1 << ". viewpoint " << v.viewpoint_id << " (place " << v.place_id << ") x " << v.x
        << " y " << v.y << " theta " << v.theta << ": score " << std::defaultfloat << std::setprecision(6) << v.score
        << std::fixed << std::setprecision(4) << ", " << v.visible << " voxels\n";
  }
  return out.str();
}

render::Image answer_figure(const base::Scene& scene, const AnswerResult& result,
                            const visibility::ScoreFigureOptions& options) {
  if (!result.valid() || result.descriptors.empty())
    throw InvalidArgument("result", "nothing was scored: the question is not one a viewpoint can answer");
  const std::string& id = result.descriptors.front().descriptor.location;
  const world::Location* l = scene.find_location(id);
  return visibility::render_score_figure(scene.map, result.score, scene.camera, l ? &l->area : nullptr, options);
}

}  // namespace qaview::pipeline
