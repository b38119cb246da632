#pragma once
// Shared fixtures of the tests: the shipped rover, small worlds, scripted drivers.
#include <functional>
#include <ostream>
#include <string>

#include "robot/autonomy.hpp"
#include "robot/robot_model.hpp"
#include "sim/simulator.hpp"
#include "sim/world.hpp"

namespace crossbench::sim {
// Readable reasons in test failures.
inline void PrintTo(EndReason reason, std::ostream* os) { *os << to_string(reason); }
}  // namespace crossbench::sim

namespace crossbench::test {

inline std::string source_dir() { return CROSSBENCH_SOURCE_DIR; }
inline std::string rover_urdf() { return source_dir() + "/robot/models/field_rover.urdf"; }

inline robot::RobotModel load_rover() { return robot::load_robot_model(rover_urdf()); }

// A world of one generator on a square terrain of `size` metres.
inline sim::WorldConfig world_with(sim::TerrainGenerator generator, double size = 30.0,
                                   double resolution = 0.1) {
  sim::WorldConfig config;
  config.terrain.size_x_m = size;
  config.terrain.size_y_m = size;
  config.terrain.resolution_m = resolution;
  config.terrain.generators.push_back(generator);
  return config;
}

// Commands whatever the script says for the time; sees odometry for closed-loop scripts.
class ScriptedDriver : public robot::Autonomy {
 public:
  using Script = std::function<robot::DriveCommand(robot::TimeNs, const robot::Odometry&)>;
  explicit ScriptedDriver(Script script) : script_(std::move(script)) {}
  std::string name() const override { return "scripted"; }
  void start(const robot::MissionGoal&) override {}
  void on_odometry(const robot::Odometry& odom) override { odom_ = odom; }
  robot::DriveCommand command(robot::TimeNs now) override { return script_(now, odom_); }

 private:
  Script script_;
  robot::Odometry odom_;
};

inline double yaw_of(const Eigen::Isometry3d& T) {
  return std::atan2(T.linear()(1, 0), T.linear()(0, 0));
}

// Calls `at` once, at the first trajectory sample at or after `time_s`.
class AtTime : public sim::SimulatorObserver {
 public:
  AtTime(double time_s, std::function<void()> at) : time_(robot::from_seconds(time_s)), at_(at) {}
  void on_sample(const sim::TrajectorySample& sample) override {
    if (!done_ && sample.stamp >= time_) {
      done_ = true;
      at_();
    }
  }

 private:
  robot::TimeNs time_;
  std::function<void()> at_;
  bool done_ = false;
};

}  // namespace crossbench::test
