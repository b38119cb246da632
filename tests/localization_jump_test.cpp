// The navigator under a localization that corrects itself at once, as a loop closure does:
// its local maps start again, so that no surface is mapped twice the correction apart, and
// the mission goes on from the corrected pose.
#include <gtest/gtest.h>

#include <functional>

#include "mapping/map_builder.hpp"
#include "navigation/navigator.hpp"
#include "sim/simulator.hpp"
#include "sim/world.hpp"
#include "tests/test_support.hpp"
#include "tools/forwarding_autonomy.hpp"
#include "tools/navigator_setup.hpp"
#include "tools/scenario/scenario.hpp"

namespace crossbench::test {
namespace {

// A localization that is off by `error` until `at_s`, then right: the pose it passes on
// jumps by error^-1 there.
class CorrectedAt : public tools::ForwardingAutonomy {
 public:
  CorrectedAt(robot::Autonomy& inner, const Eigen::Isometry3d& error, double at_s)
      : ForwardingAutonomy(inner), error_(error), at_(robot::from_seconds(at_s)) {}
  void on_odometry(const robot::Odometry& odometry) override {
    robot::Odometry given = odometry;
    if (odometry.stamp < at_) given.T_odom_base = error_ * odometry.T_odom_base;
    inner_.on_odometry(given);
  }

 private:
  Eigen::Isometry3d error_;
  robot::TimeNs at_;
};

struct JumpRun {
  sim::EndReason reason = sim::EndReason::kNone;
  std::size_t pose_jumps = 0;
  int known = 0;  // local elevation cells known 2 s after the correction
  int off = 0;    // of them, more than 0.1 m from the true ground
};

// The flagship mission, its localization 0.39 m across, 0.2 m up and 0.6 deg off until 8 s.
JumpRun run_with_correction(double jump_m) {
  const tools::Scenario scenario =
      tools::load_scenario(std::string(CROSSBENCH_SOURCE_DIR) + "/worlds/default.yaml");
  const sim::World world = sim::World::build(scenario.world, scenario.seed);
  mapping::MapBuilder maps(scenario.mapping, scenario.robot, tools::sensor_mounts(scenario),
                           scenario.simulation.start_xy_yaw.head<2>());
  navigation::NavigatorConfig config = tools::navigator_config(scenario, world);
  config.jump_m = jump_m;
  navigation::Navigator navigator(config, maps);
  const Eigen::Isometry3d error(Eigen::Translation3d(0.3, -0.25, 0.2) *
                                Eigen::AngleAxisd(0.01, Eigen::Vector3d::UnitZ()));
  CorrectedAt localization(navigator, error, 8.0);
  JumpRun run;
  AtTime after(10.0, [&] {
    const mapping::HeightGrid& grid = maps.local_elevation().grid();
    grid.window.for_each_position([&](int, int, std::size_t k) {
      if (grid.state[k] != mapping::HeightState::kKnown) return;
      const Eigen::Vector2d p = grid.window.centre_of(grid.window.cell_at_storage(k));
      ++run.known;
      run.off += std::abs(grid.height[k] - world.terrain().height(p.x(), p.y())) > 0.1;
    });
  });
  sim::Simulator simulator(world, scenario.robot, scenario.simulation);
  run.reason = simulator.run(localization, &after).reason;
  run.pose_jumps = navigator.stats().pose_jumps;
  return run;
}

TEST(LocalizationJump, TheNavigatorMapsAfreshFromTheCorrectedPoseAndReachesTheGoal) {
  const JumpRun restarted = run_with_correction(navigation::NavigatorConfig{}.jump_m);
  EXPECT_EQ(restarted.pose_jumps, 1u);
  EXPECT_EQ(restarted.reason, sim::EndReason::kGoalReached);
  ASSERT_GT(restarted.known, 2000);
  // Rocks and the boulders stand above the ground, and the range noise is 3 cm: a few cells.
  EXPECT_LT(restarted.off, restarted.known / 20) << restarted.off << " of " << restarted.known;

  // Not looking for jumps, the navigator keeps the ground it mapped 0.2 m high as well.
  const JumpRun kept = run_with_correction(1e9);
  EXPECT_EQ(kept.pose_jumps, 0u);
  EXPECT_GT(kept.off, kept.known / 5) << kept.off << " of " << kept.known;
  std::printf("restarted: %d of %d off; kept: %d of %d\n", restarted.off, restarted.known, kept.off,
              kept.known);
}

}  // namespace
}  // namespace crossbench::test
