#pragma once
// The bench's own stack as a scenario sets it up: what the autonomy knows of its scanners,
// and the navigator's configuration with the robot's footprint and the mission's prior map.
// The run command and the tests build the stack from these.
#include <vector>

#include "mapping/scan_projection.hpp"
#include "navigation/navigator.hpp"
#include "robot/robot_model.hpp"
#include "sim/world.hpp"
#include "tools/scenario/scenario.hpp"

namespace crossbench::tools {

// Where each scanner sits on the robot, its range noise and mount calibration.
std::vector<mapping::SensorMount> sensor_mounts(const Scenario& scenario);

// Half the robot's width, out to its outer tyre edges: its centre keeps this from obstacles.
double inscribed_radius(const robot::RobotModel& robot);

// How far the cost map inflates cells that no heading may enter (see the .cpp).
double inflation_radius(const robot::RobotModel& robot);

// The scenario's navigator settings with the controller's speed limits, the robot's
// inflation radius and, if the mission gives one, the route through its prior map.
navigation::NavigatorConfig navigator_config(const Scenario& scenario, const sim::World& world);

}  // namespace crossbench::tools
