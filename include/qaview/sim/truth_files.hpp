#pragma once
/// @file
/// Which files make a simulation's ground truth: the true OctoMap, its labels and its
/// description (`truth.json`, written by qaview-make-building), with the defaults that find them
/// beside a world. The one reader of truth.json's header (its format and frame).

#include <filesystem>

namespace qaview::sim {

/// Where a ground truth comes from. Empty paths take the defaults of resolve_truth().
struct TruthSources {
  std::filesystem::path truth;       ///< the true OctoMap; default `truth.bt` in the folder given
  std::filesystem::path labels;      ///< its labels; default truth.json's `labels`, else the truth's sidecar
  std::filesystem::path truth_json;  ///< the truth's description; default `truth.json` beside the truth, if it exists
};

/// The truth files once the defaults are applied.
struct TruthFiles {
  std::filesystem::path truth;
  std::filesystem::path labels;      ///< empty: no labels
  std::filesystem::path truth_json;  ///< empty: none
};

/// Applies the defaults of TruthSources, with `folder` where a default truth.bt is looked for
/// (the world manifest's folder). A truth.json used must be a `qaview-ground-truth` file in the
/// `map` frame (FormatError naming the key otherwise); a missing truth file is an IoError naming it.
TruthFiles resolve_truth(const TruthSources& sources, const std::filesystem::path& folder);

/// The labels file a truth.json names (relative to it), or empty when it names none; checks its
/// format (`qaview-ground-truth`) and frame (`map`): FormatError naming the file and key, IoError.
std::filesystem::path labels_named_by(const std::filesystem::path& truth_json);

}  // namespace qaview::sim
