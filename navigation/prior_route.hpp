#pragma once
// The route on a coarse prior map, as the mapping paper's field test was given one: a
// low-resolution elevation image of the field (its origin and cell size in its window),
// known before the robot sets out. The navigator plans on it for the way beyond its local
// map, which sees a dozen metres: the local plan then heads for where the prior's route
// leaves the local map, not for where the straight line to the goal does.
#include <Eigen/Core>
#include <optional>
#include <vector>

#include "mapping/crossability.hpp"
#include "mapping/elevation_map.hpp"
#include "navigation/cost_map.hpp"

namespace crossbench::navigation {

class PriorRoute {
 public:
  // The prior's cost map from its heights, by the same crossability limits and cost rules as
  // the local map, but with cells the image has no data for ruled out (pessimistic).
  PriorRoute(const mapping::HeightGrid& prior, const mapping::CrossabilityLimits& limits,
             const CostMapConfig& cost);
  // The cost-optimal route from `from` to `goal` over the prior (cell centres, `from` first
  // and `goal` last); nullopt when either lies outside it or the prior shows no way.
  std::optional<std::vector<Eigen::Vector2d>> route(const Eigen::Vector2d& from,
                                                    const Eigen::Vector2d& goal) const;

 private:
  CostMap map_;
};

}  // namespace crossbench::navigation
