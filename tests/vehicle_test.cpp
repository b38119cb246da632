// The Bullet vehicle against what a real skid-steer rover does on flat ground and slopes.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "tests/test_support.hpp"

namespace crossbench::test {
namespace {

using robot::DriveCommand;
using robot::from_seconds;
using robot::TimeNs;

sim::SimulatorConfig config_for(double time_limit_s) {
  sim::SimulatorConfig config;
  config.mission.time_limit_s = time_limit_s;
  config.verdicts.stuck_time_s = 1e9;  // these tests judge the motion themselves
  return config;
}

TEST(Vehicle, DrivesFiveMetresAtHalfMetrePerSecondForTenSeconds) {
  const robot::RobotModel rover = load_rover();
  const sim::World world = sim::World::build(world_with(sim::FlatTerrain{}), 1);
  sim::Simulator sim(world, rover, config_for(12.0));
  ScriptedDriver driver([](TimeNs t, const robot::Odometry&) {
    return DriveCommand{0, t < from_seconds(10.0) ? 0.5 : 0.0, 0.0};
  });
  const Eigen::Isometry3d start = sim.state().T_world_base;
  const sim::RunOutcome out = sim.run(driver);
  EXPECT_EQ(out.reason, sim::EndReason::kTimeLimit);
  const Eigen::Vector3d moved = start.inverse() * sim.state().T_world_base.translation();
  // The motors reach 0.5 m/s in well under 0.1 s and stop as fast, so the lag at the start
  // and the run-on at the end each cost under 2.5 cm; the tyre sinks a few mm into the
  // ground, shortening the rolling radius by under 1 %. 10 cm (2 %) covers both.
  EXPECT_NEAR(moved.x(), 5.0, 0.10);
  EXPECT_NEAR(moved.y(), 0.0, 0.05);  // symmetric vehicle: no reason to drift sideways
  EXPECT_NEAR(yaw_of(start.inverse() * sim.state().T_world_base), 0.0, 0.02);
}

TEST(Vehicle, TurnsOneRevolutionInPlaceAndEndsWhereItStarted) {
  const robot::RobotModel rover = load_rover();
  const sim::World world = sim::World::build(world_with(sim::FlatTerrain{}), 1);
  sim::Simulator sim(world, rover, config_for(40.0));
  // Closed loop on the robot's own (gyro) heading, as an operator's "turn 360" would be.
  double turned = 0.0, last_yaw = 0.0;
  bool done = false;
  ScriptedDriver driver([&](TimeNs, const robot::Odometry& odom) {
    const double yaw = yaw_of(odom.T_odom_base);
    turned += std::remainder(yaw - last_yaw, 2.0 * std::numbers::pi);
    last_yaw = yaw;
    const double left = 2.0 * std::numbers::pi - turned;
    if (left < 0.002) done = true;
    return DriveCommand{0, 0.0, done ? 0.0 : std::clamp(2.0 * left, 0.05, 0.4)};
  });
  const Eigen::Isometry3d start = sim.state().T_world_base;
  double true_turn = 0.0, last_true = yaw_of(start);
  while (sim.step(driver) == sim::EndReason::kNone && sim.now() < from_seconds(30.0)) {
    const double yaw = yaw_of(sim.state().T_world_base);
    true_turn += std::remainder(yaw - last_true, 2.0 * std::numbers::pi);
    last_true = yaw;
  }
  ASSERT_TRUE(done);
  // The gyro's residual bias (5e-5 rad/s) and noise over ~15 s give well under 0.01 rad;
  // the stop after the last command adds a few mrad of run-on.
  EXPECT_NEAR(true_turn, 2.0 * std::numbers::pi, 0.02);
  const Eigen::Isometry3d rel = start.inverse() * sim.state().T_world_base;
  // A skid-steer turn is all four tyres sliding sideways at once; with equal loads their
  // forces cancel and the base pivots on its centre. What is left is the shifting of each
  // tyre's bearing point across its 0.12 m tread: under half a tread width.
  EXPECT_LT(rel.translation().head<2>().norm(), 0.06);
  EXPECT_NEAR(yaw_of(rel), 0.0, 0.02);
}

// Parks the rover across... along the fall line of a plane of the given slope and friction,
// motors holding the wheels, and returns how far it moved downhill in 5 s.
double slide_on_slope(double slope_deg, double friction) {
  const robot::RobotModel rover = load_rover();
  sim::WorldConfig config =
      world_with(sim::PlaneTerrain{slope_deg * std::numbers::pi / 180.0, 0.0, 0.0}, 20.0);
  config.materials[0].friction = friction;
  const sim::World world = sim::World::build(config, 1);
  sim::SimulatorConfig sim_config = config_for(5.0);
  sim_config.verdicts.tip_over_limit = 1.5;
  sim::Simulator sim(world, rover, sim_config);
  ScriptedDriver driver([](TimeNs, const robot::Odometry&) { return DriveCommand{}; });
  const Eigen::Vector3d start = sim.state().T_world_base.translation();
  sim.run(driver);
  return start.x() - sim.state().T_world_base.translation().x();  // uphill is +x
}

TEST(Vehicle, HoldsOnAGentleSlopeAndSlidesOnOneSteeperThanFrictionAllows) {
  // Coulomb: a braked body holds while tan(slope) < mu. With mu = 0.5 the limit is 26.6 deg.
  const double gentle = slide_on_slope(15.0, 0.5);
  const double steep = slide_on_slope(35.0, 0.5);
  // Holding: only the settling of the contacts, millimetres.
  EXPECT_LT(std::abs(gentle), 0.02);
  // Sliding: the net acceleration g (sin 35 - 0.5 cos 35) = 1.6 m/s^2 gives 20 m in 5 s
  // unhindered; the plane is 20 m long, so ask only for clearly more than a hold.
  EXPECT_GT(steep, 1.0);
}

}  // namespace
}  // namespace crossbench::test

