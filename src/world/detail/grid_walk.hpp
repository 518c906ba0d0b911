#pragma once
// Private: the cells a segment passes through on a grid (Amanatides & Woo), shared by the prior's
// line rasterisation and the simulator's planner.

#include <cmath>
#include <cstdlib>
#include <limits>

#include <Eigen/Core>

namespace qaview::world::detail {

/// Visits the cells that the segment from `a` to `b` (continuous cell coordinates: cell (i, j)
/// covers [i, i + 1) × [j, j + 1)) passes through, in order, from `first` (a's cell) to `last`
/// (b's cell), at most |Δx| + |Δy| steps after the first (which also guards against rounding at
/// the last cell). `visit(cx, cy)` returns false to stop. With `supercover`, a segment through a
/// cell corner exactly also visits the two cells beside that corner (the segment touches them).
/// Returns false when `visit` stopped the walk.
template <class Visit>
bool walk_grid(const Eigen::Vector2d& a, const Eigen::Vector2d& b, Eigen::Vector2i first, const Eigen::Vector2i& last,
               bool supercover, Visit&& visit) {
  Eigen::Vector2i cell = first;
  const Eigen::Vector2d d = b - a;
  int step[2];
  double t_max[2], t_delta[2];
  for (int i = 0; i < 2; ++i) {
    step[i] = d[i] > 0 ? 1 : (d[i] < 0 ? -1 : 0);
    if (step[i] == 0) {
      t_max[i] = t_delta[i] = std::numeric_limits<double>::infinity();
    } else {
      const double boundary = step[i] > 0 ? cell[i] + 1.0 : static_cast<double>(cell[i]);
      t_max[i] = (boundary - a[i]) / d[i];
      t_delta[i] = 1.0 / std::abs(d[i]);
    }
  }
  if (!visit(cell.x(), cell.y())) return false;
  const int max_steps = std::abs(last.x() - cell.x()) + std::abs(last.y() - cell.y());
  for (int n = 0; n < max_steps && cell != last; ++n) {
    if (supercover && t_max[0] == t_max[1] && step[0] != 0 && step[1] != 0) {
      if (!visit(cell.x() + step[0], cell.y()) || !visit(cell.x(), cell.y() + step[1])) return false;
      cell += Eigen::Vector2i(step[0], step[1]);
      t_max[0] += t_delta[0];
      t_max[1] += t_delta[1];
      ++n;  // two steps at once
    } else {
      const int i = t_max[0] < t_max[1] ? 0 : 1;
      cell[i] += step[i];
      t_max[i] += t_delta[i];
    }
    if (!visit(cell.x(), cell.y())) return false;
  }
  return true;
}

}  // namespace qaview::world::detail
