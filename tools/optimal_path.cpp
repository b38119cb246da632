#include "tools/optimal_path.hpp"

#include <algorithm>
#include <cmath>

#include "navigation/grid_astar.hpp"
#include "tools/map_truth.hpp"

namespace crossbench::tools {

std::optional<double> optimal_path_length(const sim::World& world, const Eigen::Vector2d& start,
                                          const std::vector<Eigen::Vector2d>& waypoints,
                                          const mapping::CrossabilityLimits& limits,
                                          const navigation::CostMapConfig& cost,
                                          double resolution_m) {
  if (waypoints.empty()) return 0.0;
  // A square over every point of the mission with 5 m to spare for detours.
  Eigen::Vector2d lo = start, hi = start;
  for (const auto& w : waypoints) {
    lo = lo.cwiseMin(w);
    hi = hi.cwiseMax(w);
  }
  const double side = (hi - lo).maxCoeff() + 10.0;
  const mapping::GridWindow window(resolution_m, static_cast<int>(std::ceil(side / resolution_m)),
                                   0.5 * (lo + hi));
  const MapTruth truth = true_heights(world, window);
  mapping::CrossabilityMap crossability(window, limits);
  crossability.update_all(truth.top);
  navigation::CostMapConfig config = cost;
  config.unknown = navigation::UnknownPolicy::kPessimistic;  // off the world: no way there
  const navigation::CostMap map = navigation::build_cost_map(truth.top, crossability, config);
  double length = 0.0;
  Eigen::Vector2d from = start;
  for (const auto& to : waypoints) {
    const auto path = navigation::plan_grid_path(map, window.cell_of(from.x(), from.y()),
                                                 window.cell_of(to.x(), to.y()));
    if (!path) return std::nullopt;
    length += path->length_m;
    from = to;
  }
  return length;
}

}  // namespace crossbench::tools
