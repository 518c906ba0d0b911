#include "qaview/pipeline/answer.hpp"

#include <algorithm>
#include <iomanip>
#include <sstream>
#include <unordered_map>

#include "qaview/core/error.hpp"
#include "qaview/core/stopwatch.hpp"
#include "qaview/visibility/score_ranking.hpp"
#include "qaview/world/rasterize.hpp"

namespace qaview::pipeline {

std::string to_string(Combination combination) {
  switch (combination) {
    case Combination::Max:
      return "max";
    case Combination::Sum:
      return "sum";
    case Combination::Best:
      return "best";
  }
  return "unknown";
}

std::vector<language::ScoredDescriptor> query_descriptors(const Scene& scene, const Query& query,
                                                          const language::ParserOptions& parser,
                                                          std::optional<language::ParseResult>* parse) {
  if (!query.question.empty()) {
    if (!scene.world) throw InvalidArgument("Query::question", "a question needs a world (its knowledge base)");
    language::ParseResult parsed = language::QuestionParser(scene.world->knowledge, parser).parse(query.question);
    std::vector<language::ScoredDescriptor> out;
    if (parsed.valid) out = parsed.descriptors;
    if (parse) *parse = std::move(parsed);
    return out;
  }
  if (!query.descriptor) throw InvalidArgument("Query", "give a question or a descriptor");
  language::ScoredDescriptor d;
  d.location = query.descriptor->location;
  d.target = query.descriptor->target;
  d.score = 1.0;
  d.similarity = 2.0;
  return {d};
}

namespace {

/// The target whose prior weighs `target`: a state of a place ("occupied", "empty") shows in
/// whoever is there, so a state target without a prior of its own is weighed by `person`'s.
std::string field_target(const world::World& w, const std::string& target) {
  const auto* t = w.knowledge.find_target(target);
  if (!t || t->kind != world::TargetKind::State) return target;
  for (const auto& p : w.semantics.targets)
    if (p.target == target) return target;
  return "person";
}

}  // namespace

world::Descriptor field_descriptor(const Scene& scene, const world::Descriptor& z) {
  if (!scene.world) return z;
  return {z.location, field_target(*scene.world, z.target)};
}

world::FieldInputs scene_field_inputs(const Scene& scene, const world::Descriptor& z) {
  const world::MapGeometry& grid = scene.map.geometry();
  if (scene.region && (z.location.empty() || z.location == scene.region->id)) {
    std::vector<double> cells;
    if (z.target == "any")
      cells.assign(grid.size(), 1.0 / static_cast<double>(grid.size()));
    else if (scene.world)
      cells = world::target_distribution(grid, scene.world->semantics, field_target(*scene.world, z.target));
    else
      throw InvalidArgument("target", "a target other than 'any' needs a world (its target priors)");
    return world::field_inputs(grid, *scene.region, std::move(cells));
  }
  if (!scene.world) throw InvalidArgument("location", "no location '" + z.location + "' in the scene's region");
  const world::Location* l = scene.world->semantics.find_location(z.location);
  if (!l) throw InvalidArgument("location", "no location '" + z.location + "' in the world's semantic map");
  return world::field_inputs(
      grid, *l, world::target_distribution(grid, scene.world->semantics, field_target(*scene.world, z.target)));
}

world::InformationField scene_field(const Scene& scene, const world::VoxelMap& voxels, const world::Descriptor& z) {
  return world::compute_information_field(voxels, scene.map.geometry(), scene_field_inputs(scene, z));
}

visibility::ScoreResult combine_scores(const std::vector<visibility::ScoreResult>& results,
                                       const std::vector<double>& probabilities, Combination combination) {
  if (results.size() != probabilities.size() || results.empty())
    throw InvalidArgument("combine_scores", "needs one probability per result, and at least one result");
  // One descriptor: its result as it is (Best, or any rule over a single z with P = 1).
  if (results.size() == 1 && (combination == Combination::Best || probabilities.front() == 1.0)) return results.front();
  if (combination == Combination::Best) return results.front();

  visibility::ScoreResult out;
  // Statuses that are not answers win; else Ok when anything scores, EmptyField when every field
  // is empty, NothingVisible otherwise.
  bool all_empty = true;
  for (const auto& r : results) {
    if (r.status == visibility::ScoreStatus::NoViewpoints || r.status == visibility::ScoreStatus::NoViewpointInsideMap)
      return r;
    all_empty = all_empty && r.status == visibility::ScoreStatus::EmptyField;
    out.stats.viewpoints = r.stats.viewpoints;
    out.stats.viewpoints_cast += r.stats.viewpoints_cast;
    out.stats.viewpoints_pruned += r.stats.viewpoints_pruned;
    out.stats.rays_cast += r.stats.rays_cast;
    out.stats.used_index = out.stats.used_index || r.stats.used_index;
    out.stats.seconds += r.stats.seconds;
    out.stats.cast_seconds += r.stats.cast_seconds;
  }
  std::unordered_map<int, std::size_t> slot;
  std::vector<visibility::ViewpointScore> scores;
  for (std::size_t k = 0; k < results.size(); ++k) {
    for (const auto& v : results[k].ranked) {
      auto [it, fresh] = slot.emplace(v.viewpoint_id, scores.size());
      const double s = v.score * probabilities[k];
      if (fresh) {
        scores.push_back(v);
        scores.back().score = s;
        continue;
      }
      auto& c = scores[it->second];
      c.pruned = c.pruned && v.pruned;
      if (combination == Combination::Sum) {
        c.score += s;
        c.visible = std::max(c.visible, v.visible);
      } else if (s > c.score) {
        c.score = s;
        c.visible = v.visible;
      }
    }
  }
  out.ranked = std::move(scores);
  visibility::rank_scores(out);
  if (out.best) {
    out.status = visibility::ScoreStatus::Ok;
    out.message = "best viewpoint " + std::to_string(out.best->viewpoint_id) + " (place " +
                  std::to_string(out.best->place_id) + ") over " + std::to_string(results.size()) + " descriptors (" +
                  to_string(combination) + ")";
  } else if (all_empty) {
    out.status = visibility::ScoreStatus::EmptyField;
    out.message = "no occupied voxel in any descriptor's location: all scores are 0";
  } else {
    out.status = visibility::ScoreStatus::NothingVisible;
    out.message = "no reachable viewpoint sees a voxel of any descriptor's location: all scores are 0";
  }
  return out;
}

AnswerResult answer(const Scene& scene, const Query& query, const AnswerOptions& options, const Progress& progress) {
  const Stopwatch total;
  AnswerResult result;
  result.combination = options.combination;
  result.timing.load_s = scene.load_seconds;
  result.rays_per_viewpoint =
      static_cast<std::size_t>(scene.camera.rays_h) * static_cast<std::size_t>(scene.camera.rays_v);
  result.scorer = options.scorer;
  Stopwatch lap;
  auto descriptors = query_descriptors(scene, query, options.parser, &result.parse);
  result.timing.parse_s = lap.restart();
  if (!result.valid()) {
    result.timing.total_s = total.seconds();
    return result;
  }
  if (options.combination == Combination::Best) descriptors.resize(1);

  std::vector<world::InformationField> fields;
  for (const auto& d : descriptors) fields.push_back(scene_field(scene, scene.voxels, d.descriptor()));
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
  result.score = combine_scores(per_z, probabilities, options.combination);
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

render::Image answer_figure(const Scene& scene, const AnswerResult& result,
                            const visibility::ScoreFigureOptions& options) {
  if (!result.valid() || result.descriptors.empty())
    throw InvalidArgument("result", "nothing was scored: the question is not one a viewpoint can answer");
  const std::string& id = result.descriptors.front().descriptor.location;
  const world::Location* l = scene.find_location(id);
  return visibility::render_score_figure(scene.map, result.score, scene.camera, l ? &l->area : nullptr, options);
}

}  // namespace qaview::pipeline
