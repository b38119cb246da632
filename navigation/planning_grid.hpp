#pragma once
// The grid the navigator plans on: the local elevation map's known cells pooled to a coarser
// resolution (each cell takes the highest height under it, so obstacles never shrink) and
// its gaps filled from known cells within `fill_radius_m` (their mean). Occluded cells are
// left unknown: their heights are bounds or guesses, and the cost map's unknown policy says
// what to make of them. A rotating scanner
// leaves lines of returns with gaps between them that are wider than a 5 cm cell; the
// crossability of a cell needs every cell of its baselines, so planning on the raw map
// would see little but unknown.
#include "mapping/elevation_map.hpp"

namespace crossbench::navigation {

struct PlanningGridConfig {
  double resolution_m = 0.1;
  // Two cells at 10 cm. (It read 0.3 m, which the old rounding, floor(0.3 / 0.1) =
  // floor(2.9999999999999996), made two cells: the value the mission suite was tuned with.)
  double fill_radius_m = 0.2;
};

mapping::HeightGrid planning_grid(const mapping::HeightGrid& fine,
                                  const PlanningGridConfig& config);

}  // namespace crossbench::navigation
