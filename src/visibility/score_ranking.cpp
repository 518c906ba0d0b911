#include "qaview/visibility/score_ranking.hpp"

#include <algorithm>
#include <unordered_map>

namespace qaview::visibility {

void rank_scores(ScoreResult& result) {
  auto& scores = result.ranked;
  result.places.clear();
  std::unordered_map<int, std::size_t> place_slot;
  for (const auto& s : scores) {
    auto [it, fresh] = place_slot.emplace(s.place_id, result.places.size());
    if (fresh) {
      PlaceScore p;
      p.place_id = s.place_id;
      p.best_viewpoint_id = s.viewpoint_id;
      p.best_score = s.score;
      result.places.push_back(p);
    }
    PlaceScore& p = result.places[it->second];
    ++p.viewpoints;
    p.total_score += s.score;
    if (s.score > p.best_score || (s.score == p.best_score && s.viewpoint_id < p.best_viewpoint_id)) {
      p.best_score = s.score;
      p.best_viewpoint_id = s.viewpoint_id;
    }
  }
  std::sort(scores.begin(), scores.end(), [](const ViewpointScore& a, const ViewpointScore& b) {
    return a.score != b.score ? a.score > b.score : a.viewpoint_id < b.viewpoint_id;
  });
  std::sort(result.places.begin(), result.places.end(), [](const PlaceScore& a, const PlaceScore& b) {
    return a.best_score != b.best_score ? a.best_score > b.best_score : a.place_id < b.place_id;
  });
  if (!scores.empty() && scores.front().score > 0)
    result.best = scores.front();
  else
    result.best.reset();
}

}  // namespace qaview::visibility
