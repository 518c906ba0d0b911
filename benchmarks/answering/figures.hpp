#pragma once
// The pictures of Experiment I: the paper's Fig. 3 (a grid of returned images, one column per
// question with its descriptor, rows two "yes" and two "no" runs) and a Fig. 5-like bar chart
// (decisive / not decisive / unanswerable per question and method).
#include <string>
#include <vector>

#include "qaview/render/image.hpp"
#include "report.hpp"

namespace qaview::experiment::bench {

/// One image of Fig. 3 and the verdict given with it (empty: none).
struct GridCell {
  render::Image image;
  std::string caption;
};

/// One column of Fig. 3: the question, its descriptor and up to two images per truth.
struct GridColumn {
  std::string question;    ///< e.g. `Q2`
  std::string descriptor;  ///< e.g. `robotics_lab person`
  std::vector<GridCell> yes, no;
};

/// Fig. 3: each column headed by its question and descriptor; rows "yes", "yes", "no", "no"
/// (empty cells grey); images resized to 320 x 240, each with its caption in a band at the bottom.
render::Image grid_figure(const std::vector<GridColumn>& columns);

/// Fig. 5: per question (Q1..Q7, then `all`) one bar per method in `methods` order, stacked
/// bottom-up decisive (green), not decisive on an answerable run (orange), unanswerable by the
/// oracle (grey); heights are fractions of the runs, with a legend and the methods' initials.
render::Image bars_figure(const std::vector<Record>& records, const std::vector<std::string>& methods);

}  // namespace qaview::experiment::bench
