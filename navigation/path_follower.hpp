#pragma once
// Pure pursuit along a planned path: steer towards the point `lookahead_m` ahead on the
// path, within the robot's speed and yaw-rate limits; slow down in turns (the yaw rate the
// curvature asks for stays under the limit, and speed falls with curvature), on costly
// ground and near the goal; turn on the spot when the path lies behind; stop within the
// goal tolerance.
#include <Eigen/Core>
#include <functional>
#include <vector>

#include "robot/messages.hpp"

namespace crossbench::navigation {

struct FollowerConfig {
  double max_speed_mps = 0.6;
  double max_yaw_rate = 0.8;  // [rad/s]
  double lookahead_m = 0.6;
  // At speed the lookahead grows to this many seconds of travel at the last commanded speed:
  // a short one makes a fast robot weave round each replan's small changes.
  double lookahead_time_s = 0.6;
  double turn_in_place_above = 1.0;   // [rad] of heading error to the lookahead point
  double curvature_slowdown_m = 1.0;  // v = v_max / (1 + this * |curvature|)
  double cost_slowdown = 1.0;         // v /= 1 + this * cost of the ground under the robot
  double slow_down_distance_m = 1.0;  // speed falls linearly within this of the goal
  double min_speed_mps = 0.05;
  double goal_tolerance_m = 0.3;
};

class PathFollower {
 public:
  explicit PathFollower(const FollowerConfig& config) : config_(config) {}
  void set_path(std::vector<Eigen::Vector2d> path);
  const std::vector<Eigen::Vector2d>& path() const { return path_; }
  // `cost(x, y)`: drivability cost under the robot (0 when unknown); may be empty.
  robot::DriveCommand command(const Eigen::Vector3d& x_y_yaw,
                              const std::function<double(const Eigen::Vector2d&)>& cost = {});
  bool at_goal(const Eigen::Vector2d& xy) const;
  // Distance from the robot to the nearest point of the path, and progress along it [m].
  double cross_track_m() const { return cross_track_; }
  double progress_m() const { return progress_; }

 private:
  FollowerConfig config_;
  std::vector<Eigen::Vector2d> path_;
  std::vector<double> along_;  // arc length at each vertex
  std::size_t segment_ = 0;    // the robot never goes back along the path
  double last_speed_ = 0.0;    // of the last command [m/s]
  double cross_track_ = 0.0, progress_ = 0.0;
};

}  // namespace crossbench::navigation
