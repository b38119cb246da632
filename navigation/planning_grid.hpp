#pragma once
// The grid the navigator plans on: the local elevation map pooled to a coarser resolution
// (each cell takes the highest known height under it, so obstacles never shrink) and its
// gaps filled from known cells within `fill_radius_m` (their mean). A rotating scanner
// leaves lines of returns with gaps between them that are wider than a 5 cm cell; the
// crossability of a cell needs every cell of its baselines, so planning on the raw map
// would see little but unknown.
#include "mapping/elevation_map.hpp"

namespace crossbench::navigation {

struct PlanningGridConfig {
  double resolution_m = 0.1;
  double fill_radius_m = 0.3;
};

mapping::HeightGrid planning_grid(const mapping::HeightGrid& fine,
                                  const PlanningGridConfig& config);

}  // namespace crossbench::navigation
