#include "tools/go_to_goal.hpp"

#include <algorithm>
#include <cmath>

namespace crossbench::tools {

void GoToGoal::start(const robot::MissionGoal& goal) {
  goal_ = goal;
  next_ = 0;
}

robot::DriveCommand GoToGoal::command(robot::TimeNs now) {
  robot::DriveCommand cmd;
  cmd.stamp = now;
  const Eigen::Vector2d p = odometry_.T_odom_base.translation().head<2>();
  // Intermediate waypoints are passed within the tolerance; the last one is aimed at more
  // closely, so that odometry error does not leave the true position outside the tolerance.
  while (next_ < goal_.waypoints.size()) {
    const bool last = next_ + 1 == goal_.waypoints.size();
    const double reach = last ? 0.3 * goal_.tolerance : goal_.tolerance;
    if ((goal_.waypoints[next_] - p).norm() > reach) break;
    ++next_;
  }
  if (next_ >= goal_.waypoints.size()) return cmd;  // there: hold still
  const Eigen::Vector2d to_goal = goal_.waypoints[next_] - p;
  const Eigen::Matrix3d R = odometry_.T_odom_base.linear();
  const double yaw = std::atan2(R(1, 0), R(0, 0));
  const double error = std::remainder(std::atan2(to_goal.y(), to_goal.x()) - yaw, 2.0 * M_PI);
  cmd.angular =
      std::clamp(config_.heading_gain * error, -config_.max_yaw_rate, config_.max_yaw_rate);
  if (std::abs(error) < config_.turn_in_place_above) {
    const bool last = next_ + 1 == goal_.waypoints.size();
    const double slow =
        last ? std::clamp(to_goal.norm() / config_.slow_down_distance_m, 0.15, 1.0) : 1.0;
    cmd.linear = config_.max_speed_mps * slow * std::cos(error);
  }
  return cmd;
}

}  // namespace crossbench::tools
