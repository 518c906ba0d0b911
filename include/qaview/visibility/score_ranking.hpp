#pragma once
/// @file
/// Ranking a set of viewpoint scores: best first, the per-place breakdown, and v*.

#include "qaview/visibility/viewpoint_scorer.hpp"

namespace qaview::visibility {

/// Sorts `result.ranked` best first (ties: lower viewpoint id first), rebuilds `result.places`
/// (each place's best viewpoint and total, best place first, ties by place id) and sets
/// `result.best` to the first viewpoint when its score is > 0 (else clears it). Leaves the status,
/// message and statistics as they are.
void rank_scores(ScoreResult& result);

}  // namespace qaview::visibility
