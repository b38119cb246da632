#pragma once
// A plain go-to-goal controller on the robot's odometry: turn towards the next waypoint,
// drive, slow down near it. It stands in for the navigation stack until that lands.
#include <Eigen/Core>

#include "robot/autonomy.hpp"

namespace crossbench::tools {

struct GoToGoalConfig {
  double max_speed_mps = 0.6;
  double max_yaw_rate = 0.8;          // [rad/s]
  double heading_gain = 1.5;          // yaw rate per rad of heading error [1/s]
  double turn_in_place_above = 0.6;   // [rad]: larger heading errors are turned out first
  double slow_down_distance_m = 1.5;  // speed falls linearly within this distance of the goal
};

class GoToGoal : public robot::Autonomy {
 public:
  explicit GoToGoal(const GoToGoalConfig& config) : config_(config) {}
  std::string name() const override { return "go_to_goal"; }
  void start(const robot::MissionGoal& goal) override;
  void on_odometry(const robot::Odometry& odometry) override { odometry_ = odometry; }
  robot::DriveCommand command(robot::TimeNs now) override;
  bool arrived() const override {
    return !goal_.waypoints.empty() && next_ >= goal_.waypoints.size();
  }

 private:
  GoToGoalConfig config_;
  robot::MissionGoal goal_;
  std::size_t next_ = 0;
  robot::Odometry odometry_;
};

}  // namespace crossbench::tools
