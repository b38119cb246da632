// The surfel SLAM on the simulator's own messages: what moves through the field leaves its
// local map (the mapping paper's beam-based occupancy).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <optional>
#include <utility>

#include "mapping/surfel_slam.hpp"
#include "sim/simulator.hpp"
#include "sim/world.hpp"
#include "tests/test_support.hpp"
#include "tools/localized_autonomy.hpp"
#include "tools/scenario/scenario.hpp"

namespace crossbench::test {
namespace {

namespace fs = std::filesystem;

// Stands still and hands every message to the SLAM.
class StandingSlam : public robot::Autonomy {
 public:
  explicit StandingSlam(mapping::SurfelSlam& slam) : slam_(slam) {}
  std::string name() const override { return "standing_slam"; }
  void start(const robot::MissionGoal&) override {}
  void on_laser_scan(const robot::LaserScan& scan) override { slam_.on_laser_scan(scan); }
  void on_odometry(const robot::Odometry& odometry) override { slam_.on_odometry(odometry); }
  robot::DriveCommand command(robot::TimeNs) override { return {}; }

 private:
  mapping::SurfelSlam& slam_;
};

// The SLAM of a run of `scenario` on its first scanner, as tools/run_command.cpp sets it up.
struct SlamSetup {
  mapping::SensorMount mount;
  mapping::SurfelSlamConfig config;
};

SlamSetup slam_setup(const tools::Scenario& scenario) {
  SlamSetup s;
  const auto& laser = scenario.simulation.lasers.front();
  s.mount.name = laser.name;
  s.mount.T_base_sensor =
      scenario.robot.T_base_link(laser.mount_link).value() * laser.T_mount_sensor;
  s.mount.range_sigma_m = laser.sigma_near_m;
  s.config = scenario.slam;
  s.config.scan_period_s = robot::to_seconds(laser.pattern->scan_period());
  return s;
}

// Where these tests write their scenarios and trajectories.
fs::path slam_dir() {
  const fs::path dir = fs::path(CROSSBENCH_BINARY_DIR) / "test_tmp" / "slam";
  fs::create_directories(dir);
  return dir;
}

// A square of flat ground `size_m` across with `objects` (YAML list items) on it, the
// flagship's rover at (start_x, 0) and its rotating UTM-30, a goal at (goal_x, 0): written
// to slam_dir().
tools::Scenario flat_world(const std::string& name, double size_m, const std::string& objects,
                           double goal_x, double time_limit_s, double start_x = 0.0) {
  const fs::path file = slam_dir() / (name + ".yaml");
  std::ofstream(file) << "name: " << name << "\nworld:\n  terrain: {size_x_m: " << size_m
                      << ", size_y_m: " << size_m << ", generators: [{type: flat}]}\n  objects:\n"
                      << objects << "robot:\n  urdf: " << rover_urdf()
                      << "\n  start: {x: " << start_x << ", y: 0}"
                      << "\nsensors:\n  - {preset: rotating_utm30, name: utm30}\n"
                         "mission:\n  goal: {x: "
                      << goal_x << ", y: 0}\n  time_limit_s: " << time_limit_s << "\n";
  return tools::load_scenario(file);
}

// The cells of `level` wholly inside the box [lo, hi] (metres, the map frame).
std::vector<Eigen::Vector3i> cells_inside(const mapping::SurfelMap& map, int level,
                                          const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  const double s = map.cell_size(level);
  std::vector<Eigen::Vector3i> out;
  const Eigen::Vector3i a = (lo / s).array().ceil().cast<int>().matrix();
  const Eigen::Vector3i b = (hi / s).array().floor().cast<int>().matrix() - Eigen::Vector3i::Ones();
  for (int x = a.x(); x <= b.x(); ++x)
    for (int y = a.y(); y <= b.y(); ++y)
      for (int z = a.z(); z <= b.z(); ++z) out.emplace_back(x, y, z);
  return out;
}

// A person (0.5 m x 1.7 m) walks across the field 3 m in front of the standing rover, from
// y = -5 to y = 12 at 1.2 m/s, a wall 6 m behind their path (so that beams through where
// they were end somewhere: a beam without a return clears nothing). While they pass, the
// cells they fill hold points and count as occupied; three 3D scans after they have left
// the stretch y in [-2, 2], no cell of that stretch holds points or counts as occupied.
// Cells above 0.5 m only: lower ones hold the floor. (Without the misses, as a mutation,
// their cells keep their points and stay occupied: the test fails.)
TEST(SurfelSlamInTheLoop, APersonWalkingAcrossTheFieldLeavesNoGhost) {
  const fs::path file = slam_dir() / "walker.yaml";
  std::ofstream(file)
      << "name: walker\n"
         "world:\n"
         "  terrain: {size_x_m: 30, size_y_m: 30, generators: [{type: flat}]}\n"
         "  objects:\n"
         "    - {name: person, shape: cylinder, radius_m: 0.25, length_m: 1.7,\n"
         "       pose: {x: 2, y: -5},\n"
         "       path: {waypoints: [{x: 2, y: -5}, {x: 2, y: 12}],\n"
         "              speed_mps: 1.2, loop: false}}\n"
         "    - {name: wall, shape: box, size_m: [0.3, 28, 4], pose: {x: 8, y: 0}}\n"
         "robot:\n"
         "  urdf: " +
             rover_urdf() +
             "\n"
             "  start: {x: -1, y: 0}\n"
             "sensors:\n"
             "  - {preset: rotating_utm30, name: utm30}\n"
             "mission:\n"
             "  goal: {x: 10, y: 0}\n"
             "  time_limit_s: 11\n";
  const tools::Scenario scenario = tools::load_scenario(file);
  const sim::World world = sim::World::build(scenario.world, scenario.seed);
  const SlamSetup setup = slam_setup(scenario);
  mapping::SurfelSlam slam(setup.config, scenario.robot, setup.mount);
  StandingSlam autonomy(slam);

  // The stretch y in [-2, 2] of their path, 0.5-1.5 m up, and the cells inside it: 0.5 m
  // cells of level 0, 1 m cells of level 1 (level 2's 2 m cells reach the floor).
  const Eigen::Vector3d lo(1.5, -2.0, 0.5), hi(2.5, 2.0, 1.5);
  const Eigen::Vector3d hi_coarse(2.5, 2.0, 2.0);
  int passing_occupied = 0, passing_with_points = 0;
  // At 4.6 s they stand at y = 0.5, in the stretch since 2.5 s; the SLAM's first scan
  // (after its 3 s start delay) closed at 4 s.
  AtTime while_passing(4.6, [&] {
    const auto& map = slam.local_map();
    for (const auto& c :
         cells_inside(map, 0, Eigen::Vector3d(1.5, -0.5, 0.5), Eigen::Vector3d(2.5, 1.5, 1.5))) {
      passing_occupied += map.occupied(0, c);
      const auto* points = map.points(0, c);
      passing_with_points += points && !points->empty();
    }
  });
  sim::Simulator simulator(world, scenario.robot, scenario.simulation);
  simulator.run(autonomy, &while_passing);
  // The SLAM's scans are 1 s long from about 3 s on (its start delay) to the one ending at 9 s
  // or later; the person is in the stretch over 2.5-5.8 s, so the last three scans (from 6 s
  // on) come after they have left it.
  ASSERT_GE(slam.stats().scans, 6);
  EXPECT_GT(passing_occupied, 0);
  EXPECT_GT(passing_with_points, 0);

  const auto& map = slam.local_map();
  int checked = 0;
  for (int level = 0; level < 2; ++level) {
    for (const auto& c : cells_inside(map, level, lo, level == 0 ? hi : hi_coarse)) {
      ++checked;
      EXPECT_FALSE(map.occupied(level, c)) << "level " << level << " cell " << c.transpose();
      const auto* points = map.points(level, c);
      EXPECT_TRUE(!points || points->empty()) << "level " << level << " cell " << c.transpose();
    }
  }
  EXPECT_GT(checked, 20);
}

// When the rover, told to drive at once, first moves (0.05 m from its start, ground truth),
// with the SLAM in front of it holding it for at most `hold_s`; and when the SLAM's first
// 3D scan was in. Flat ground, the rotating UTM-30 (a 3D scan a second).
struct HoldTimes {
  double moved_s = -1.0;
  double slam_started_s = -1.0;
};

class WatchStart : public sim::SimulatorObserver {
 public:
  WatchStart(const mapping::SurfelSlam& slam, HoldTimes& times) : slam_(slam), times_(times) {}
  void on_sample(const sim::TrajectorySample& sample) override {
    const double t = robot::to_seconds(sample.stamp);
    if (times_.slam_started_s < 0 && slam_.started()) times_.slam_started_s = t;
    if (!start_) start_ = sample.T_world_base.translation();
    if (times_.moved_s < 0 && (sample.T_world_base.translation() - *start_).head<2>().norm() > 0.05)
      times_.moved_s = t;
  }

