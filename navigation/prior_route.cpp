#include "navigation/prior_route.hpp"

#include "navigation/grid_astar.hpp"

namespace crossbench::navigation {

namespace {
CostMap prior_cost_map(const mapping::HeightGrid& prior, const mapping::CrossabilityLimits& limits,
                       const CostMapConfig& cost) {
  mapping::CrossabilityMap crossability(prior.window, limits);
  crossability.update_all(prior);
  // Where the image says nothing the route does not go: the prior is the robot's only word
  // on the ground beyond its sensors, and beyond the image may be the field's edge.
  CostMapConfig careful = cost;
  careful.unknown = UnknownPolicy::kPessimistic;
  return build_cost_map(prior, crossability, careful);
}
}  // namespace

PriorRoute::PriorRoute(const mapping::HeightGrid& prior, const mapping::CrossabilityLimits& limits,
                       const CostMapConfig& cost)
    : map_(prior_cost_map(prior, limits, cost)) {}

std::optional<std::vector<Eigen::Vector2d>> PriorRoute::route(const Eigen::Vector2d& from,
                                                              const Eigen::Vector2d& goal) const {
  const mapping::GridWindow& w = map_.window();
  const mapping::CellIndex a = w.cell_of(from.x(), from.y()), b = w.cell_of(goal.x(), goal.y());
  if (!w.contains(a) || !w.contains(b)) return std::nullopt;
  // The robot's own cell may read as lethal at this scale (a rock, a slope within it): it
  // stands there, so the route starts from it regardless.
  CostMap map = map_;
  map.set(a, 0.f);
  const auto path = plan_grid_path(map, a, b);
  if (!path) return std::nullopt;
  std::vector<Eigen::Vector2d> points{from};
  for (std::size_t i = 1; i + 1 < path->cells.size(); ++i)
    points.push_back(w.centre_of(path->cells[i]));
  points.push_back(goal);
  return points;
}

}  // namespace crossbench::navigation
