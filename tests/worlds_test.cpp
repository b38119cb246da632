// The shipped scenario files: each one valid, and each mission ending the way its world is
// built to make it end, with the go-to-goal controller on odometry.
#include <gtest/gtest.h>

#include <filesystem>

#include "sim/world.hpp"
#include "tests/test_support.hpp"
#include "tools/go_to_goal.hpp"
#include "tools/scenario/scenario.hpp"

namespace crossbench::test {
namespace {

namespace fs = std::filesystem;

sim::RunOutcome run_world(const std::string& name) {
  const tools::Scenario s = tools::load_scenario(source_dir() + "/worlds/" + name + ".yaml");
  const sim::World world = sim::World::build(s.world, s.seed);
  sim::Simulator sim(world, s.robot, s.simulation);
  tools::GoToGoal controller(s.controller);
  return sim.run(controller);
}

TEST(Worlds, EveryScenarioFileIsValid) {
  int count = 0;
  for (const auto& entry : fs::directory_iterator(source_dir() + "/worlds")) {
    if (entry.path().extension() != ".yaml") continue;
    EXPECT_NO_THROW(tools::load_scenario(entry.path())) << entry.path();
    ++count;
  }
  EXPECT_GE(count, 4);
}

TEST(Worlds, FlagshipPlanetaryMissionReachesItsGoal) {
  EXPECT_EQ(run_world("default").reason, sim::EndReason::kGoalReached);
}

TEST(Worlds, FlatMissionReachesItsGoal) {
  EXPECT_EQ(run_world("flat").reason, sim::EndReason::kGoalReached);
}

TEST(Worlds, SlopeMissionClimbsToItsGoal) {
  const sim::RunOutcome out = run_world("slope");
  EXPECT_EQ(out.reason, sim::EndReason::kGoalReached);
  EXPECT_GT(out.metrics.max_tilt_rad, 10.0 * M_PI / 180.0);  // it really climbed the 12 deg ramp
}

TEST(Worlds, LabScenarioCarriesTheSpiralAndItsGlitteringCabinet) {
  const tools::Scenario s = tools::load_scenario(source_dir() + "/worlds/lab.yaml");
  ASSERT_EQ(s.simulation.lasers.size(), 1u);
  EXPECT_EQ(s.simulation.lasers[0].name, "spiral");
  bool steel = false;
  for (const auto& m : s.world.materials) {
    if (m.name != "steel") continue;
    steel = true;
    EXPECT_TRUE(m.specular);
    EXPECT_NEAR(m.specular_cone, 6.0 * M_PI / 180.0, 1e-12);
  }
  EXPECT_TRUE(steel);
  EXPECT_EQ(run_world("lab").reason, sim::EndReason::kGoalReached);
}

TEST(Worlds, TrafficWalkerCrossesTheBlindRoversPath) {
  // The person (object 0) crosses x = 2 at 1.2 m/s, to and fro over 8 m: a rover at 0.6 m/s
  // from x = -8 arrives while the person is there, and nothing makes it wait.
  const sim::RunOutcome out = run_world("traffic");
  EXPECT_EQ(out.reason, sim::EndReason::kCollision);
  EXPECT_EQ(out.collided_object, 0);
}

}  // namespace
}  // namespace crossbench::test
