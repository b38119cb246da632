// Dead-reckoning faults leave their signature in the odometry: a slip burst over-counts
// distance, a stalled encoder under-counts it, a gyro bias turns a standing robot.
#include <gtest/gtest.h>

#include "tests/test_support.hpp"

namespace crossbench::test {
namespace {

struct Drive {
  double true_m = 0.0, odometry_m = 0.0, odometry_yaw = 0.0;
};

// 10 s at `speed` straight ahead on flat ground with one fault from 2 s to 6 s; distances
// over that interval.
Drive drive(double speed, sim::FaultConfig fault) {
  const robot::RobotModel rover = load_rover();
  const sim::World world = sim::World::build(world_with(sim::FlatTerrain{}, 30.0), 1);
  sim::SimulatorConfig config;
  config.mission.waypoints = {{100, 0}};
  config.mission.time_limit_s = 10.0;
  config.start_xy_yaw = {-10, 0, 0};
  fault.at_s = 2.0;
  fault.until_s = 6.0;
  config.faults = {fault};
  sim::Simulator sim(world, rover, config);
  ScriptedDriver driver([&](robot::TimeNs, const robot::Odometry&) {
    robot::DriveCommand c;
    c.linear = speed;
    return c;
  });
  Drive d;
  Eigen::Vector2d truth0 = Eigen::Vector2d::Zero(), odom0 = Eigen::Vector2d::Zero();
  while (sim.step(driver) == sim::EndReason::kNone) {
    if (sim.now() == robot::from_seconds(2.0)) {
      truth0 = sim.state().T_world_base.translation().head<2>();
      odom0 = sim.odometry().T_odom_base.translation().head<2>();
    }
    if (sim.now() == robot::from_seconds(6.0)) {
      d.true_m = (sim.state().T_world_base.translation().head<2>() - truth0).norm();
      d.odometry_m = (sim.odometry().T_odom_base.translation().head<2>() - odom0).norm();
      d.odometry_yaw = yaw_of(sim.odometry().T_odom_base);
    }
  }
  return d;
}

TEST(DeadReckoningFaults, ASlipBurstOverCountsTheDistanceBySeverity) {
  sim::FaultConfig f;
  f.type = sim::FaultType::kWheelSlip;
  f.severity = 0.5;
  const Drive d = drive(0.5, f);
  ASSERT_NEAR(d.true_m, 2.0, 0.1);  // 4 s at 0.5 m/s
  EXPECT_NEAR(d.odometry_m / d.true_m, 1.5, 0.05);
}

TEST(DeadReckoningFaults, AStalledEncoderCountsNothingWhileTheRoverMoves) {
  sim::FaultConfig f;
  f.type = sim::FaultType::kEncoderStall;
  const Drive d = drive(0.5, f);
  ASSERT_NEAR(d.true_m, 2.0, 0.1);
  EXPECT_LT(d.odometry_m, 0.05);
}

TEST(DeadReckoningFaults, AGyroBiasTurnsTheOdometryOfAStandingRover) {
  sim::FaultConfig f;
  f.type = sim::FaultType::kGyroBias;
  f.bias_radps = 0.05;
  const Drive d = drive(0.0, f);
  EXPECT_LT(d.true_m, 0.01);
  EXPECT_NEAR(d.odometry_yaw, 0.2, 0.02);  // 4 s at 0.05 rad/s
}

}  // namespace
}  // namespace crossbench::test
