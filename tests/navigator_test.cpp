// The navigator driving a kinematic robot on perfect odometry (no scanner: every cell unknown,
// which the planner takes as open ground), so that only its own decisions are tested.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "mapping/map_builder.hpp"
#include "navigation/navigator.hpp"
#include "tools/navigator_setup.hpp"
#include "tools/scenario/scenario.hpp"

namespace crossbench::test {
namespace {

// Drives from the origin, heading along x, to `goal` on the commands it is given (a unicycle,
// 40 Hz); the time at which the navigator says it arrived, or a negative value if it did not
// by `limit_s`.
double arrival_time(const Eigen::Vector2d& goal, double limit_s) {
  static const tools::Scenario scenario =
      tools::load_scenario(std::string(CROSSBENCH_SOURCE_DIR) + "/worlds/default.yaml");
  mapping::MapBuilder maps(scenario.mapping, scenario.robot, tools::sensor_mounts(scenario),
                           Eigen::Vector2d::Zero());
  navigation::Navigator navigator(navigation::NavigatorConfig{}, maps);
  robot::MissionGoal mission;
  mission.waypoints = {goal};
  mission.tolerance = 0.5;
  navigator.start(mission);
  constexpr double kDt = 0.025;
  double x = 0.0, y = 0.0, yaw = 0.0, v = 0.0, w = 0.0;
  for (int k = 0; k * kDt <= limit_s; ++k) {
    robot::Odometry odometry;
    odometry.stamp = robot::from_seconds(k * kDt);
    odometry.T_odom_base =
        Eigen::Translation3d(x, y, 0.0) * Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ());
    odometry.linear_velocity_base = Eigen::Vector3d(v, 0.0, 0.0);
    odometry.angular_velocity_base = Eigen::Vector3d(0.0, 0.0, w);
    navigator.on_odometry(odometry);
    const robot::DriveCommand cmd = navigator.command(odometry.stamp);
    if (navigator.arrived()) return k * kDt;
    v = cmd.linear;
    w = cmd.angular;
    x += v * std::cos(yaw) * kDt;
    y += v * std::sin(yaw) * kDt;
    yaw += w * kDt;
  }
  return -1.0;
}

// A goal just beyond the local map at the first plans is planned to at the map's edge, and
// that path, ending up to two cells short of the goal, is kept once the goal is in reach (a
// new one costs no less). Its end must then lead to the goal itself: the follower stops at a
// path's end, and the waypoint counts only within 0.15 m of it (a fraction of the mission's
// tolerance), so a path that ends farther off left the rover standing until its time ran out
// (slam_loop, seed 1 with a changed registration: 480 s at its second waypoint).
TEST(Navigator, APathKeptFromBeforeTheGoalWasInReachStillEndsAtTheGoal) {
  // The local map is 24 m wide: its planning window reaches 11.9 m from the robot's cell.
  int missed = 0, runs = 0;
  for (double d = 11.9; d <= 12.2; d += 0.03) {
    for (double bearing_deg : {0.0, 17.0}) {
      const double b = bearing_deg * M_PI / 180.0;
      const double t = arrival_time(d * Eigen::Vector2d(std::cos(b), std::sin(b)), 60.0);
      ++runs;
      if (t < 0.0) {
        ++missed;
        std::printf("not arrived: goal %.2f m off at %.0f deg\n", d, bearing_deg);
      }
    }
  }
  EXPECT_EQ(missed, 0) << missed << " of " << runs << " goals not reached";
}

}  // namespace
}  // namespace crossbench::test
