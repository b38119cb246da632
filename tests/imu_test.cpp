// The IMU against the physics: at rest it feels gravity's reaction along the tilted up
// axis, and its noise and bias have the configured size.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "sim/imu_model.hpp"
#include "tests/test_support.hpp"

namespace crossbench::test {
namespace {

// Collects IMU samples from a parked rover.
class ImuLog : public robot::Autonomy {
 public:
  std::string name() const override { return "imu_log"; }
  void start(const robot::MissionGoal&) override {}
  void on_imu(const robot::Imu& imu) override {
    if (robot::to_seconds(imu.stamp) < 1.0) return;  // let the rover settle
    force += imu.specific_force;
    rate += imu.angular_velocity;
    rate_sq += imu.angular_velocity.cwiseProduct(imu.angular_velocity);
    ++n;
  }
  robot::DriveCommand command(robot::TimeNs) override { return {}; }
  Eigen::Vector3d force = Eigen::Vector3d::Zero(), rate = Eigen::Vector3d::Zero(),
                  rate_sq = Eigen::Vector3d::Zero();
  int n = 0;
};

ImuLog park_on(double slope) {
  const robot::RobotModel rover = load_rover();
  const sim::World world =
      sim::World::build(world_with(sim::PlaneTerrain{slope, 0.0, 0.0}, 20.0), 1);
  sim::SimulatorConfig config;
  config.mission.time_limit_s = 5.0;
  sim::Simulator sim(world, rover, config);
  ImuLog log;
  sim.run(log);
  return log;
}

TEST(Imu, ParkedOnASlopeFeelsGravityAlongItsTiltedUpAxis) {
  const double slope = 20.0 * std::numbers::pi / 180.0;
  const ImuLog log = park_on(slope);
  ASSERT_GT(log.n, 500);
  const Eigen::Vector3d f = log.force / log.n;
  // Facing uphill, nose up by the slope: the reaction g (sin, 0, cos) in the base frame.
  // The mean of 640 samples leaves the 0.02 m/s^2 bias (3 sigma 0.06) and 1e-3 noise.
  EXPECT_NEAR(f.x(), 9.81 * std::sin(slope), 0.07);
  EXPECT_NEAR(f.y(), 0.0, 0.07);
  EXPECT_NEAR(f.z(), 9.81 * std::cos(slope), 0.07);
}

TEST(Imu, GyroOfAParkedRoverShowsOnlyItsBiasAndNoise) {
  const ImuLog log = park_on(0.0);  // on flat ground the parked rover is exactly still
  // Bias: 3 sigma = 1.5e-4 rad/s; white noise 5e-5 * sqrt(160) = 6.3e-4 rad/s per sample.
  const Eigen::Vector3d w = log.rate / log.n;
  EXPECT_LT(w.cwiseAbs().maxCoeff(), 1.5e-4 + 3 * 6.3e-4 / std::sqrt(log.n));
  const Eigen::Vector3d sigma = (log.rate_sq / log.n - w.cwiseProduct(w)).cwiseSqrt();
  // The sample standard deviation of 640 draws is within 10 % of sigma at 3.5 sigma.
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(sigma[i], 6.3e-4, 0.1 * 6.3e-4);
}

TEST(Imu, NoiseStreamsDependOnlyOnTheSeed) {
  sim::ImuConfig config;
  sim::ImuModel a(config, Eigen::Isometry3d::Identity(), 9, 9.81),
      b(config, Eigen::Isometry3d::Identity(), 9, 9.81),
      c(config, Eigen::Isometry3d::Identity(), 10, 9.81);
  const Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  for (int i = 0; i < 10; ++i) {
    const auto sa = a.sample(i, T, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
    const auto sb = b.sample(i, T, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
    const auto sc = c.sample(i, T, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
    EXPECT_EQ(sa.angular_velocity, sb.angular_velocity);
    EXPECT_NE(sa.angular_velocity, sc.angular_velocity);
  }
}

}  // namespace
}  // namespace crossbench::test
