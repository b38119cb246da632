// Wheel odometry drift on a square of four 5 m legs, driven by the go-to-goal controller on
// the odometry itself, as a robot without any other localization would; and the tilt that
// the IMU gives it, on a cross-slope and up a ramp.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "tests/test_support.hpp"
#include "tools/go_to_goal.hpp"

namespace crossbench::test {
namespace {

sim::RunOutcome drive_square(const sim::WorldConfig& world_config,
                             sim::SimulatorObserver* observer = nullptr) {
  const robot::RobotModel rover = load_rover();
  const sim::World world = sim::World::build(world_config, 5);
  sim::SimulatorConfig config;
  config.seed = 5;
  config.mission.waypoints = {{5, 0}, {5, 5}, {0, 5}, {0, 0}};
  config.mission.tolerance_m = 0.5;
  config.mission.time_limit_s = 70.0;  // the square takes about 45 s
  sim::Simulator sim(world, rover, config);
  tools::GoToGoal controller(tools::GoToGoalConfig{});
  return sim.run(controller, observer);
}

sim::WorldConfig rough_ground() {
  // Loose stony ground: 8 cm rms roughness, 120 rocks of up to 0.3 m, friction 0.8 and a
  // soft soil's rolling resistance. (With the IMU's attitude in the odometry, 6 cm and 80
  // rocks of 0.25 m drifted only 0.7 %: the slip there was small.)
  sim::WorldConfig rough = world_with(sim::FractalTerrain{0.08, 0.7, 0.3, 8.0}, 16.0);
  rough.terrain.generators.push_back(sim::RockTerrain{120, 0.08, 0.3, 0.7});
  rough.materials[0].rolling_resistance = 0.08;
  return rough;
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
  const sim::WorldConfig rough = rough_ground();
  const sim::RunOutcome flat = drive_square(world_with(sim::FlatTerrain{}, 16.0));
  const sim::RunOutcome out = drive_square(rough);
  // The controller ends the square where its odometry says the start is; the true position
  // may well be outside the goal tolerance, so the run may end arrived_off_goal.
  EXPECT_GT(out.metrics.distance_m, 18.0);
  std::printf("odometry drift: flat %.2f %%, rough %.2f %%\n", 100 * flat.metrics.odometry_drift,
              100 * out.metrics.odometry_drift);
  // Rocks make the tyres slip on every climb and the IMU's pitch lag the bumps: the wheel
  // distance no longer matches the ground covered.
  EXPECT_GT(out.metrics.odometry_drift, 0.01);
  EXPECT_GT(out.metrics.odometry_drift, flat.metrics.odometry_drift);
  EXPECT_LT(out.metrics.odometry_drift, 0.10);
}

// Every sample of a run: truth and estimate.
class Samples : public sim::SimulatorObserver {
 public:
  void on_sample(const sim::TrajectorySample& s) override { samples.push_back(s); }
  std::vector<sim::TrajectorySample> samples;
};

// A loop's end error hides what scale and heading errors undo on the way back, so the run
// also reports the largest error on the way: here the same as the largest over the run's
// trajectory samples (truth and odometry side by side).
TEST(Odometry, TheLargestErrorOnTheWayIsReportedBesideTheEndsError) {
  Samples samples;
  const sim::RunOutcome out = drive_square(rough_ground(), &samples);
  ASSERT_FALSE(samples.samples.empty());
  double largest = 0.0;
  for (const auto& s : samples.samples)
    largest = std::max(
        largest, (s.T_odom_base.translation() - s.T_world_base.translation()).head<2>().norm());
  std::printf("odometry error: at the end %.3f m, largest %.3f m (samples %.3f m)\n",
              out.metrics.odometry_error_m, out.metrics.max_odometry_error_m, largest);
  EXPECT_GE(out.metrics.max_odometry_error_m, out.metrics.odometry_error_m);
  // The samples are taken at the odometry's own updates or between them: within a step's
  // travel (0.6 m/s at 40 Hz) of the metric.
  EXPECT_NEAR(out.metrics.max_odometry_error_m, largest, 0.02);
}

// Gravity's up in the base frame, as the tilt the pose gives: x is sin(nose-up pitch).
Eigen::Vector3d up_in_base(const Eigen::Isometry3d& T) {
  return T.linear().transpose() * Eigen::Vector3d::UnitZ();
}

// The angle between the true and the estimated up [deg].
double tilt_error_deg(const sim::TrajectorySample& s) {
  const Eigen::Vector3d truth = up_in_base(s.T_world_base), estimate = up_in_base(s.T_odom_base);
  return std::acos(std::clamp(truth.dot(estimate), -1.0, 1.0)) * 180 / M_PI;
}

// The rover on a 4 deg cross-slope (left side up) with 2 cm of roughness that shakes the
// accelerometer, plus `extra` terrain, sent from x = -3 m to (goal_x, 0) by go-to-goal.
std::vector<sim::TrajectorySample> drive_on_cross_slope(
    const std::vector<sim::TerrainGenerator>& extra, double goal_x, double time_limit_s,
    double levelling_s) {
  sim::WorldConfig world_config = world_with(sim::PlaneTerrain{4.0 * M_PI / 180.0, M_PI / 2});
  for (const auto& g : extra) world_config.terrain.generators.push_back(g);
  world_config.terrain.generators.push_back(sim::FractalTerrain{0.02, 0.7, 0.2, 2.0});
  const robot::RobotModel rover = load_rover();
  const sim::World world = sim::World::build(world_config, 5);
  sim::SimulatorConfig config;
  config.seed = 5;
  config.start_xy_yaw = {-3.0, 0.0, 0.0};
  config.mission.waypoints = {{goal_x, 0.0}};
  config.mission.time_limit_s = time_limit_s;
  config.odometry.levelling_s = levelling_s;
  sim::Simulator sim(world, rover, config);
  tools::GoToGoal controller(tools::GoToGoalConfig{});
  Samples samples;
  sim.run(controller, &samples);
  return samples.samples;
}

TEST(Odometry, TiltLevelsAtOnceWhileDrivingAndReadsARampUnbiased) {
  // On the cross-slope, a 15 deg ramp up towards +x from x = 0 to 3.73 m. The rover sets off
  // at once, never at rest (levelling_s = 0), and drives straight up the ramp.
  const auto samples =
      drive_on_cross_slope({sim::RampTerrain{0.0, 0.0, 3.73, 1.0, {}}}, 6.0, 30.0, 0.0);
  double worst_after_1s = 0.0, climb_error_sum = 0.0;
  int climb_samples = 0;
  for (const auto& s : samples) {
    const double t = robot::to_seconds(s.stamp);
    const double error_deg = tilt_error_deg(s);
    const Eigen::Vector3d truth = up_in_base(s.T_world_base), estimate = up_in_base(s.T_odom_base);
    if (t >= 1.0) worst_after_1s = std::max(worst_after_1s, error_deg);
    // Mid-ramp, all four wheels on the 15 deg: the pitch's error, signed.
    const double x = s.T_world_base.translation().x();
    if (x > 1.0 && x < 2.8) {
      climb_error_sum += (std::asin(estimate.x()) - std::asin(truth.x())) * 180 / M_PI;
      ++climb_samples;
    }
  }
  std::printf(
      "tilt error after 1 s: worst %.2f deg; on the ramp: mean pitch error %.3f deg "
      "over %d samples\n",
      worst_after_1s, climb_error_sum / climb_samples, climb_samples);
  // Levelled from its first samples: decaying from level at the 10 s time constant, the 4 deg
  // would still be 3.7 deg off after 1 s (measured with that mutation); the old filter, at
  // 1 s and averaging per-sample angles, 2.9 deg. The bound leaves room for what the ramp's
  // foot, crest and the 2 cm roughness do to the filter between: measured 0.56 deg.
  EXPECT_LT(worst_after_1s, 1.0);
  ASSERT_GT(climb_samples, 100);
  // The mean of the vectors over the climb, within the accelerometer's bias (0.02 m/s^2 per
  // axis, 0.12 deg, at one sigma; the bound is 1.7 sigma): measured +0.11 deg. The old filter
  // read it +0.34 deg off.
  EXPECT_LT(std::abs(climb_error_sum / climb_samples), 0.2);
}

TEST(Odometry, ARoverThatLevelsAtRestBeforeDrivingKnowsItsTiltFromTheStart) {
  // Held still for 0.5 s, the odometry takes gravity from the mean of every sample, the drop
  // onto the wheels and its ringing included; driving off at once, it levels from the launch,
  // where spinning wheels hide the acceleration.
  const auto levelled = drive_on_cross_slope({}, 3.0, 2.0, 0.5);
  const auto at_once = drive_on_cross_slope({}, 3.0, 2.0, 0.0);
  const Eigen::Vector3d start = levelled.front().T_world_base.translation();
  double moved = 0.0, while_levelling = 0.0, driving = 0.0, worst_at_once = 0.0;
  for (const auto& s : levelled) {
    const double t = robot::to_seconds(s.stamp);
    if (t < 0.5) moved = std::max(moved, (s.T_world_base.translation() - start).head<2>().norm());
    if (t < 0.1) continue;  // the drop onto the wheels
    double& worst = t < 0.5 ? while_levelling : driving;
    worst = std::max(worst, tilt_error_deg(s));
  }
  for (const auto& s : at_once) {
    if (robot::to_seconds(s.stamp) >= 0.1)
      worst_at_once = std::max(worst_at_once, tilt_error_deg(s));
  }
  std::printf(
      "tilt error, levelled 0.5 s: worst %.2f deg while levelling (0.1-0.5 s), %.2f deg "
      "driving (0.5-2 s), moved %.3f m while held; driving at once: worst %.2f deg (0.1-2 s)\n",
      while_levelling, driving, moved, worst_at_once);
  EXPECT_LT(moved, 0.01);
  // The accelerometer's bias alone leaves 0.12 deg at one sigma (0.02 m/s^2 per axis): 0.5 deg
  // is four sigmas. While levelling, the mean's first samples after the drop count too.
  EXPECT_LT(driving, 0.5);
  EXPECT_LT(while_levelling, 1.0);
  EXPECT_GT(worst_at_once, 2.0 * driving);  // what the levelling is for, on this ground
}

}  // namespace
}  // namespace crossbench::test
