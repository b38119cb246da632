#pragma once
// The localization in front of an autonomy stack: every odometry message goes on with the
// pose the stack is to use, which is the odometry's own or, with SLAM, the odometry corrected
// by the surfel SLAM (which sees the scans first). The poses passed on stream to
// trajectory_est.tum, so that an interrupted run keeps them.
#include <chrono>
#include <filesystem>
#include <fstream>
#include <optional>

#include "mapping/surfel_slam.hpp"
#include "robot/autonomy.hpp"
#include "tools/run_record.hpp"

namespace crossbench::tools {

class LocalizedAutonomy : public robot::Autonomy {
 public:
  // `slam` may be null: the odometry goes on as it is.
  LocalizedAutonomy(robot::Autonomy& inner, mapping::SurfelSlam* slam,
                    const std::filesystem::path& estimate_file)
      : inner_(inner), slam_(slam), estimate_(estimate_file) {}
  std::string name() const override { return slam_ ? inner_.name() + "+slam" : inner_.name(); }
  void start(const robot::MissionGoal& goal) override { inner_.start(goal); }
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
  void on_imu(const robot::Imu& imu) override { inner_.on_imu(imu); }
  void on_sensor_status(const robot::SensorStatus& status) override {
    inner_.on_sensor_status(status);
  }
  robot::DriveCommand command(robot::TimeNs now) override { return inner_.command(now); }
  std::optional<std::string> gave_up() const override { return inner_.gave_up(); }
  std::optional<std::string> stopped_safely() const override { return inner_.stopped_safely(); }
  void close() { estimate_.close(); }

 private:
  robot::Autonomy& inner_;
  mapping::SurfelSlam* slam_;
  std::ofstream estimate_;
};

}  // namespace crossbench::tools
