#pragma once
// An autonomy stack that hands every message to an inner one and passes on its commands and
// verdicts: the base of the wrappers that tools/run_command.cpp puts round a stack, each of
// which overrides what it adds.
#include "robot/autonomy.hpp"

namespace crossbench::tools {

class ForwardingAutonomy : public robot::Autonomy {
 public:
  explicit ForwardingAutonomy(robot::Autonomy& inner) : inner_(inner) {}
  std::string name() const override { return inner_.name(); }
  void start(const robot::MissionGoal& goal) override { inner_.start(goal); }
  void on_laser_scan(const robot::LaserScan& scan) override { inner_.on_laser_scan(scan); }
  void on_odometry(const robot::Odometry& odometry) override { inner_.on_odometry(odometry); }
  void on_imu(const robot::Imu& imu) override { inner_.on_imu(imu); }
  void on_sensor_status(const robot::SensorStatus& status) override {
    inner_.on_sensor_status(status);
  }
  robot::DriveCommand command(robot::TimeNs now) override { return inner_.command(now); }
  std::optional<std::string> gave_up() const override { return inner_.gave_up(); }
  std::optional<std::string> stopped_safely() const override { return inner_.stopped_safely(); }
  bool arrived() const override { return inner_.arrived(); }

 protected:
  robot::Autonomy& inner_;
};

}  // namespace crossbench::tools
