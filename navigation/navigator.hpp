#pragma once
// The bench's own autonomy stack, behind the one Autonomy interface: it builds the maps from
// its scanner and odometry, plans a cost-optimal path on the local elevation map pooled to
// the planning resolution (grid A* on the cost map of its crossability), follows it, and plans
// again every `replan_period_s`; the new plan replaces the path when the path turned lethal or
// forbidden on the new map or the new plan is clearly cheaper. A goal beyond the local map is
// planned to towards the map's edge on the line to it (unknown ground is optimistic by default).
// Waypoints are visited in order.
#include <Eigen/Core>
#include <deque>
#include <memory>
#include <optional>
#include <string>

#include "mapping/map_builder.hpp"
#include "navigation/cost_map.hpp"
#include "navigation/grid_astar.hpp"
#include "navigation/ompl_planner.hpp"
#include "navigation/path_follower.hpp"
#include "navigation/planning_grid.hpp"
#include "navigation/prior_route.hpp"
#include "navigation/sensor_health.hpp"
#include "robot/autonomy.hpp"

namespace crossbench::navigation {

struct NavigatorConfig {
  PlanningGridConfig grid;
  // A coarse prior map of the field, if the mission gives one: a goal beyond the local map is
  // then approached along the prior's route, not along the straight line.
  std::shared_ptr<const PriorRoute> prior;
  // nullopt: grid A*; else an OMPL planner on the same cost map (the hysteresis below
  // compares an OMPL plan with the rest of the path on the objective's cost).
  std::optional<OmplPlannerConfig> ompl;
  CostMapConfig cost;
  FollowerConfig follow;
  double replan_period_s = 1.0;
  // A new plan replaces the current path only if it costs less than this fraction of what
  // the rest of the current path costs on the new map (plus a straight line on to the new
  // target), or if the current path turned lethal or forbidden: otherwise a robot weaves
  // between near-equal plans as small map changes tip the balance.
  double switch_fraction = 0.85;
  // A turn in place by 45 deg, as metres of driving, where the planner keeps the heading as
  // state (see plan_heading_path): about the arc a wheel of a 0.5 m track sweeps.
  double turn_cost_m = 0.2;
  // Planning fails this many times in a row: the goal is declared unreachable.
  int failures_before_unreachable = 5;
  // The scanners' health from their data: degraded, drive at this fraction of the speed;
  // failed, stop and wait; failed for longer than recovery_timeout_s, stop for good.
  SensorHealthConfig health;
  double degraded_speed_fraction = 0.5;
  double recovery_timeout_s = 10.0;
  // Stuck: driving (|linear| at least stuck_min_speed_mps, one way) for the last
  // stuck_window_s, and the pose the navigator is given moved less than stuck_progress_m
  // over that time. With SLAM that pose sees wheels that slip; with wheel odometry alone only
  // wheels that stall. Then back off, learn and plan again: stuck while climbing, slopes
  // within learned_climb_margin_deg of the pitch are not tried again (the ground gives less
  // grip than the climb limit assumed); else the spot ahead is taken as an obstacle that the
  // scanner does not see. After max_recoveries on the way to one waypoint: unreachable.
  double stuck_window_s = 4.0;
  double stuck_min_speed_mps = 0.1;
  double stuck_progress_m = 0.15;
  double back_off_m = 0.5;
  double back_off_speed_mps = 0.2;
  int max_recoveries = 4;
  double climbing_pitch_deg = 8.0;  // pitched up more than this along the motion: climbing
  double learned_climb_margin_deg = 2.0;
  double obstacle_ahead_m = 0.6;  // where the unseen obstacle is taken to be, from the base
  double obstacle_radius_m = 0.35;
  // A pose that lands further than this from where the last pose and the twist between the
  // two put it has jumped: the localization corrected itself at once (a loop closure). The
  // local maps start again (MapBuilder::restart_local_maps) and the robot stands for
  // remap_hold_s, about one 3D scan, before it plans on what it sees from the corrected pose.
  // The surfel SLAM's corrections scan by scan stayed under 5.1 cm on slam_loop seeds 1 and
  // 5; its loop closures there jumped the pose by 0.42 and 0.68 m.
  double jump_m = 0.10;
  double jump_rad = 0.03490658503988659;  // 2 deg of heading
  double remap_hold_s = 1.0;
  // The base stays this far inside the mission's area (MissionGoal::area): the rover's
  // half-length to its tyres' fronts (0.28 + 0.17 m) and half a planning cell.
  double area_margin_m = 0.5;
};

// One recovery from being stuck: when, where, and what was learned.
struct Recovery {
  robot::TimeNs stamp = 0;
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
  std::string learned;
};

struct NavigatorStats {
  std::size_t plans = 0;
  std::size_t kept = 0;  // plans that kept the current path (not better enough)
  std::size_t failed_plans = 0;
  std::size_t heading_plans = 0;  // plans made again with the heading as state
  std::size_t pose_jumps = 0;     // the pose given jumped: local maps started again
  // Wall-clock figures only; never used to decide anything.
  double maps_cpu_s = 0.0;      // scans and odometry into the maps, composites brought up
  double planning_cpu_s = 0.0;  // planning grid, cost map, planner
  double control_cpu_s = 0.0;   // the path follower
  double last_path_length_m = 0.0;
};

// One plan as made: when, towards which waypoint, and the path (empty when none was found).
struct PlanRecord {
  robot::TimeNs stamp = 0;
  std::size_t waypoint = 0;
  std::vector<Eigen::Vector2d> path;
};

class Navigator : public robot::Autonomy {
 public:
  Navigator(const NavigatorConfig& config, mapping::MapBuilder& maps);
  std::string name() const override { return "navigator"; }
  void start(const robot::MissionGoal& goal) override;
  void on_laser_scan(const robot::LaserScan& scan) override;
  void on_odometry(const robot::Odometry& odometry) override;
  robot::DriveCommand command(robot::TimeNs now) override;

