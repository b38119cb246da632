#pragma once
// The cells that a beam's ground track crosses, in order (Amanatides and Woo's traversal):
// `visit(cell, t_in, t_out)` is called with the beam parameters (0 at the start, 1 at the
// end) where the track enters and leaves the cell, and stops the walk by returning false.
#include <algorithm>
#include <cmath>
#include <limits>

#include "mapping/grid_window.hpp"

namespace crossbench::mapping {

// Narrows [t_begin, t_end] to the part of the track inside the window (Liang-Barsky);
// returns false if none is.
inline bool clip_to_window(const GridWindow& grid, double x0, double y0, double x1, double y1,
                           double& t_begin, double& t_end) {
  const double res = grid.resolution();
  // A hair inside the window's edges, so that the clipped ends fall in its cells.
  const double lo_x = grid.origin().x * res + 1e-9,
               hi_x = (grid.origin().x + grid.cells()) * res - 1e-9;
  const double lo_y = grid.origin().y * res + 1e-9,
               hi_y = (grid.origin().y + grid.cells()) * res - 1e-9;
  const double d[2] = {x1 - x0, y1 - y0};
  const double p0[2] = {x0, y0};
  const double lo[2] = {lo_x, lo_y}, hi[2] = {hi_x, hi_y};
  for (int k = 0; k < 2; ++k) {
    if (d[k] == 0.0) {
      if (p0[k] < lo[k] || p0[k] > hi[k]) return false;
      continue;
    }
    double ta = (lo[k] - p0[k]) / d[k], tb = (hi[k] - p0[k]) / d[k];
    if (ta > tb) std::swap(ta, tb);
    t_begin = std::max(t_begin, ta);
    t_end = std::min(t_end, tb);
  }
  return t_begin <= t_end;
}

template <typename Visit>
void for_each_beam_cell(const GridWindow& grid, double x0, double y0, double x1, double y1,
                        double t_begin, double t_end, Visit&& visit) {
  const double dx = x1 - x0, dy = y1 - y0;
  const double sx = x0 + t_begin * dx, sy = y0 + t_begin * dy;
  CellIndex c = grid.cell_of(sx, sy);
  const CellIndex last = grid.cell_of(x0 + t_end * dx, y0 + t_end * dy);
  const double res = grid.resolution();
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const int step_x = dx > 0 ? 1 : -1, step_y = dy > 0 ? 1 : -1;
  const double dt_x = dx != 0 ? res / std::abs(dx) : kInf;
  const double dt_y = dy != 0 ? res / std::abs(dy) : kInf;
  const double edge_x = (c.x + (dx > 0 ? 1 : 0)) * res;
  const double edge_y = (c.y + (dy > 0 ? 1 : 0)) * res;
  double next_x = dx != 0 ? (edge_x - x0) / dx : kInf;
  double next_y = dy != 0 ? (edge_y - y0) / dy : kInf;
  double t = t_begin;
  // The walk is bounded by the cells between the two ends, in case rounding misses `last`.
  int remaining = std::abs(last.x - c.x) + std::abs(last.y - c.y) + 1;
  while (remaining-- > 0) {
    const double t_out = std::min({next_x, next_y, t_end});
    if (!visit(c, t, t_out)) return;
    if (c == last) return;
    if (next_x < next_y) {
      c.x += step_x;
      t = next_x;
      next_x += dt_x;
    } else {
      c.y += step_y;
      t = next_y;
      next_y += dt_y;
    }
  }
}

}  // namespace crossbench::mapping
