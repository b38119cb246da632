// Wheel odometry drift on a square of four 5 m legs, driven by the go-to-goal controller on
// the odometry itself, as a robot without any other localization would.
#include <gtest/gtest.h>

#include <cstdio>

#include "tests/test_support.hpp"
#include "tools/go_to_goal.hpp"

namespace crossbench::test {
namespace {

sim::RunOutcome drive_square(const sim::WorldConfig& world_config) {
  const robot::RobotModel rover = load_rover();
  const sim::World world = sim::World::build(world_config, 5);
  sim::SimulatorConfig config;
  config.seed = 5;
  config.mission.waypoints = {{5, 0}, {5, 5}, {0, 5}, {0, 0}};
  config.mission.tolerance_m = 0.5;
  config.mission.time_limit_s = 70.0;  // the square takes about 45 s
  sim::Simulator sim(world, rover, config);
  tools::GoToGoal controller(tools::GoToGoalConfig{});
  return sim.run(controller);
}

TEST(Odometry, DriftOnFlatGroundIsUnderOnePercent) {
  const sim::RunOutcome out = drive_square(world_with(sim::FlatTerrain{}, 16.0));
  ASSERT_EQ(out.reason, sim::EndReason::kGoalReached);
  EXPECT_GT(out.metrics.distance_m, 18.0);  // four legs of 5 m, minus the tolerance at the end
  // On flat ground the tyres barely slip in straight lines and the gyro's heading error is
  // ~1e-3 rad: what remains is the scrub of the skid-steer turns.
  EXPECT_LT(out.metrics.odometry_drift, 0.01);
}

TEST(Odometry, DriftOnRoughGroundIsLargerButUnderTenPercent) {
  // Loose stony ground: 8 cm rms roughness, 120 rocks of up to 0.3 m, friction 0.8 and a
  // soft soil's rolling resistance. (With the IMU's attitude in the odometry, 6 cm and 80
  // rocks of 0.25 m drifted only 0.7 %: the slip there was small.)
  sim::WorldConfig rough = world_with(sim::FractalTerrain{0.08, 0.7, 0.3, 8.0}, 16.0);
  rough.terrain.generators.push_back(sim::RockTerrain{120, 0.08, 0.3, 0.7});
  rough.materials[0].rolling_resistance = 0.08;
  const sim::RunOutcome flat = drive_square(world_with(sim::FlatTerrain{}, 16.0));
  const sim::RunOutcome out = drive_square(rough);
  // The controller ends the square where its odometry says the start is; the true position
  // may well be outside the goal tolerance, so the run may end on the time limit.
  EXPECT_GT(out.metrics.distance_m, 18.0);
  std::printf("odometry drift: flat %.2f %%, rough %.2f %%\n", 100 * flat.metrics.odometry_drift,
              100 * out.metrics.odometry_drift);
  // Rocks make the tyres slip on every climb and the IMU's pitch lag the bumps: the wheel
  // distance no longer matches the ground covered.
  EXPECT_GT(out.metrics.odometry_drift, 0.01);
  EXPECT_GT(out.metrics.odometry_drift, flat.metrics.odometry_drift);
  EXPECT_LT(out.metrics.odometry_drift, 0.10);
}

}  // namespace
}  // namespace crossbench::test