namespace crossbench::test {
namespace {

// A ridge 0.3 m high and 0.2 m wide across the way: driven straight at it at 0.5 m/s, the
// rover climbs onto it and comes to rest high-centred, its chassis on the ridge and its
// wheels spinning either side. Only such a contact (not a tyre's) asks for the terrain's
// internal-edge table, which the physics makes at that first contact rather than up front
// (a fifth of a flagship run's time, for a table no shipped world uses); runs over a ridge
// were byte-identical either way when measured. Resting, the chassis holds still.
TEST(Vehicle, HighCentredOnARidgeItsChassisRestsThere) {
  const robot::RobotModel rover = load_rover();
  sim::StepTerrain ridge;
  ridge.at_m = -0.1;
  ridge.height_m = 0.3;
  ridge.region.min[0] = -0.1;
  ridge.region.max[0] = 0.1;
  ridge.region.min[1] = -3.0;
  ridge.region.max[1] = 3.0;
  sim::WorldConfig config = world_with(sim::FlatTerrain{}, 12.0, 0.05);
  config.terrain.generators.push_back(ridge);
  const sim::World world = sim::World::build(config, 1);
  sim::SimulatorConfig sim_config = config_for(10.0);
  sim_config.start_xy_yaw = Eigen::Vector3d(-2.0, 0.0, 0.0);
  sim::Simulator sim(world, rover, sim_config);
  const double level_z = sim.state().T_world_base.translation().z();
  double low = 1e9, high = -1e9;  // the base's height over the last 2 s
  ScriptedDriver driver([&](TimeNs t, const robot::Odometry&) {
    if (t >= from_seconds(8.0)) {
      low = std::min(low, sim.state().T_world_base.translation().z());
      high = std::max(high, sim.state().T_world_base.translation().z());
    }
    return DriveCommand{0, 0.5, 0.0};
  });
  const sim::RunOutcome out = sim.run(driver);
  EXPECT_EQ(out.reason, sim::EndReason::kTimeLimit);  // no tip-over
  const Eigen::Vector3d end = sim.state().T_world_base.translation();
  std::printf("at rest at x = %.3f m, %.3f m over level, its height within %.1f mm\n", end.x(),
              end.z() - level_z, 1e3 * (high - low));
  EXPECT_NEAR(end.x(), 0.0, 0.3);      // on the ridge
  EXPECT_GT(end.z(), level_z + 0.05);  // lifted by it
  EXPECT_LT(high - low, 0.005);        // and still
}

TEST(Vehicle, SixWheelerWithMirroredAxesDrivesStraight) {
  // Right-side axes point -y: a wrong sign would spin it in place instead.
  ::setenv("ROS_PACKAGE_PATH", (source_dir() + "/tests/data/ros_ws").c_str(), 1);
  const robot::RobotModel six = robot::load_robot_model(
      source_dir() + "/tests/data/ros_ws/crossbench_test_rover/urdf/six_wheel_rover.urdf");
  const sim::World world = sim::World::build(world_with(sim::FlatTerrain{}), 1);
  sim::SimulatorConfig config;
  config.mission.time_limit_s = 11.0;
  config.verdicts.stuck_time_s = 1e9;
  sim::Simulator sim(world, six, config);
  ScriptedDriver driver([](robot::TimeNs t, const robot::Odometry&) {
    return robot::DriveCommand{0, t < robot::from_seconds(10.0) ? 0.3 : 0.0, 0.0};
  });
  const Eigen::Isometry3d start = sim.state().T_world_base;
  sim.run(driver);
  const Eigen::Isometry3d rel = start.inverse() * sim.state().T_world_base;
  // 3 m commanded; sphere tyres on their single contact points roll true, so the same
  // 2 % as the four-wheeler (start and stop lag, tyre sinkage) covers it.
  EXPECT_NEAR(rel.translation().x(), 3.0, 0.06);
  EXPECT_NEAR(rel.translation().y(), 0.0, 0.05);
  EXPECT_NEAR(yaw_of(rel), 0.0, 0.02);
}

}  // namespace
}  // namespace crossbench::test
