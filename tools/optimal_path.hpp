#pragma once
// The yardstick for a mission's path: the cost-optimal path that grid A* finds on the true
// map of the world (true heights, their crossability and drivability, the robot's
// footprint), through the waypoints in order.
#include <Eigen/Core>
#include <optional>
#include <vector>

#include "mapping/crossability.hpp"
#include "navigation/cost_map.hpp"
#include "sim/world.hpp"

namespace crossbench::tools {

// Length [m] of the optimal path from `start` through `waypoints`, nullopt if a leg has no
// path on the true map. `resolution_m` is the planning grid's cell.
std::optional<double> optimal_path_length(const sim::World& world, const Eigen::Vector2d& start,
                                          const std::vector<Eigen::Vector2d>& waypoints,
                                          const mapping::CrossabilityLimits& limits,
                                          const navigation::CostMapConfig& cost,
                                          double resolution_m = 0.1);

}  // namespace crossbench::tools
