#include "tools/navigator_setup.hpp"

#include <algorithm>
#include <memory>

#include "tools/prior_map.hpp"

namespace crossbench::tools {

std::vector<mapping::SensorMount> sensor_mounts(const Scenario& scenario) {
  std::vector<mapping::SensorMount> mounts;
  for (std::size_t i = 0; i < scenario.simulation.lasers.size(); ++i) {
    const auto& laser = scenario.simulation.lasers[i];
    const SensorGeometry& geometry = scenario.sensor_geometry[i];
    mapping::SensorMount m;
    m.name = laser.name;
    m.T_base_sensor = scenario.robot.T_base_link(laser.mount_link).value() * laser.T_mount_sensor;
    m.range_sigma_m = laser.sigma_near_m;
    m.neighbour_stride = laser.neighbour_stride;
    if (geometry.calibration) m.correction = {geometry.mount, *geometry.calibration};
    mounts.push_back(m);
  }
  return mounts;
}

double inscribed_radius(const robot::RobotModel& robot) {
  double tyre = 0.0;
  for (const auto& w : robot.wheels) tyre = std::max(tyre, 0.5 * w.width);
  return 0.5 * robot.track_width() + tyre;
}

// Crossability already asks for drivable ground under the robot's wheelbase and track
// centred on a cell, so those cells end half a wheelbase from an obstacle at the least;
// inflating them by the whole half-width as well counted the footprint twice and shut a
// 1.4 m gap to a 0.86 m rover.
double inflation_radius(const robot::RobotModel& robot) {
  const double covered = 0.5 * std::min(robot.wheelbase(), robot.track_width());
  return std::max(0.0, inscribed_radius(robot) - covered);
}

navigation::NavigatorConfig navigator_config(const Scenario& scenario, const sim::World& world) {
  navigation::NavigatorConfig nc = scenario.navigator;
  nc.follow.max_speed_mps = scenario.controller.max_speed_mps;
  nc.follow.max_yaw_rate = scenario.controller.max_yaw_rate;
  nc.follow.slow_down_distance_m = scenario.controller.slow_down_distance_m;
  nc.cost.inflation_radius_m = inflation_radius(scenario.robot);
  if (scenario.prior_map_cell_m > 0.0)
    nc.prior = std::make_shared<const navigation::PriorRoute>(
        prior_map_from_terrain(world.terrain(), scenario.prior_map_cell_m), scenario.mapping.limits,
        nc.cost);
  return nc;
}

}  // namespace crossbench::tools
