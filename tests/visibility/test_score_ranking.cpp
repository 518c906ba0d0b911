// rank_scores: viewpoints best first (ties by id), the per-place breakdown (best viewpoint, total,
// count; best place first, ties by place id) and v* (absent when every score is 0).
#include <catch2/catch.hpp>

#include <vector>

#include "qaview/visibility/score_ranking.hpp"

using namespace qaview;
using visibility::ScoreResult;
using visibility::ViewpointScore;

namespace {

ViewpointScore view(int id, int place, double score) {
  ViewpointScore v;
  v.viewpoint_id = id;
  v.place_id = place;
  v.score = score;
  return v;
}

std::vector<int> ids(const ScoreResult& r) {
  std::vector<int> out;
  for (const auto& v : r.ranked) out.push_back(v.viewpoint_id);
  return out;
}

}  // namespace

TEST_CASE("rank_scores orders viewpoints and places and picks v*") {
  ScoreResult r;
  r.ranked = {view(7, 2, 0.5), view(3, 1, 0.25), view(5, 1, 0.5), view(9, 3, 0.0), view(4, 2, 0.125)};
  r.message = "kept";
  visibility::rank_scores(r);
  CHECK(ids(r) == std::vector<int>{5, 7, 3, 4, 9});  // 0.5 twice: the lower id first
  REQUIRE(r.best);
  CHECK(r.best->viewpoint_id == 5);
  CHECK(r.message == "kept");
  REQUIRE(r.places.size() == 3);
  // Places 1 and 2 tie at 0.5: the lower place id first; place 2's best is 7 (not 4).
  CHECK(r.places[0].place_id == 1);
  CHECK(r.places[0].best_viewpoint_id == 5);
  CHECK(r.places[0].best_score == 0.5);
  CHECK(r.places[0].total_score == 0.75);
  CHECK(r.places[0].viewpoints == 2);
  CHECK(r.places[1].place_id == 2);
  CHECK(r.places[1].best_viewpoint_id == 7);
  CHECK(r.places[1].total_score == 0.625);
  CHECK(r.places[2].place_id == 3);
  CHECK(r.places[2].best_score == 0.0);
  CHECK(r.places[2].viewpoints == 1);
}

TEST_CASE("rank_scores: a place's tie goes to its lower viewpoint id, all zero means no v*") {
  ScoreResult r;
  r.ranked = {view(12, 4, 0.0), view(10, 4, 0.0), view(11, 5, 0.0)};
  r.best = view(99, 9, 1.0);  // stale: cleared
  r.places = {{}};            // stale: rebuilt
  visibility::rank_scores(r);
  CHECK(ids(r) == std::vector<int>{10, 11, 12});
  CHECK_FALSE(r.best);
  REQUIRE(r.places.size() == 2);
  CHECK(r.places[0].place_id == 4);
  CHECK(r.places[0].best_viewpoint_id == 10);
  CHECK(r.places[0].viewpoints == 2);
  CHECK(r.places[1].place_id == 5);
  ScoreResult empty;
  visibility::rank_scores(empty);
  CHECK(empty.ranked.empty());
  CHECK(empty.places.empty());
  CHECK_FALSE(empty.best);
}

TEST_CASE("rank_scores on many viewpoints, most 0, in any order and with sparse place ids: the full order") {
  // The order a plain sort by (score desc, id) gives, for zeros out of id order, place ids far
  // apart (the hash-map path) and one negative score (below the zeros).
  std::vector<ViewpointScore> in;
  for (int i = 0; i < 500; ++i)
    in.push_back(view((i * 7919) % 500, (i % 5) * 1000000, i % 9 == 0 ? 0.01 * (i % 13) : 0));
  in.push_back(view(777, 3, -1.0));
  ScoreResult r;
  r.ranked = in;
  visibility::rank_scores(r);
  std::vector<ViewpointScore> want = in;
  std::sort(want.begin(), want.end(), [](const ViewpointScore& a, const ViewpointScore& b) {
    return a.score != b.score ? a.score > b.score : a.viewpoint_id < b.viewpoint_id;
  });
  std::vector<int> want_ids;
  for (const auto& v : want) want_ids.push_back(v.viewpoint_id);
  CHECK(ids(r) == want_ids);
  CHECK(r.ranked.back().viewpoint_id == 777);
  REQUIRE(r.best);
  CHECK(r.best->viewpoint_id == want_ids.front());
  CHECK(r.places.size() == 6);
}
