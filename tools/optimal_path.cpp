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

std::optional<double> min_clearance(const sim::World& world,
                                    const std::vector<Eigen::Vector2d>& path, double radius_m,
                                    double obstacle_height_m) {
  if (path.empty()) return std::nullopt;
  constexpr double kResolution = 0.1, kReach = 3.0;
  Eigen::Vector2d lo = path.front(), hi = path.front();
  for (const auto& p : path) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const double side = (hi - lo).maxCoeff() + 2 * kReach + 1.0;
  const mapping::GridWindow w(kResolution, static_cast<int>(std::ceil(side / kResolution)),
                              0.5 * (lo + hi));
  const MapTruth truth = true_heights(world, w);
  // An obstacle cell: higher than the lowest ground nearby by the obstacle height.
  const std::vector<float> lowest = lowest_ground(truth, MapMetrics::kReliefRadius);
  std::vector<std::uint8_t> obstacle(w.cell_count(), 0);
  for (std::size_t i = 0; i < obstacle.size(); ++i) {
    obstacle[i] = truth.top.state[i] == mapping::HeightState::kKnown &&
                  truth.top.height[i] - lowest[i] >= obstacle_height_m;
  }
  std::optional<double> best;
  const int r = static_cast<int>(std::ceil(kReach / kResolution));
  for (std::size_t k = 0; k < path.size(); ++k) {
    const mapping::CellIndex pc = w.cell_of(path[k].x(), path[k].y());
    for (int dy = -r; dy <= r; ++dy) {
      for (int dx = -r; dx <= r; ++dx) {
        const mapping::CellIndex q{pc.x + dx, pc.y + dy};
        if (!w.contains(q) || !obstacle[w.index(q)]) continue;
        const double d = (w.centre_of(q) - path[k]).norm() - 0.5 * kResolution - radius_m;
        if (!best || d < *best) best = d;
      }
    }
  }
  return best;
}

}  // namespace crossbench::tools
