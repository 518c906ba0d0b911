#include "qaview/base/combination.hpp"

#include <algorithm>
#include <unordered_map>

#include "qaview/core/error.hpp"
#include "qaview/visibility/score_ranking.hpp"

namespace qaview::base {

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

}  // namespace qaview::base
