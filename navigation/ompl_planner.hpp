#pragma once
// Sampling-based planning on the cost map with OMPL (kept inside the .cpp: OMPL's headers
// stay out of every public header). Single-threaded planners whose termination is counted in
// iterations, never in wall time, with OMPL's generator seeded from the scenario, so a plan
// depends on its inputs only:
//   - RRT*, Informed RRT* and BIT*;
//   - motion `skid_steer`: straight segments, turned onto on the spot (positions only; the
//     heading of a segment is its direction), or `dubins`: a car's forward arcs of at least
//     `turning_radius_m` in SE(2), with RRT* only (Informed RRT* and BIT* need a symmetric
//     distance, which Dubins paths are not);
//   - validity: every state on a motion lies on a cell that is not lethal (the cost map's
//     inflation is the footprint) and that allows the heading the robot drives there
//     (crossability: a ramp along its slope only, a step downwards only);
//   - objective: the integral of (1 + drivability cost) along the path, the grid A*'s cost,
//     with its admissible heuristic (the straight-line distance), so Informed RRT* and BIT*
//     can focus their search.
#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <vector>

#include "navigation/cost_map.hpp"

namespace crossbench::navigation {

enum class OmplPlannerType { kRrtStar, kInformedRrtStar, kBitStar };
enum class OmplMotion { kSkidSteer, kDubins };

struct OmplPlannerConfig {
  OmplPlannerType type = OmplPlannerType::kInformedRrtStar;
  OmplMotion motion = OmplMotion::kSkidSteer;
  unsigned iterations = 3000;     // the budget: planner iterations, not seconds
  double range_m = 1.5;           // longest edge RRT* adds (BIT* ignores it)
  double turning_radius_m = 0.6;  // dubins only
  double goal_tolerance_m = 0.2;  // planar distance to the goal that counts as there
  std::uint32_t seed = 1;         // OMPL's generator, seeded before the first plan
};

struct OmplPath {
  std::vector<Eigen::Vector3d> poses;  // x, y, yaw, densely interpolated (about a cell apart)
  double cost = 0.0;                   // the objective's cost [m]
  double length_m = 0.0;
  unsigned iterations = 0;  // how many the planner ran
};

// A path from `start` (x, y, yaw) to within the tolerance of `goal` on `map`, or nullopt if
// the budget found none. Both ends must lie on the map. Throws std::invalid_argument for
// dubins motion with another planner than RRT*.
std::optional<OmplPath> plan_ompl_path(const CostMap& map, const Eigen::Vector3d& start,
                                       const Eigen::Vector2d& goal,
                                       const OmplPlannerConfig& config);

// The objective's cost of a path given as dense poses (x, y, yaw, as OmplPath holds them) on
// `map`: the integral of (1 + drivability cost) along it, each segment at the mean of its
// ends; nullopt if a pose lies off the map, on a lethal cell or where its heading may not go.
// What the navigator weighs a path it follows against a fresh plan with.
std::optional<double> ompl_path_cost(const CostMap& map, const std::vector<Eigen::Vector3d>& poses);

}  // namespace crossbench::navigation
