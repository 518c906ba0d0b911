#pragma once
// Private: the verdict of a recall (recall.hpp, RecallOptions::detector): the stored images the
// recall scored are looked at with the detector, as the closed loop looks at the images it takes.

#include <functional>
#include <memory>
#include <vector>

#include "qaview/memory/recall.hpp"

namespace qaview::memory::detail {

/// What the verdict needs from the recall's scoring.
struct VerdictInputs {
  /// The information field of a field descriptor (base::field_descriptor) on the scene's M3D.
  std::function<std::shared_ptr<const world::InformationField>(const world::Descriptor&)> field;
  /// A ray caster on the scene's M3D: what a stored image showed is cast densely through it
  /// (execution::cells_shown), as the loop counts a look.
  std::function<const visibility::RayCaster&()> caster;
  /// Every viewpoint's scores for the recall's descriptors, best first: the observable cells are
  /// those the best permitted views show, as the loop counts them.
  std::function<const visibility::ScoreResult&()> all;
};

/// Fills `r.verdict` (see RecallResult::verdict) from r's status, descriptors, visited records
/// and visited scores: checks the stored images of the viewpoints that see the location, best
/// score first, until one shows the target (yes), P(present) <= the threshold (no), or none is
/// left or the budget ran out (cannot tell). The presence model is the loop's: the cells the
/// `observable_views` best permitted viewpoints show make up the field's mass, and an image rules
/// out the cells a dense cast from where it was taken shows. Throws the memory's IoError for a missing image;
/// a detector that throws is "cannot tell" with its message.
void recall_verdict(const base::Scene& scene, const ImageMemory& memory, const RecallOptions& options,
                    const VerdictInputs& inputs, RecallResult& r);

}  // namespace qaview::memory::detail