 private:
  const mapping::SurfelSlam& slam_;
  HoldTimes& times_;
  std::optional<Eigen::Vector3d> start_;
};

HoldTimes drive_off(double hold_s) {
  const tools::Scenario scenario = flat_world(
      "hold", 20, "    - {name: wall, shape: box, size_m: [0.3, 10, 2], pose: {x: 6, y: 0}}\n", 4,
      4);
  const sim::World world = sim::World::build(scenario.world, scenario.seed);
  SlamSetup setup = slam_setup(scenario);
  setup.config.start_delay_s = 0.0;
  setup.config.start_hold_s = hold_s;
  mapping::SurfelSlam slam(setup.config, scenario.robot, setup.mount);
  ScriptedDriver ahead([](robot::TimeNs now, const robot::Odometry&) {
    robot::DriveCommand c;
    c.stamp = now;
    c.linear = 0.5;
    return c;
  });
  tools::LocalizedAutonomy localized(ahead, &slam, slam_dir() / "hold_trajectory_est.tum");
  HoldTimes times;
  WatchStart watch(slam, times);
  sim::Simulator simulator(world, scenario.robot, scenario.simulation);
  simulator.run(localized, &watch);
  return times;
}

// Held, the rover stands until the SLAM's first 3D scan (a second) is in, not for the whole
// hold; unheld it sets off at once.
TEST(SurfelSlamInTheLoop, AStartHoldKeepsTheRoverStillUntilTheFirstScanIsIn) {
  const HoldTimes held = drive_off(3.0), unheld = drive_off(0.0);
  std::printf("held: moved at %.2f s, SLAM started at %.2f s; unheld: moved at %.2f s\n",
              held.moved_s, held.slam_started_s, unheld.moved_s);
  ASSERT_GT(held.slam_started_s, 0.9);
  EXPECT_GE(held.moved_s, held.slam_started_s);
  EXPECT_LT(held.moved_s, held.slam_started_s + 1.0);
  ASSERT_GT(unheld.moved_s, 0.0);
  EXPECT_LT(unheld.moved_s, 0.9);
}

// Turns in place and hands the SLAM an odometry whose wheels slipped `slip_m_per_rad` along
// the odometry frame's x for every radian turned, as scrubbing wheels do.
class TurningWithSlip : public robot::Autonomy {
 public:
  TurningWithSlip(mapping::SurfelSlam& slam, double slip_m_per_rad)
      : slam_(slam), slip_(slip_m_per_rad) {}
  std::string name() const override { return "turning_with_slip"; }
  void start(const robot::MissionGoal&) override {}
  void on_laser_scan(const robot::LaserScan& scan) override { slam_.on_laser_scan(scan); }
  void on_odometry(const robot::Odometry& odometry) override {
    const double yaw = yaw_of(odometry.T_odom_base);
    if (last_yaw_) turned_ += std::abs(std::remainder(yaw - *last_yaw_, 2.0 * M_PI));
    last_yaw_ = yaw;
    given_ = odometry;
    given_.T_odom_base = Eigen::Translation3d(slip_ * turned_, 0.0, 0.0) * odometry.T_odom_base;
    slam_.on_odometry(given_);
  }
  robot::DriveCommand command(robot::TimeNs now) override {
    robot::DriveCommand c;
    c.stamp = now;
    const double t = robot::to_seconds(now);
    if (t > 4.0 && t < 10.0) c.angular = 0.5;
    return c;
  }
  // Where the SLAM puts the robot now.
  Eigen::Vector2d estimate() const {
    return (slam_.T_map_odom() * given_.T_odom_base).translation().head<2>();
  }
  double turned() const { return turned_; }

