#pragma once
// How a run ends: the reasons of the one documented vocabulary, and the monitor that watches
// ground truth for them.
#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <vector>

#include "robot/autonomy.hpp"
#include "robot/messages.hpp"
#include "robot/time.hpp"

namespace crossbench::sim {

enum class EndReason {
  kNone,
  kGoalReached,
  kTimeLimit,
  kTipOver,
  kCollision,
  kStuck,
  kInterrupted,
  kInvalidInput,
  kUnreachable,    // the autonomy gave up: no way to the goal on what it has seen
  kStoppedSafely,  // the autonomy stopped for a sensor that did not recover
  kArrivedOffGoal  // the autonomy stopped where it believed the goal was, off it in truth
};

std::string to_string(EndReason reason);
bool is_success(EndReason reason);

struct MissionConfig {
  std::vector<Eigen::Vector2d> waypoints;  // world frame, visited in order; the last is the goal
  double tolerance_m = 0.5;
  double time_limit_s = 120.0;
  std::optional<robot::OperatingArea> area;  // told to the autonomy; the verdicts ignore it
};

struct VerdictConfig {
  double tip_over_limit = 1.05;     // [rad] of roll or pitch (60 deg)
  double stuck_time_s = 10.0;       // commanded motion without progress for this long
  double stuck_progress_m = 0.25;   // moving this far, or
  double stuck_rotation = 0.35;     // turning this much [rad], counts as progress
  double commanded_linear = 0.05;   // [m/s]: below both, the robot holds still on purpose
  double commanded_angular = 0.05;  // [rad/s]
  bool collision_ends_run = true;   // the robot touching an object ends the run
};

class VerdictMonitor {
 public:
  VerdictMonitor(const MissionConfig& mission, const VerdictConfig& config);
  // Checks ground truth after a physics step; returns kNone while the run goes on.
  EndReason update(robot::TimeNs now, const Eigen::Isometry3d& T_world_base,
                   const robot::DriveCommand& command, const std::vector<int>& object_contacts);
  std::size_t waypoints_reached() const { return next_waypoint_; }
  int collided_object() const { return collided_object_; }

 private:
  MissionConfig mission_;
  VerdictConfig config_;
  std::size_t next_waypoint_ = 0;
  int collided_object_ = -1;
  robot::TimeNs anchor_time_ = 0;
  Eigen::Isometry3d anchor_pose_ = Eigen::Isometry3d::Identity();
  bool anchored_ = false;
};

}  // namespace crossbench::sim
