#pragma once
// An autonomy stack with the maps of Mapping I built beside it: every message goes to the
// map builder and to the inner stack, whose commands drive the robot. It stands in for the
// navigator, which will read the maps itself.
#include "mapping/map_builder.hpp"
#include "tools/forwarding_autonomy.hpp"

namespace crossbench::tools {

class MappedAutonomy : public ForwardingAutonomy {
 public:
  MappedAutonomy(robot::Autonomy& inner, mapping::MapBuilder& maps)
      : ForwardingAutonomy(inner), maps_(maps) {}
  std::string name() const override { return inner_.name() + "+maps"; }
  void on_laser_scan(const robot::LaserScan& scan) override {
    maps_.on_laser_scan(scan);
    inner_.on_laser_scan(scan);
  }
  void on_odometry(const robot::Odometry& odometry) override {
    maps_.on_odometry(odometry);
    inner_.on_odometry(odometry);
  }

 private:
  mapping::MapBuilder& maps_;
};

}  // namespace crossbench::tools
