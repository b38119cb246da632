#pragma once
// Cost-optimal paths on a cost map: A* over the 8-connected grid. A step from a cell to a
// neighbour along heading k costs its length times (1 + the cost of the cell entered), and
// is allowed only if the cell entered allows heading k (crossability) and is not lethal.
// The heuristic, the octile distance to the goal, never overestimates (every step costs at
// least its length), so the path is cost-optimal; with `dijkstra` the heuristic is zero.
#include <Eigen/Core>
#include <optional>
#include <vector>

#include "navigation/cost_map.hpp"

namespace crossbench::navigation {

struct GridPath {
  std::vector<mapping::CellIndex> cells;  // start to goal
  double cost = 0.0;                      // sum of the step costs [m]
  double length_m = 0.0;
  std::size_t expanded = 0;  // nodes taken off the open list
};

struct AStarOptions {
  bool dijkstra = false;
  std::size_t max_expansions = 0;  // 0: no limit
};

// nullopt when the goal cannot be reached (or the start or goal cell is lethal / outside).
std::optional<GridPath> plan_grid_path(const CostMap& map, mapping::CellIndex start,
                                       mapping::CellIndex goal, const AStarOptions& options = {});

// The same search with the robot's heading (0..7, as the crossability maps number them) as
// part of the state, for maps that forbid some headings: the robot moves only along its
// heading into a cell that allows it, and turns in place by 45 deg at a time, only into
// headings its cell allows, at `turn_cost_m` (times 1 + the cell's cost) per turn. So a path
// never sweeps through a forbidden heading, as the 8-connected search's zigzags across a
// slope do (south-east, south-east, west: followed, the robot faces south). The start cell's
// own heading is taken as allowed (the robot stands there). The heuristic is the same.
std::optional<GridPath> plan_heading_path(const CostMap& map, mapping::CellIndex start,
                                          int start_heading, mapping::CellIndex goal,
                                          double turn_cost_m, const AStarOptions& options = {});

// Whether a robot driving `cells` from `start_heading` turns at some cell through a heading
// that cell forbids, whichever way it turns.
bool turns_through_forbidden(const CostMap& map, const std::vector<mapping::CellIndex>& cells,
                             int start_heading);

// The cost of following `cells` (each an 8-neighbour of the one before) on `map`, by the
// planner's own step costs; nullopt when a step leaves the map, enters a lethal cell or a
// cell that forbids its heading. How the navigator judges whether its current path got worse.
std::optional<double> grid_path_cost(const CostMap& map,
                                     const std::vector<mapping::CellIndex>& cells);

}  // namespace crossbench::navigation
