#pragma once
// The localization in front of an autonomy stack: every odometry message goes on with the
// pose the stack is to use, which is the odometry's own or, with SLAM, the odometry corrected
// by the surfel SLAM (which sees the scans first). The poses passed on stream to
// trajectory_est.tum, so that an interrupted run keeps them. With SLAM and a start hold
// (SurfelSlamConfig::start_hold_s), the robot stands still at its start until the SLAM's
// first 3D scan is in: the stack gets its goal, and drives, once registration corrects its pose.
#include <filesystem>
#include <fstream>
#include <optional>

#include "mapping/surfel_slam.hpp"
#include "tools/forwarding_autonomy.hpp"
#include "tools/run_record.hpp"

namespace crossbench::tools {

class LocalizedAutonomy : public ForwardingAutonomy {
 public:
  // `slam` may be null: the odometry goes on as it is.
  LocalizedAutonomy(robot::Autonomy& inner, mapping::SurfelSlam* slam,
                    const std::filesystem::path& estimate_file)
      : ForwardingAutonomy(inner), slam_(slam), estimate_(estimate_file) {}
  std::string name() const override { return slam_ ? inner_.name() + "+slam" : inner_.name(); }
  void start(const robot::MissionGoal& goal) override {
    if (slam_ && slam_->config().start_hold_s > 0.0)
      held_goal_ = goal;
    else
      inner_.start(goal);
  }
  robot::DriveCommand command(robot::TimeNs now) override {
    if (held_goal_) {
      if (hold_start_ < 0) hold_start_ = now;
      if (!slam_->started() &&
          now - hold_start_ < robot::from_seconds(slam_->config().start_hold_s)) {
        robot::DriveCommand stop;
        stop.stamp = now;
        return stop;
      }
      inner_.start(*held_goal_);
      held_goal_.reset();
    }
    return inner_.command(now);
  }
  void on_laser_scan(const robot::LaserScan& scan) override {
    if (slam_) slam_->on_laser_scan(scan);
    inner_.on_laser_scan(scan);
  }
  void on_odometry(const robot::Odometry& odometry) override {
    robot::Odometry localized = odometry;
    if (slam_) {
      slam_->on_odometry(odometry);
      localized.T_odom_base = slam_->T_map_odom() * odometry.T_odom_base;
    }
    estimate_ << tum_line(localized.stamp, localized.T_odom_base);
    inner_.on_odometry(localized);
  }
  void close() { estimate_.close(); }

 private:
  mapping::SurfelSlam* slam_;
  std::optional<robot::MissionGoal> held_goal_;  // until the SLAM has started
  robot::TimeNs hold_start_ = -1;
  std::ofstream estimate_;
};

}  // namespace crossbench::tools
