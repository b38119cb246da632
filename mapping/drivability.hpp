#pragma once
// Drivability cost in the way of the mapping paper: height differences within the robot's
// footprint, at more than one scale. For each cell c and scale s with radius r_s,
//   D_s(c) = max h - min h over the square of cells within r_s of c,
//   cost(c) = sum_s w_s * min(1, D_s(c) / full_s),
// in [0, sum w_s]; the cell is lethal (+infinity) where the small scale's D exceeds
// lethal_step_m (a step the robot cannot take), and unknown (NaN) where any cell of the
// small square is unknown. Occluded cells count with their estimated heights. The small scale
// sees steps and rocks under a wheel; the large one sees slopes and rough patches under the
// whole robot.
#include <limits>
#include <vector>

#include "mapping/elevation_map.hpp"

namespace crossbench::mapping {

struct DrivabilityScale {
  double radius_m = 0.1;
  double full_cost_difference_m = 0.08;
  double weight = 0.5;
};

struct DrivabilityConfig {
  DrivabilityScale small{0.1, 0.08, 0.5};
  DrivabilityScale large{0.4, 0.3, 0.5};
  double lethal_step_m = 0.08;
};

constexpr float kLethalCost = std::numeric_limits<float>::infinity();

// The cost of every cell of the height grid, in its storage order.
std::vector<float> drivability_cost(const HeightGrid& heights, const DrivabilityConfig& config);

}  // namespace crossbench::mapping
