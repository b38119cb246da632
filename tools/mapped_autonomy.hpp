#pragma once
// An autonomy stack with the maps of Mapping I built beside it: every message goes to the
// map builder and to the inner stack, whose commands drive the robot. It stands in for the
// navigator, which will read the maps itself.
#include "mapping/map_builder.hpp"
#include "robot/autonomy.hpp"

namespace crossbench::tools {

class MappedAutonomy : public robot::Autonomy {
 public:
  MappedAutonomy(robot::Autonomy& inner, mapping::MapBuilder& maps) : inner_(inner), maps_(maps) {}
  std::string name() const override { return inner_.name() + "+maps"; }
  void start(const robot::MissionGoal& goal) override { inner_.start(goal); }
  void on_laser_scan(const robot::LaserScan& scan) override {
    maps_.on_laser_scan(scan);
    inner_.on_laser_scan(scan);
  }
  void on_odometry(const robot::Odometry& odometry) override {
    maps_.on_odometry(odometry);
    inner_.on_odometry(odometry);
  }
  void on_imu(const robot::Imu& imu) override { inner_.on_imu(imu); }
  void on_sensor_status(const robot::SensorStatus& status) override {
    inner_.on_sensor_status(status);
  }
  robot::DriveCommand command(robot::TimeNs now) override { return inner_.command(now); }
  std::optional<std::string> gave_up() const override { return inner_.gave_up(); }
  std::optional<std::string> stopped_safely() const override { return inner_.stopped_safely(); }

 private:
  robot::Autonomy& inner_;
  mapping::MapBuilder& maps_;
};

}  // namespace crossbench::tools
