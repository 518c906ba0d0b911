#pragma once
/// @file
/// How the scores of a question's descriptors make one score per viewpoint: the paper's Eq. 2
/// and Eq. 3 over P(I | v, z) · P(z | q). Shared by the one-shot answer (pipeline), the closed
/// loop (execution) and the memory's recall.

#include <string>
#include <vector>

#include "qaview/visibility/viewpoint_scorer.hpp"

namespace qaview::base {

/// How the descriptors' scores P(I | v, z) and probabilities P(z | q) make one score per viewpoint.
enum class Combination {
  Max,   ///< the paper's Eq. 3: max over z of P(I | v, z) · P(z | q)
  Sum,   ///< Eq. 2: Σ over z of P(I | v, z) · P(z | q)
  Best,  ///< only the most probable descriptor: P(I | v, z*) (unweighted)
};

/// `max`, `sum`, `best`.
std::string to_string(Combination combination);

/// Combines per-descriptor results (one per descriptor, over the same viewpoints, in the same
/// order as `probabilities`) into one ranking by `combination`. Throws InvalidArgument
/// (`combine_scores`) without results or with a probability count that differs.
visibility::ScoreResult combine_scores(const std::vector<visibility::ScoreResult>& results,
                                       const std::vector<double>& probabilities, Combination combination);

}  // namespace qaview::base
