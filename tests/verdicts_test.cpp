// The ways a run ends, each provoked by the physics rather than faked.
#include <gtest/gtest.h>

#include <numbers>

#include "tests/test_support.hpp"

namespace crossbench::test {
namespace {

using robot::DriveCommand;
using robot::TimeNs;

constexpr double kDeg = std::numbers::pi / 180.0;

ScriptedDriver constant(double v, double w = 0.0) {
  return ScriptedDriver([=](TimeNs, const robot::Odometry&) { return DriveCommand{0, v, w}; });
}

sim::RunOutcome run(const sim::WorldConfig& world_config, robot::Autonomy& driver,
                    sim::SimulatorConfig config, Eigen::Vector3d* end = nullptr) {
  const robot::RobotModel rover = load_rover();
  const sim::World world = sim::World::build(world_config, 1);
  sim::Simulator sim(world, rover, config);
  const sim::RunOutcome out = sim.run(driver);
  if (end != nullptr) *end = sim.state().T_world_base.translation();
  return out;
}

TEST(Verdicts, DrivingIntoABoxIsACollisionWithThatBox) {
  sim::WorldConfig world = world_with(sim::FlatTerrain{}, 20.0);
  sim::ObjectConfig box;
  box.box_size = Eigen::Vector3d(0.5, 2.0, 1.0);
  box.position = Eigen::Vector3d(3.0, 0.0, 0.0);
  world.objects.push_back(box);
  sim::SimulatorConfig config;
  config.mission.time_limit_s = 20.0;
  ScriptedDriver driver = constant(0.5);
  Eigen::Vector3d end;
  const sim::RunOutcome out = run(world, driver, config, &end);
  EXPECT_EQ(out.reason, sim::EndReason::kCollision);
  EXPECT_EQ(out.collided_object, 0);
  // The box's face is at x = 2.75 and the wheels reach 0.45 m ahead of the base origin.
  EXPECT_NEAR(end.x(), 2.75 - 0.45, 0.05);
}

TEST(Verdicts, AMovingObjectIsSeenByPhysicsAndPushesTheRover) {
  sim::WorldConfig world = world_with(sim::FlatTerrain{}, 20.0);
  sim::ObjectConfig cart;
  cart.box_size = Eigen::Vector3d(1.0, 1.0, 1.0);
  cart.path = {Eigen::Vector2d(0.0, -4.0), Eigen::Vector2d(0.0, 4.0)};
  cart.speed_mps = 0.5;
  cart.loop = false;
  world.objects.push_back(cart);
  sim::SimulatorConfig config;
  config.mission.time_limit_s = 20.0;
  config.verdicts.collision_ends_run = false;
  config.verdicts.tip_over_limit = 3.0;
  ScriptedDriver still = constant(0.0);
  Eigen::Vector3d end;
  const sim::RunOutcome out = run(world, still, config, &end);
  EXPECT_EQ(out.reason, sim::EndReason::kTimeLimit);
  // The cart ends at y = 4 and shoves the parked rover ahead of it: its far side is 0.5 m
  // beyond its centre, the rover's wheels 0.43 m beside its own.
  EXPECT_GT(end.y(), 4.0 + 0.5 + 0.43 - 0.1);

  config.verdicts.collision_ends_run = true;
  ScriptedDriver still_again = constant(0.0);
  const sim::RunOutcome hit = run(world, still_again, config);
  EXPECT_EQ(hit.reason, sim::EndReason::kCollision);
  // Contact when the cart's near face (y - 0.5) meets the wheels at y = -0.43: at ~6.1 s.
  EXPECT_NEAR(robot::to_seconds(hit.sim_time), (4.0 - 0.5 - 0.43) / 0.5, 0.2);
}

TEST(Verdicts, ParkedAcrossASlopeSteeperThanItsStabilityLimitItTipsOver) {
  // Static roll-over: the com (0.3 m above ground) passes over the downhill wheels at
  // atan(0.37 / 0.30) = 51 deg. On 56 deg with sticky ground it rolls rather than slides.
  sim::WorldConfig world =
      world_with(sim::PlaneTerrain{56.0 * kDeg, std::numbers::pi / 2.0, 0.0}, 20.0);
  world.materials[0].friction = 2.0;
  sim::SimulatorConfig config;
  config.mission.time_limit_s = 10.0;
  ScriptedDriver still = constant(0.0);
  EXPECT_EQ(run(world, still, config).reason, sim::EndReason::kTipOver);
  // On 40 deg it stays on its wheels.
  sim::WorldConfig gentle =
      world_with(sim::PlaneTerrain{40.0 * kDeg, std::numbers::pi / 2.0, 0.0}, 20.0);
  gentle.materials[0].friction = 2.0;
  ScriptedDriver still_again = constant(0.0);
  EXPECT_EQ(run(gentle, still_again, config).reason, sim::EndReason::kTimeLimit);
}

TEST(Verdicts, AStepTallerThanTheWheelsIsStuckButHoldingStillIsNot) {
  // A terrain wall 1 m high, three times the wheel diameter, on soil of friction 0.5: the
  // front tyres press on the wall with at most the rear tyres' traction, 0.5 of the rear
  // load, and its friction lifts them by 0.5 of that again, far short of their load.
  sim::WorldConfig world = world_with(sim::StepTerrain{0.0, 2.0, 1.0, {}}, 20.0);
  world.materials[0].friction = 0.5;
  sim::SimulatorConfig config;
  config.mission.time_limit_s = 60.0;
  config.verdicts.stuck_time_s = 5.0;
  ScriptedDriver push = constant(0.5);
  const sim::RunOutcome out = run(world, push, config);
  EXPECT_EQ(out.reason, sim::EndReason::kStuck);
  // It reaches the step after about 3 s and is declared stuck 5 s later.
  EXPECT_NEAR(robot::to_seconds(out.sim_time), 3.0 + 5.0, 1.5);

  config.mission.time_limit_s = 20.0;
  ScriptedDriver still = constant(0.0);
  EXPECT_EQ(run(world, still, config).reason, sim::EndReason::kTimeLimit);
}

TEST(Verdicts, ReachingTheLastWaypointIsSuccess) {
  sim::SimulatorConfig config;
  config.mission.waypoints = {{2.0, 0.0}, {4.0, 0.0}};
  config.mission.tolerance_m = 0.3;
  config.mission.time_limit_s = 30.0;
  ScriptedDriver drive = constant(0.5);
  const sim::RunOutcome out = run(world_with(sim::FlatTerrain{}, 20.0), drive, config);
  EXPECT_EQ(out.reason, sim::EndReason::kGoalReached);
  EXPECT_EQ(out.waypoints_reached, 2u);
  EXPECT_NEAR(robot::to_seconds(out.sim_time), (4.0 - 0.3) / 0.5, 0.2);
}

// Drives at 0.5 m/s until its own distance counter says `believed_m`, then holds still and
// says it has arrived: a stack whose odometry is off by the difference.
class ArrivesAfter : public robot::Autonomy {
 public:
  explicit ArrivesAfter(double believed_m) : believed_m_(believed_m) {}
  std::string name() const override { return "arrives_after"; }
  void start(const robot::MissionGoal&) override {}
  DriveCommand command(TimeNs now) override {
    arrived_ = robot::to_seconds(now) * 0.5 >= believed_m_;
    return DriveCommand{now, arrived_ ? 0.0 : 0.5, 0.0};
  }
  bool arrived() const override { return arrived_; }