  // Why the navigator gave up, once it has, else nullopt.
  std::optional<std::string> gave_up() const override { return gave_up_; }
  std::optional<std::string> stopped_safely() const override { return stopped_safely_; }
  bool arrived() const override { return arrived_; }
  // The scanners' state changes as the navigator judged them from the data.
  const std::vector<HealthEvent>& health_events() const { return health_.events(); }
  const NavigatorStats& stats() const { return stats_; }
  const std::vector<Eigen::Vector2d>& path() const { return follower_.path(); }
  // Every plan of the run, in order: what the run record draws and writes.
  const std::vector<PlanRecord>& plans() const { return plans_; }
  const std::vector<Recovery>& recoveries() const { return recoveries_; }

 private:
  bool plan(const Eigen::Vector2d& goal, robot::TimeNs now);
  // The plan being followed no longer counts for the hysteresis (the follower keeps it).
  void forget_planned_path();
  bool keep_current(const CostMap& map, const GridPath& fresh, const Eigen::Vector2d& here,
                    const Eigen::Vector2d& target) const;
  // The same choice for an OMPL plan, on the objective's cost (ompl_path_cost).
  bool keep_current_ompl(const CostMap& map, const std::vector<Eigen::Vector3d>& fresh,
                         const Eigen::Vector2d& here, const Eigen::Vector2d& target) const;
  // Whether the last stuck_window_s of driving made less progress than stuck_progress_m
  // (drops the positions older than that window).
  bool stuck(robot::TimeNs now);
  // Backs off and learns from being stuck; false when the recoveries are used up.
  bool recover(robot::TimeNs now, double commanded_linear);
  // The correction T_corrected_map by which `next` jumped from where the last pose and the
  // twist put it, if it jumped by more than jump_m or jump_rad.
  std::optional<Eigen::Isometry3d> jump_to(const robot::Odometry& next) const;

  NavigatorConfig config_;
  mapping::MapBuilder& maps_;
  PathFollower follower_;
  robot::MissionGoal goal_;
  std::size_t next_ = 0;
  robot::Odometry odometry_;
  bool have_odometry_ = false;
  robot::TimeNs last_plan_ = -1;
  std::vector<mapping::CellIndex> current_cells_;  // the path being followed, as planned
  std::vector<Eigen::Vector3d> current_poses_;     // the same for an OMPL plan (x, y, yaw)
  int failures_ = 0;
  std::optional<std::string> gave_up_;
  std::optional<std::string> stopped_safely_;
  bool arrived_ = false;  // standing where the pose it is given puts the last waypoint
  SensorHealthMonitor health_;
  robot::TimeNs failed_since_ = -1;
  NavigatorStats stats_;
  std::vector<PlanRecord> plans_;
  // The positions the navigator was given while driving, oldest first (see stuck()).
  std::deque<std::pair<robot::TimeNs, Eigen::Vector2d>> driven_;
  robot::TimeNs driving_since_ = -1;  // every command since then drove (see stuck())
  double last_linear_ = 0.0;
  robot::TimeNs backing_off_until_ = -1;
  robot::TimeNs remapping_until_ = -1;  // standing after a pose jump (see jump_m)
  double back_off_direction_ = -1.0;    // against the motion that got stuck
  int recoveries_here_ = 0;             // towards the current waypoint
  double learned_climb_rad_ = 1e9;
  std::vector<Eigen::Vector3d> unseen_obstacles_;  // x, y, radius
  std::vector<Recovery> recoveries_;
};

}  // namespace crossbench::navigation