 private:
  mapping::SurfelSlam& slam_;
  double slip_;
  double turned_ = 0.0;
  std::optional<double> last_yaw_;
  robot::Odometry given_;
};

// The rover turns in place for 3 rad on flat ground with three boxes round it, its odometry
// slipping 0.25 m per radian (0.74 m in all, 12 cm a scan). Under the 5 cm prior per scan the
// scans follow nearly all of that slip (96 %: no scan's correction reached 4 cm); with the
// prior widened by 0.3 m per radian turned (turn_slip_m_per_rad) they keep 58 % of it. That
// they keep so much is a known limit (mapping/README.md).
TEST(SurfelSlamInTheLoop, APriorWidenedAtTurnsTakesBackTheSlipOfATurnInPlace) {
  const tools::Scenario scenario = flat_world(
      "turn", 30,
      "    - {name: a, shape: box, size_m: [1, 1, 1], pose: {x: 5, y: 2}}\n"
      "    - {name: b, shape: box, size_m: [1, 2, 1], pose: {x: -4, y: 3, yaw_deg: 30}}\n"
      "    - {name: c, shape: box, size_m: [2, 1, 1], pose: {x: 1, y: -5, yaw_deg: 60}}\n",
      8, 14);
  const sim::World world = sim::World::build(scenario.world, scenario.seed);
  const auto end_error = [&](double turn_slip, double* turned) {
    SlamSetup setup = slam_setup(scenario);
    setup.config.start_delay_s = 0.0;
    setup.config.turn_slip_m_per_rad = turn_slip;
    mapping::SurfelSlam slam(setup.config, scenario.robot, setup.mount);
    TurningWithSlip rover(slam, 0.25);
    Eigen::Vector2d truth = Eigen::Vector2d::Zero();
    sim::Simulator simulator(world, scenario.robot, scenario.simulation);
    struct Last : sim::SimulatorObserver {
      Eigen::Vector2d* at;
      void on_sample(const sim::TrajectorySample& s) override {
        *at = s.T_world_base.translation().head<2>();
      }
    } last;
    last.at = &truth;
    simulator.run(rover, &last);
    *turned = rover.turned();
    return (rover.estimate() - truth).norm();
  };
  double turned = 0.0;
  const double held = end_error(0.0, &turned);
  const double widened = end_error(0.3, &turned);
  std::printf("turned %.2f rad, slip %.2f m: SLAM ends %.3f m off (%.3f m with turn_slip 0.3)\n",
              turned, 0.25 * turned, held, widened);
  ASSERT_GT(turned, 2.5);
  const double slip = 0.25 * turned;
  EXPECT_GT(held, 0.85 * slip);
  EXPECT_LT(widened, 0.7 * slip);
}

// What a scan's surfels fix of its pose by themselves (SurfelSlamStats::scan_*_sigma), with
// the rover standing 12 m from the map's origin (so that the figures must be taken about the
// sensor, not the origin, where the heading's sigma would read as metres). With three boxes
// round it, a scan fixes its heading to 1.2 deg and its position to 9 cm (median); on flat
// ground to 4.5 deg and 18 cm, which is only what the planes' in-plane spread gives (see
// SurfelRegistrationResult::scene_information). Taken about the origin, the boxes' figure
// reads 0.30 m: the 0.12 m bound lies between the two. The walls must fix both clearly
// better than the floor alone; the ratios asked (1.5 and 2.5) are under the measured 2 and 3.8.
TEST(SurfelSlamInTheLoop, ItsStatsSayWhatEachScanFixesOfItsPose) {
  const auto median_fix = [](const tools::Scenario& scenario) {
    const sim::World world = sim::World::build(scenario.world, scenario.seed);
    SlamSetup setup = slam_setup(scenario);
    setup.config.start_delay_s = 0.0;
    mapping::SurfelSlam slam(setup.config, scenario.robot, setup.mount);
    StandingSlam autonomy(slam);
    sim::Simulator simulator(world, scenario.robot, scenario.simulation);
    simulator.run(autonomy);
    const auto median = [](std::vector<double> v) {
      std::sort(v.begin(), v.end());
      return v.empty() ? std::nan("") : v[v.size() / 2];
    };
    const auto& stats = slam.stats();
    EXPECT_EQ(stats.scan_horizontal_sigma_m.size(), stats.scan_heading_sigma_rad.size());
    EXPECT_GE(stats.scan_horizontal_sigma_m.size(), 3u);
    return std::make_pair(median(stats.scan_horizontal_sigma_m),
                          median(stats.scan_heading_sigma_rad) * 180.0 / M_PI);
  };
  const auto [flat_m, flat_deg] = median_fix(flat_world("fix_flat", 40, "    []\n", 20, 5, 12));
  const auto [boxes_m, boxes_deg] = median_fix(flat_world(
      "fix_boxes", 40,
      "    - {name: a, shape: box, size_m: [1, 1, 1], pose: {x: 17, y: 2}}\n"
      "    - {name: b, shape: box, size_m: [1, 2, 1], pose: {x: 8, y: 3, yaw_deg: 30}}\n"
      "    - {name: c, shape: box, size_m: [2, 1, 1], pose: {x: 13, y: -5, yaw_deg: 60}}\n",
      20, 5, 12));
  std::printf("a scan fixes, median: flat %.3g m / %.3g deg, with boxes %.3g m / %.3g deg\n",
              flat_m, flat_deg, boxes_m, boxes_deg);
  EXPECT_LT(boxes_m, 0.12);
  EXPECT_LT(boxes_deg, 2.0);
  EXPECT_GT(flat_m, 1.5 * boxes_m);
  EXPECT_GT(flat_deg, 2.5 * boxes_deg);
}

}  // namespace
}  // namespace crossbench::test
