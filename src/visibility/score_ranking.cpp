#include "qaview/visibility/score_ranking.hpp"

#include <algorithm>
#include <unordered_map>
#include <vector>

namespace qaview::visibility {

namespace {

/// The slot of each place in `places`, from the place id: a table when the ids are small
/// non-negative numbers (the topological map's 0..n-1), else a hash map.
class PlaceSlots {
public:
  explicit PlaceSlots(const std::vector<ViewpointScore>& scores) {
    int lo = 0, hi = -1;
    for (const auto& s : scores) {
      lo = std::min(lo, s.place_id);
      hi = std::max(hi, s.place_id);
    }
    dense_ = lo >= 0 && static_cast<std::size_t>(hi) < 4 * scores.size() + 16;
    if (dense_) table_.assign(static_cast<std::size_t>(hi) + 1, -1);
  }
  /// The slot of `place_id`, or `fresh` (and remembers it) when it has none yet.
  long find_or_add(int place_id, long fresh) {
    if (dense_) {
      long& slot = table_[static_cast<std::size_t>(place_id)];
      if (slot < 0) slot = fresh;
      return slot;
    }
    return map_.emplace(place_id, fresh).first->second;
  }

private:
  bool dense_ = false;
  std::vector<long> table_;
  std::unordered_map<int, long> map_;
};

}  // namespace

void rank_scores(ScoreResult& result) {
  auto& scores = result.ranked;
  result.places.clear();
  PlaceSlots slots(scores);
  for (const auto& s : scores) {
    const long slot = slots.find_or_add(s.place_id, static_cast<long>(result.places.size()));
    if (slot == static_cast<long>(result.places.size())) {
      PlaceScore p;
      p.place_id = s.place_id;
      p.best_viewpoint_id = s.viewpoint_id;
      p.best_score = s.score;
      result.places.push_back(p);
    }
    PlaceScore& p = result.places[static_cast<std::size_t>(slot)];
    ++p.viewpoints;
    p.total_score += s.score;
    if (s.score > p.best_score || (s.score == p.best_score && s.viewpoint_id < p.best_viewpoint_id)) {
      p.best_score = s.score;
      p.best_viewpoint_id = s.viewpoint_id;
    }
  }
  // Best first, ties by id. Most viewpoints of a large building score 0: the positive ones are
  // sorted on their own, the rest (all 0: by id) not at all when already in order.
  const auto best_first = [](const ViewpointScore& a, const ViewpointScore& b) {
    return a.score != b.score ? a.score > b.score : a.viewpoint_id < b.viewpoint_id;
  };
  const auto positive_end =
      std::stable_partition(scores.begin(), scores.end(), [](const ViewpointScore& s) { return s.score > 0; });
  std::sort(scores.begin(), positive_end, best_first);
  if (!std::is_sorted(positive_end, scores.end(), best_first)) std::sort(positive_end, scores.end(), best_first);
  std::sort(result.places.begin(), result.places.end(), [](const PlaceScore& a, const PlaceScore& b) {
    return a.best_score != b.best_score ? a.best_score > b.best_score : a.place_id < b.place_id;
  });
  if (!scores.empty() && scores.front().score > 0)
    result.best = scores.front();
  else
    result.best.reset();
}

}  // namespace qaview::visibility
