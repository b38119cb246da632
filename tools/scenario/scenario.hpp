#pragma once
// A scenario file read into each layer's plain config structs. This is the only place that
// parses scenarios (DESIGN.md): the layers below see C++ structs, never YAML.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "mapping/map_builder.hpp"
#include "mapping/mount_calibration.hpp"
#include "mapping/surfel_slam.hpp"
#include "navigation/navigator.hpp"
#include "robot/robot_model.hpp"
#include "sim/simulator.hpp"
#include "sim/world_config.hpp"
#include "tools/go_to_goal.hpp"

namespace crossbench::tools {

// What a scenario says must happen (`expect:`); unset items are not checked. Without the
// block a scenario is expected to succeed.
struct Expectations {
  bool given = false;
  std::optional<std::string> result;  // success, failure or error
  std::optional<std::string> reason;  // goal_reached, collision, unreachable, ...
  std::optional<double> max_time_s;   // simulated seconds to the end of the run
  // Driven distance over the cost-optimal path that grid A* finds on the true map.
  std::optional<double> max_path_ratio;
  bool no_collision = true;
  bool no_tip_over = true;
  // Every scheduled fault noticed by the navigator within this long of its start.
  std::optional<double> max_detection_latency_s;
  // The localization the robot drove on (trajectory_est.tum) against the truth: ATE, the
  // RMS position error after SE(3) alignment [m].
  std::optional<double> max_ate_m;
  // The SLAM's smoothed path (trajectory_slam.tum, the final pose graph's) against the truth:
  // ATE as above [m]; fails without SLAM.
  std::optional<double> max_smoothed_ate_m;
};

// What the autonomy may know of a scanner besides its pose: the rotating mount's geometry
// (from the device's configuration) and a calibration of its encoder (`calibration: FILE`).
struct SensorGeometry {
  std::string name;
  bool rotating_mount = false;
  mapping::MountGeometry mount;
  std::optional<mapping::MountCharacteristic> calibration;
};

struct Scenario {
  std::filesystem::path file;
  std::string name;
  std::uint64_t seed = 1;
  sim::WorldConfig world;
  std::filesystem::path urdf;
  robot::RobotModelOptions robot_options;
  robot::RobotModel robot;
  std::string laser_mount;
  sim::SimulatorConfig simulation;
  std::vector<SensorGeometry> sensor_geometry;  // one per simulation.lasers entry
  GoToGoalConfig controller;
  // Which autonomy drives: "go_to_goal" (straight at the goal, on odometry) or "navigator"
  // (maps, cost-optimal plans, path following; needs a scanner).
  std::string autonomy = "go_to_goal";
  mapping::MappingConfig mapping;  // limits filled from the robot's geometry
  // The navigator's planning (`planner:`); its follower's limits come from `controller`, its
  // footprint from the robot.
  navigation::NavigatorConfig navigator;
  // `mission.prior_map.cell_m`: the navigator is given the terrain at this cell size as a
  // coarse prior map (0: no prior map).
  double prior_map_cell_m = 0.0;
  // `localization.method`: "odometry" (wheel odometry fused with the IMU) or "slam" (the
  // surfel SLAM corrects it from the first scanner's 3D scans).
  std::string localization = "odometry";
  mapping::SurfelSlamConfig slam;
  Expectations expect;
  std::string resolved_yaml;  // the scenario as run: overrides applied, defaults filled in
};

// Reads and checks the file with the overrides (`PATH=VALUE`) applied, then loads its URDF.
// Throws robot::InputError listing every problem found, each with file, line, column, key.
Scenario load_scenario(const std::filesystem::path& file,
                       const std::vector<std::string>& overrides = {});

}  // namespace crossbench::tools
