#include "sim/verdicts.hpp"

#include <algorithm>
#include <cmath>

namespace crossbench::sim {

std::string to_string(EndReason reason) {
  switch (reason) {
    case EndReason::kNone:
      return "none";
    case EndReason::kGoalReached:
      return "goal_reached";
    case EndReason::kTimeLimit:
      return "time_limit";
    case EndReason::kTipOver:
      return "tip_over";
    case EndReason::kCollision:
      return "collision";
    case EndReason::kStuck:
      return "stuck";
    case EndReason::kInterrupted:
      return "interrupted";
    case EndReason::kInvalidInput:
      return "invalid_input";
    case EndReason::kStoppedSafely:
      return "stopped_safely";
    case EndReason::kUnreachable:
      return "unreachable";
    case EndReason::kArrivedOffGoal:
      return "arrived_off_goal";
  }
  return "none";
}

bool is_success(EndReason reason) { return reason == EndReason::kGoalReached; }

VerdictMonitor::VerdictMonitor(const MissionConfig& mission, const VerdictConfig& config)
    : mission_(mission), config_(config) {}

EndReason VerdictMonitor::update(robot::TimeNs now, const Eigen::Isometry3d& T_world_base,
                                 const robot::DriveCommand& command,
                                 const std::vector<int>& object_contacts) {
  const Eigen::Vector3d up_in_base = T_world_base.linear().transpose().col(2);
  // Roll and pitch from the world's up axis seen in the base frame: free of yaw.
  const double roll = std::atan2(up_in_base.y(), up_in_base.z());
  const double pitch = std::asin(std::clamp(-up_in_base.x(), -1.0, 1.0));
  if (std::abs(roll) > config_.tip_over_limit || std::abs(pitch) > config_.tip_over_limit) {
    return EndReason::kTipOver;
  }
  if (config_.collision_ends_run && !object_contacts.empty()) {
    collided_object_ = object_contacts.front();
    return EndReason::kCollision;
  }
  const Eigen::Vector2d p = T_world_base.translation().head<2>();
  while (next_waypoint_ < mission_.waypoints.size() &&
         (p - mission_.waypoints[next_waypoint_]).norm() <= mission_.tolerance_m) {
    ++next_waypoint_;
  }
  if (!mission_.waypoints.empty() && next_waypoint_ == mission_.waypoints.size())
    return EndReason::kGoalReached;
  if (robot::to_seconds(now) >= mission_.time_limit_s) return EndReason::kTimeLimit;

  const bool commanded = std::abs(command.linear) > config_.commanded_linear ||
                         std::abs(command.angular) > config_.commanded_angular;
  const auto yaw = [](const Eigen::Isometry3d& T) {
    return std::atan2(T.linear()(1, 0), T.linear()(0, 0));
  };
  if (!commanded || !anchored_) {
    anchored_ = commanded;
    anchor_pose_ = T_world_base;
    anchor_time_ = now;
    return EndReason::kNone;
  }
  const double moved = (T_world_base.translation() - anchor_pose_.translation()).norm();
  const double turned = std::abs(std::remainder(yaw(T_world_base) - yaw(anchor_pose_), 2.0 * M_PI));
  if (moved >= config_.stuck_progress_m || turned >= config_.stuck_rotation) {
    anchor_pose_ = T_world_base;
    anchor_time_ = now;
  } else if (robot::to_seconds(now - anchor_time_) >= config_.stuck_time_s) {
    return EndReason::kStuck;
  }
  return EndReason::kNone;
}

}  // namespace crossbench::sim