 private:
  double believed_m_;
  bool arrived_ = false;
};

TEST(Verdicts, StandingStillWhereItBelievesTheGoalIsButOffItEndsTheRunAfterSettling) {
  sim::SimulatorConfig config;
  config.mission.waypoints = {{4.0, 0.0}};
  config.mission.tolerance_m = 0.3;
  config.mission.time_limit_s = 60.0;
  // 2 m short of the goal: off by far more than the tolerance.
  ArrivesAfter short_of_it(2.0);
  const sim::RunOutcome off = run(world_with(sim::FlatTerrain{}, 20.0), short_of_it, config);
  EXPECT_EQ(off.reason, sim::EndReason::kArrivedOffGoal);
  EXPECT_EQ(sim::to_string(off.reason), "arrived_off_goal");
  EXPECT_FALSE(sim::is_success(off.reason));
  // It says so at 4 s; the run ends 2 s later, not at the time limit.
  EXPECT_NEAR(robot::to_seconds(off.sim_time), 6.0, 0.1);
  // Within the tolerance the verdict counts the goal first.
  ArrivesAfter there(3.9);
  const sim::RunOutcome on = run(world_with(sim::FlatTerrain{}, 20.0), there, config);
  EXPECT_EQ(on.reason, sim::EndReason::kGoalReached);
}

}  // namespace
}  // namespace crossbench::test
