#pragma once
// Yardsticks for a mission's path. The first: the cost-optimal path that grid A* finds on the true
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

// The smallest distance between the robot's footprint (a disc of `radius_m` round the base)
// and a static obstacle (a surface rising `obstacle_height_m` over the ground beside it)
// along `path`, on a 0.1 m grid; nullopt when no obstacle is within 3 m of the path.
std::optional<double> min_clearance(const sim::World& world,
                                    const std::vector<Eigen::Vector2d>& path, double radius_m,
                                    double obstacle_height_m);

}  // namespace crossbench::tools
