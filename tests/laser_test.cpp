// The laser model against geometry that can be computed by hand.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>

#include "mapping/mount_calibration.hpp"
#include "mapping/scan_deskew.hpp"
#include "robot/input_error.hpp"
#include "sim/faults.hpp"
#include "sim/laser/embree_scene.hpp"
#include "sim/laser/laser_model.hpp"
#include "tests/test_support.hpp"

namespace crossbench::test {
namespace {

using namespace crossbench::sim::laser;
constexpr double kDeg = std::numbers::pi / 180.0;

// The rover parked far below the terrain, out of every ray's way.
const Eigen::Isometry3d kRobotAway(Eigen::Translation3d(0, 0, -100));

Eigen::Isometry3d at(double x, double y, double z) {
  return Eigen::Isometry3d(Eigen::Translation3d(x, y, z));
}

LaserConfig exact(LaserConfig c) {
  c.noise = false;
  c.quantize = false;
  c.mixed_pixels = false;
  return c;
}

// A CSV pattern of pulses straight ahead (azimuth 0, elevation 0), one per millisecond.
// Each test writes its own file: CTest runs the tests of this program in parallel.
std::shared_ptr<const ScanPattern> straight_ahead(int pulses) {
  const std::string test = ::testing::UnitTest::GetInstance()->current_test_info()->name();
  const auto file =
      std::filesystem::path(CROSSBENCH_BINARY_DIR) / "test_tmp" / ("ahead_" + test + ".csv");
  std::filesystem::create_directories(file.parent_path());
  std::ofstream out(file);
  out << "time_s,azimuth_deg,elevation_deg\n";
  for (int i = 0; i < pulses; ++i) out << i * 1e-3 << ",0,0\n";
  out.close();
  return make_csv_pattern(file);
}

struct Bench {
  explicit Bench(sim::WorldConfig config)
      : world(sim::World::build(config, 1)), rover(load_rover()), scene(world, rover) {
    scene.update(0, kRobotAway, std::vector<double>(rover.wheels.size(), 0.0));
  }
  std::vector<robot::LaserReturn> scan(LaserModel& laser, robot::TimeNs t1,
                                       const Eigen::Isometry3d& T0, const Eigen::Isometry3d& T1,
                                       int threads = 1) {
    std::vector<robot::LaserReturn> out;
    laser.scan(0, t1, T0, T1, scene, threads, out);
    return out;
  }
  sim::World world;
  robot::RobotModel rover;
  EmbreeScene scene;
};

sim::Material robot_material() { return sim::Material{"robot", 0.5, 0.0, 0.5, 1.4}; }

TEST(Laser, RangeToAPlaneIsTheAnalyticOneAndGrazingBeamsGetNoEcho) {
  sim::WorldConfig config = world_with(sim::FlatTerrain{}, 40.0);
  config.materials[0].reflectivity = 0.9;
  config.materials[0].critical_incidence = 70.0 * kDeg;
  Bench bench(config);
  LaserModel laser(exact(helpmate_spiral()), bench.world.materials(), robot_material(), 1);
  const double h = 1.0;
  const auto returns =
      bench.scan(laser, robot::from_seconds(0.8), at(0.3, -0.2, h), at(0.3, -0.2, h));
  ASSERT_EQ(returns.size(), 20000u);  // one nod cycle at 25 kHz
  int seen = 0, grazing = 0;
  for (const auto& r : returns) {
    const double down = -r.elevation;
    // Incidence on the ground is 90 deg - depression; beyond 70 deg nothing comes back.
    if (down < 20.0 * kDeg - 1e-4) {
      EXPECT_EQ(r.range, 0.f) << r.elevation;
      grazing += 1;
      continue;
    }
    if (down < 20.0 * kDeg + 1e-4) continue;  // the boundary itself
    const double expected = h / std::sin(down);
    if (expected > 12.0) continue;
    ASSERT_GT(r.range, 0.f) << "elevation " << r.elevation << " azimuth " << r.azimuth;
    EXPECT_NEAR(r.range, expected, 1e-3);
    ++seen;
  }
  EXPECT_GT(seen, 5000);
  EXPECT_GT(grazing, 5000);
}

TEST(Laser, DarkSurfacesGoUnseenPastTheirReducedRangeWhileBrightOnesAreSeenTo12m) {
  const auto range_to_wall = [](double distance, double reflectivity) {
    sim::WorldConfig config = world_with(sim::FlatTerrain{-5.0}, 60.0, 1.0);
    config.materials.push_back(sim::Material{"wall", 0.8, 0.02, reflectivity, 1.4});
    sim::ObjectConfig wall;
    wall.box_size = Eigen::Vector3d(0.2, 10.0, 10.0);
    wall.position = Eigen::Vector3d(distance + 0.1, 0.0, 0.0);
    wall.z = 0.0;
    wall.material = "wall";
    config.objects.push_back(wall);
    Bench bench(config);
    LaserConfig c = exact(helpmate_spiral());
    c.pattern = straight_ahead(5);
    LaserModel laser(c, bench.world.materials(), robot_material(), 1);
    return bench.scan(laser, robot::from_seconds(0.005), at(0, 0, 0), at(0, 0, 0)).front().range;
  };
  // Model: seen while rho cos(incidence) / r^2 >= 0.9 / 12^2, i.e. to 12 sqrt(rho / 0.9).
  EXPECT_NEAR(range_to_wall(11.9, 0.9), 11.9, 1e-3);  // bright: the declared 12 m
  EXPECT_NEAR(range_to_wall(3.9, 0.1), 3.9, 1e-3);    // dark (10 %): still seen at 3.9 m
  EXPECT_EQ(range_to_wall(4.1, 0.1), 0.f);            // ... but not past 4 m, as the report found
  EXPECT_NEAR(range_to_wall(6.0, 0.9), 6.0, 1e-3);
  EXPECT_EQ(range_to_wall(6.0, 0.1), 0.f);
}

TEST(Laser, GlitteringSurfacesReturnOnlyNearNormalIncidence) {
  const auto echo_at = [](double yaw_deg) {
    sim::WorldConfig config = world_with(sim::FlatTerrain{-5.0}, 40.0, 1.0);
    sim::Material steel{"steel", 0.5, 0.01, 0.9, 1.4};
    steel.specular = true;
    steel.specular_cone = 5.0 * kDeg;
    config.materials.push_back(steel);
    sim::ObjectConfig plate;
    plate.box_size = Eigen::Vector3d(0.05, 4.0, 4.0);
    plate.position = Eigen::Vector3d(3.0, 0.0, 0.0);
    plate.z = 0.0;  // centred on the beam
    plate.rpy = Eigen::Vector3d(0, 0, yaw_deg * kDeg);
    plate.material = "steel";
    config.objects.push_back(plate);
    Bench bench(config);
    LaserConfig c = exact(helpmate_spiral());
    c.pattern = straight_ahead(2);
    LaserModel laser(c, bench.world.materials(), robot_material(), 1);
    return bench.scan(laser, robot::from_seconds(0.001), at(0, 0, 0), at(0, 0, 0)).front().range;
  };
  EXPECT_GT(echo_at(0.0), 0.f);
  EXPECT_GT(echo_at(4.0), 0.f);
  EXPECT_EQ(echo_at(10.0), 0.f);
}

TEST(Laser, RaysAlongTheTerrainGridLinesDoNotFallThroughSharedEdges) {
  sim::WorldConfig config = world_with(sim::FlatTerrain{}, 20.0, 0.1);
  config.materials[0].reflectivity = 0.9;
  Bench bench(config);
  const auto file = std::filesystem::path(CROSSBENCH_BINARY_DIR) / "test_tmp" / "grid_lines.csv";
  {
    std::ofstream out(file);
    int i = 0;
    for (int az = 0; az < 360; az += 45) {
      for (int el = -80; el <= -20; el += 10) out << 1e-4 * i++ << "," << az << "," << el << "\n";
    }
  }
  LaserConfig c = exact(helpmate_spiral());
  c.pattern = make_csv_pattern(file);
  LaserModel laser(c, bench.world.materials(), robot_material(), 1);
  // Above a grid vertex: every ray runs in a plane of grid lines or diagonals, and lands on
  // shared edges.
  const auto returns =
      bench.scan(laser, robot::from_seconds(56e-4), at(0.3, 0.5, 1.0), at(0.3, 0.5, 1.0));
  ASSERT_EQ(returns.size(), 56u);
  for (const auto& r : returns) {
    EXPECT_NEAR(r.range, 1.0 / std::sin(-r.elevation), 1e-3) << r.azimuth << " " << r.elevation;
  }
}

TEST(Laser, SpiralAt750RpmHasTable1sSpacingAndNod) {
  auto pattern = make_spiral(SpiralConfig{});
  std::vector<Pulse> second;
  pattern->pulses(0, robot::kNsPerSecond, second);
  EXPECT_EQ(second.size(), 25000u);
  std::vector<Pulse> revolution;
  pattern->pulses(0, robot::from_seconds(0.08), revolution);
  ASSERT_EQ(revolution.size(), 2000u);
  for (std::size_t i = 1; i < revolution.size(); ++i) {
    const double step =
        std::remainder(revolution[i].azimuth - revolution[i - 1].azimuth, 2 * std::numbers::pi);
    ASSERT_NEAR(step, 0.18 * kDeg, 1e-6);
  }
  // One nod cycle of 10 revolutions: down from 0 to -45 deg in 5, back in 5, so 9 deg per
  // revolution.
  std::vector<Pulse> nod;
  pattern->pulses(0, robot::from_seconds(0.8), nod);
  float lowest = 0.f, highest = -1.f;
  for (const auto& p : nod) {
    lowest = std::min(lowest, p.elevation);
    highest = std::max(highest, p.elevation);
  }
  EXPECT_NEAR(lowest, -45.0 * kDeg, 1e-3);
  EXPECT_NEAR(highest, 0.0, 1e-6);
  for (int rev = 0; rev <= 5; ++rev)
    EXPECT_NEAR(nod[rev * 2000].elevation, -9.0 * rev * kDeg, 1e-4) << rev;
  EXPECT_EQ(pattern->scan_period(), robot::from_seconds(0.8));
  EXPECT_EQ(pattern->slice_period(), robot::from_seconds(0.008));
  // Windows cut anywhere give the same pulses.
  std::vector<Pulse> a, b;
  pattern->pulses(0, 777777, a);
  pattern->pulses(777777, robot::from_seconds(0.08), a);
  pattern->pulses(0, robot::from_seconds(0.08), b);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i].time, b[i].time);
}

TEST(Laser, RotatingUtmClosesAScanOfAbout43000ReturnsEveryHalfTurn) {
  auto pattern = make_rotating_fan(RotatingFanConfig{});
  std::vector<Pulse> scan;
  pattern->pulses(0, pattern->scan_period(), scan);
  EXPECT_EQ(pattern->scan_period(), robot::kNsPerSecond);
  EXPECT_EQ(scan.size(), 40u * 1081u);
  EXPECT_EQ(pattern->slice_period(), robot::from_seconds(0.025));
}

// A pattern's pulses over [0, seconds), asked for one physics step (6.25 ms) at a time, as
// the simulator asks.
std::vector<Pulse> in_physics_steps(const ScanPattern& pattern, double seconds) {
  std::vector<Pulse> pulses;
  for (robot::TimeNs t = 0; t < robot::from_seconds(seconds); t += 6'250'000)
    pattern.pulses(t, t + 6'250'000, pulses);
  return pulses;
}

// The largest difference in direction, azimuth (as an angle) or elevation between two pulse
// lists, which must agree pulse for pulse in number, time and beam (a failure otherwise).
double worst_pulse_difference(const std::vector<Pulse>& a, const std::vector<Pulse>& b) {
  EXPECT_EQ(a.size(), b.size());
  double worst = 0.0;
  for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i) {
    if (a[i].index != b[i].index || a[i].time != b[i].time || a[i].beam != b[i].beam) {
      ADD_FAILURE() << "pulse " << i << " differs in number, time or beam";
      return std::numeric_limits<double>::infinity();
    }
    for (int k = 0; k < 3; ++k)
      worst = std::max(worst, std::abs(static_cast<double>(a[i].direction[k] - b[i].direction[k])));
    worst = std::max(worst,
                     std::abs(std::remainder(a[i].azimuth - b[i].azimuth, 2 * std::numbers::pi)));
    worst = std::max(worst, std::abs(static_cast<double>(a[i].elevation - b[i].elevation)));
  }
  return worst;
}

TEST(Laser, TheTabulatedUtmPatternIsTheComputedOneTurnAfterTurn) {
  // A stall far in the future switches the table off: every beam is computed instead.
  RotatingFanConfig computed_config;
  computed_config.mount_stalls_s = {{1000.0, 1001.0}};
  auto tabulated = make_rotating_fan(RotatingFanConfig{});
  auto computed = make_rotating_fan(computed_config);
  // Two and a half turns, in physics steps, which split lines.
  const std::vector<Pulse> a = in_physics_steps(*tabulated, 5.0);
  std::vector<Pulse> b;
  computed->pulses(0, robot::from_seconds(5.0), b);
  ASSERT_EQ(a.size(), 200u * 1081u);
  const double worst = worst_pulse_difference(a, b);
  EXPECT_LT(worst, 1e-6);  // float rounding; a wrong row or beam would be off by 0.25 deg
}

TEST(Laser, TheTabulatedSpiralIsTheComputedOneNodAfterNod) {
  // A stall far in the future switches the table off: every pulse is computed instead.
  SpiralConfig computed_config;
  computed_config.rotation_stalls_s = {{1000.0, 1001.0}};
  auto tabulated = make_spiral(SpiralConfig{});
  auto computed = make_spiral(computed_config);
  // Two and a half nod cycles (0.8 s each), in physics steps, which cross the table's end.
  const std::vector<Pulse> a = in_physics_steps(*tabulated, 2.0);
  std::vector<Pulse> b;
  computed->pulses(0, robot::from_seconds(2.0), b);
  ASSERT_EQ(a.size(), 50000u);
  const double worst = worst_pulse_difference(a, b);
  EXPECT_LT(worst, 1e-5);  // float rounding; a wrong row would be off by 0.18 deg
}

TEST(Laser, ACsvPatternRepeatsItsRowsNumberedAndTimedOn) {
  const std::string test = ::testing::UnitTest::GetInstance()->current_test_info()->name();
  const auto file = std::filesystem::path(CROSSBENCH_BINARY_DIR) / "test_tmp" / (test + ".csv");
  std::filesystem::create_directories(file.parent_path());
  {
    std::ofstream out(file);
    out << "time_s,azimuth_deg,elevation_deg\n0,0,0\n0.002,90,-10\n0.003,180,-20\n";
  }
  auto pattern = make_csv_pattern(file, 0.005);  // rows at 0, 2 and 3 ms of every 5 ms
  // 60 windows of 1.7 ms, which cut cycles anywhere: 102 ms, so 20 whole cycles and the
  // first row of the next.
  std::vector<Pulse> pulses;
  for (robot::TimeNs w = 0; w < 60; ++w)
    pattern->pulses(w * 1'700'000, (w + 1) * 1'700'000, pulses);
  const robot::TimeNs row_time[] = {0, 2'000'000, 3'000'000};
  const double row_azimuth[] = {0.0, 90.0 * kDeg, 180.0 * kDeg};
  ASSERT_EQ(pulses.size(), 61u);
  for (std::size_t i = 0; i < pulses.size(); ++i) {
    const std::size_t row = i % 3, cycle = i / 3;
    ASSERT_EQ(pulses[i].index, i);
    ASSERT_EQ(pulses[i].beam, row);
    ASSERT_EQ(pulses[i].time, static_cast<robot::TimeNs>(cycle) * 5'000'000 + row_time[row]);
    ASSERT_NEAR(pulses[i].azimuth, row_azimuth[row], 1e-6);
    ASSERT_NEAR(pulses[i].direction[2], std::sin(-10.0 * kDeg * static_cast<double>(row)), 1e-6);
  }
}

TEST(Laser, DrivingTowardsAWallSkewsTheSweepAsThePerPulsePosesPredict) {
  sim::WorldConfig config = world_with(sim::FlatTerrain{-5.0}, 60.0, 1.0);
  config.materials[0].reflectivity = 0.9;
  sim::ObjectConfig wall;
  wall.box_size = Eigen::Vector3d(0.2, 40.0, 20.0);
  wall.position = Eigen::Vector3d(5.1, 0.0, 0.0);
  wall.z = 0.0;
  config.objects.push_back(wall);
  config.materials[0].critical_incidence = 89.0 * kDeg;
  Bench bench(config);
  LaserModel laser(exact(helpmate_spiral()), bench.world.materials(), robot_material(), 1);
  // One revolution (80 ms) at 1 m/s towards the wall at x = 5.
  const double duration = 0.08;
  const auto returns =
      bench.scan(laser, robot::from_seconds(duration), at(0, 0, 0), at(duration, 0, 0));
  int checked = 0;
  double largest_skew = 0.0;
  for (const auto& r : returns) {
    const double dx = std::cos(r.elevation) * std::cos(r.azimuth);
    if (r.range <= 0.f || dx < 0.5) continue;
    const double x = robot::to_seconds(r.stamp);  // where the sensor was when this pulse left
    const double expected = (5.0 - x) / dx;
    if (expected > 11.0) continue;
    EXPECT_NEAR(r.range, expected, 1e-3);
    largest_skew = std::max(largest_skew, std::abs(r.range - 5.0 / dx));
    ++checked;
  }
  EXPECT_GT(checked, 100);
  EXPECT_GT(largest_skew, 0.05);  // a single pose for the sweep would be off by centimetres
}

TEST(Laser, RangeNoiseHasTheConfiguredStandardDeviation) {
  sim::WorldConfig config = world_with(sim::FlatTerrain{}, 40.0);
  config.materials[0].reflectivity = 0.9;
  Bench bench(config);
  LaserConfig c = helpmate_spiral();
  c.quantize = false;
  c.mixed_pixels = false;
  LaserModel laser(c, bench.world.materials(), robot_material(), 7);
  const double h = 1.5;
  const auto returns = bench.scan(laser, robot::from_seconds(1.6), at(0, 0, h), at(0, 0, h));
  double sum = 0, sum2 = 0;
  int n = 0;
  for (const auto& r : returns) {
    if (r.range <= 0.f || -r.elevation < 15.0 * kDeg) continue;
    const double e = r.range - h / std::sin(-r.elevation);
    sum += e;
    sum2 += e * e;
    ++n;
  }
  ASSERT_GT(n, 10000);
  const double mean = sum / n, sigma = std::sqrt(sum2 / n - mean * mean);
  // 10,000 draws estimate a standard deviation to 0.7 %: 3 % is over 4 of those.
  EXPECT_NEAR(sigma, 0.025, 0.03 * 0.025);
  EXPECT_NEAR(mean, 0.0, 4 * 0.025 / std::sqrt(n));
}

TEST(Laser, ReturnsAreIdenticalWithOneOrTwoThreads) {
  sim::WorldConfig config = world_with(sim::FractalTerrain{0.2, 0.7, 0.5, 8.0}, 30.0);
  config.materials[0].reflectivity = 0.9;
  Bench bench(config);
  LaserModel one(helpmate_spiral(), bench.world.materials(), robot_material(), 3);
  LaserModel two(helpmate_spiral(), bench.world.materials(), robot_material(), 3);
  const auto a = bench.scan(one, robot::from_seconds(0.4), at(0, 0, 1), at(0.2, 0, 1), 1);
  const auto b = bench.scan(two, robot::from_seconds(0.4), at(0, 0, 1), at(0.2, 0, 1), 2);
  ASSERT_EQ(a.size(), b.size());
  int hits = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a[i].range, b[i].range) << i;
    ASSERT_EQ(a[i].intensity, b[i].intensity);
    hits += a[i].range > 0.f;
  }
  EXPECT_GT(hits, 1000);
}

TEST(Laser, TheScannerSeesItsOwnMastAndChassis) {
  sim::WorldConfig config = world_with(sim::FlatTerrain{}, 20.0);
  sim::World world = sim::World::build(config, 1);
  const robot::RobotModel rover = load_rover();
  EmbreeScene scene(world, rover);
  const Eigen::Isometry3d T_world_base = at(0, 0, 0.17);
  scene.update(0, T_world_base, std::vector<double>(4, 0.0));
  LaserModel laser(exact(helpmate_spiral()), world.materials(), robot_material(), 1);
  std::vector<robot::LaserReturn> out;
  const Eigen::Isometry3d T_world_sensor = T_world_base * rover.T_base_link("laser_mount").value();
  laser.scan(0, robot::from_seconds(0.8), T_world_sensor, T_world_sensor, scene, 1, out);
  int self = 0;
  for (const auto& h : laser.last_hits()) self += h.robot;
  EXPECT_GT(self, 100);  // looking down past 30 deg behind, it sees the chassis
}

// How many of the model's last hits differ (in range by over 0.1 mm, or in being the
// robot's) from the same rays traced against the whole scene, the robot's base included.
int hits_unlike_whole_scene(const LaserModel& laser, const EmbreeScene& scene, int* self) {
  const std::vector<Ray> rays = laser.last_rays();
  const std::vector<Hit> hits = laser.last_hits();
  std::vector<TracedRay> traced(rays.size());
  for (std::size_t i = 0; i < rays.size(); ++i)
    traced[i].set(rays[i].origin, rays[i].direction, rays[i].t_near, rays[i].t_far);
  scene.trace(traced, 0, traced.size());
  int unlike = 0;
  for (std::size_t i = 0; i < rays.size(); ++i) {
    const Hit whole = scene.hit(traced[i]);
    unlike += std::abs(whole.range - hits[i].range) > 1e-4f || whole.robot != hits[i].robot;
    *self += hits[i].robot;
  }
  return unlike;
}

// The model traces the robot's base once per row of its pattern's table (it is rigid about
// the sensor); wherever the rover goes, and when the sensor is moved on it, its returns are
// those of the whole scene traced pulse by pulse.
TEST(Laser, TheBaseTracedOncePerTableRowIsWhereTheWholeSceneHasIt) {
  const sim::World world = sim::World::build(world_with(sim::FlatTerrain{}, 20.0), 1);
  const robot::RobotModel rover = load_rover();
  EmbreeScene scene(world, rover);
  LaserModel laser(exact(rotating_utm30()), world.materials(), robot_material(), 1);
  const robot::TimeNs step = 6'250'000;
  const Eigen::Isometry3d T_base_mount = rover.T_base_link("laser_mount").value();
  std::vector<robot::LaserReturn> out;
  int unlike = 0, self = 0;
  // A mount turn is 2 s, 320 steps. Two turns on the mast: the second reads every row's echo
  // from the first while the rover moves on; then a turn with the sensor 0.3 m higher on its
  // mast, where the base's echoes are new.
  for (int k = 0; k < 960; ++k) {
    const Eigen::Isometry3d T_base_sensor =
        k < 640 ? T_base_mount : Eigen::Translation3d(0, 0, 0.3) * T_base_mount;
    const Eigen::Isometry3d T_world_base =
        at(0.05 * k, 0.02 * k, 0.17) * Eigen::AngleAxisd(0.01 * k, Eigen::Vector3d::UnitZ());
    scene.update(k * step, T_world_base, std::vector<double>(4, 0.0));
    const Eigen::Isometry3d T = T_world_base * T_base_sensor;
    out.clear();  // as the simulator does each step
    laser.scan(k * step, (k + 1) * step, T, T, scene, 1, out);
    unlike += hits_unlike_whole_scene(laser, scene, &self);
  }
  EXPECT_GT(self, 50000);  // a fifth of the 259,440 pulses: the fan sweeps down over the rover
  // A ray that grazes an edge of the rover's boxes, or leaves the mast (whose top it starts
  // beyond, past the minimum range) right at that range, is decided by float rounding, which
  // the two traces do in different frames: at most one pulse in 10,000.
  EXPECT_LE(unlike, 25);
}

// One model scanning two scenes from the same pose about their robots: the second robot has
// no chassis or mast, and the model must not give it the first one's echoes.
TEST(Laser, TheBaseEchoesOfOneSceneAreNotAnothers) {
  const sim::World world = sim::World::build(world_with(sim::FlatTerrain{}, 20.0), 1);
  const robot::RobotModel rover = load_rover();
  robot::RobotModel wheels_only = rover;
  wheels_only.bodies[0].collisions.clear();
  EmbreeScene with_chassis(world, rover), without_chassis(world, wheels_only);
  LaserModel laser(exact(rotating_utm30()), world.materials(), robot_material(), 1);
  const Eigen::Isometry3d T_world_base = at(0, 0, 0.17);
  const Eigen::Isometry3d T = T_world_base * rover.T_base_link("laser_mount").value();
  std::vector<robot::LaserReturn> out;
  const robot::TimeNs step = 6'250'000;
  int unlike = 0, self_with = 0, self_without = 0;
  for (int k = 0; k < 640; ++k) {  // a mount turn in each scene
    EmbreeScene& scene = k < 320 ? with_chassis : without_chassis;
    scene.update(k * step, T_world_base, std::vector<double>(4, 0.0));
    out.clear();
    laser.scan(k * step, (k + 1) * step, T, T, scene, 1, out);
    unlike += hits_unlike_whole_scene(laser, scene, k < 320 ? &self_with : &self_without);
  }
  EXPECT_GT(self_with, 20000);
  EXPECT_LT(self_without, self_with / 4);  // the wheels alone, seen past the missing chassis
  EXPECT_LE(unlike, 18);                   // one pulse in 10,000 of 172,960, as above
}

// The range from 1 m in front of a wheel's centre back along the rover at it, with the wheel
// turned to each of `angles` (the other wheels at 0), and whether the rover was what it hit.
std::vector<std::pair<float, bool>> ranges_to_wheel(const robot::RobotModel& rover,
                                                    const std::vector<double>& angles) {
  const sim::World world = sim::World::build(world_with(sim::FlatTerrain{}, 40.0), 1);
  EmbreeScene scene(world, rover);
  const Eigen::Isometry3d T_world_base =
      at(2.0, 1.0, 3.0) * Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ());
  const robot::Wheel& wheel = rover.wheels[0];
  const Eigen::Vector3d direction = T_world_base.linear() * -Eigen::Vector3d::UnitX();
  const Eigen::Vector3d origin = T_world_base * wheel.position_base - direction;
  std::vector<std::pair<float, bool>> out;
  for (double angle : angles) {
    std::vector<double> wheel_angles(rover.wheels.size(), 0.0);
    wheel_angles[0] = angle;
    scene.update(0, T_world_base, wheel_angles);
    std::vector<TracedRay> rays(1);
    rays[0].set(origin.cast<float>(), direction.cast<float>(), 0.f, 10.f);
    scene.trace(rays, 0, 1);
    const Hit hit = scene.hit(rays[0]);
    out.emplace_back(hit.range, hit.robot);
  }
  return out;
}

// A wheel round about its axle is hit at its rim at any angle (it rides in the base's
// instance: its turning changes nothing); a wheel that is not round turns with its joint.
TEST(EmbreeScene, TheRoversWheelsAreHitWhereTheyAreAtAnyAngle) {
  robot::RobotModel rover = load_rover();
  const double radius = rover.wheels[0].radius;
  const std::vector<double> angles = {0.0, 0.1, 1.0, 2.5};
  for (const auto& [range, robot] : ranges_to_wheel(rover, angles)) {
    EXPECT_TRUE(robot);
    EXPECT_NEAR(range, 1.0 - radius, 0.002);  // a 24-sided cylinder's facets: 1.5 mm in
  }
  // The same wheel as a square plate (its axle along the plate's normal): a face at 0, a
  // corner at 45 deg.
  robot::Shape& shape = rover.bodies[rover.wheels[0].body].collisions[0].shape;
  shape.kind = robot::Shape::Kind::kBox;
  shape.box_size = Eigen::Vector3d(2 * radius, 2 * radius, 0.12);
  const auto square = ranges_to_wheel(rover, {0.0, std::numbers::pi / 4});
  EXPECT_NEAR(square[0].first, 1.0 - radius, 1e-3);
  EXPECT_NEAR(square[1].first, 1.0 - std::sqrt(2.0) * radius, 1e-3);
}

}  // namespace
}  // namespace crossbench::test

namespace crossbench::test {
namespace {

using namespace crossbench::sim::laser;

// Collects the slices the simulator hands to the autonomy.
class ScanLog : public robot::Autonomy {
 public:
  std::string name() const override { return "scan_log"; }
  void start(const robot::MissionGoal&) override {}
  void on_laser_scan(const robot::LaserScan& scan) override { scans.push_back(scan); }
  robot::DriveCommand command(robot::TimeNs) override { return {}; }
  std::vector<robot::LaserScan> scans;
};

TEST(LaserInTheLoop, TheRotatingUtmSendsOneSliceperLineWithPerPulseStamps) {
  const robot::RobotModel rover = load_rover();
  const sim::World world = sim::World::build(world_with(sim::FlatTerrain{}, 20.0), 1);
  sim::SimulatorConfig config;
  config.mission.time_limit_s = 1.0;
  config.lasers.push_back(rotating_utm30());
  sim::Simulator sim(world, rover, config);
  ScanLog log;
  sim.run(log);
  // 40 lines in the first second; the last may still be open when the run ends.
  ASSERT_GE(log.scans.size(), 39u);
  for (std::size_t i = 0; i + 1 < log.scans.size(); ++i) {
    const robot::LaserScan& s = log.scans[i];
    EXPECT_EQ(s.sequence, i);
    ASSERT_EQ(s.returns.size(), 1081u) << i;
    EXPECT_EQ(s.stamp, s.returns.front().stamp);
    const robot::TimeNs line = robot::from_seconds(0.025);
    for (const auto& r : s.returns) {
      ASSERT_GE(r.stamp, static_cast<robot::TimeNs>(i) * line);
      ASSERT_LT(r.stamp, static_cast<robot::TimeNs>(i + 1) * line);
    }
    for (std::size_t k = 1; k < s.returns.size(); ++k)
      ASSERT_GT(s.returns[k].stamp, s.returns[k - 1].stamp);
  }
}

TEST(Laser, DepthJumpsMakeMixedPixelsBetweenTheSurfacesOnlyWhenEnabled) {
  sim::WorldConfig config = world_with(sim::FlatTerrain{-5.0}, 40.0, 1.0);
  config.materials[0].reflectivity = 0.9;
  sim::ObjectConfig post, wall;
  post.box_size = Eigen::Vector3d(0.2, 0.5, 10.0);  // a post at 3 m before a wall at 8 m
  post.position = Eigen::Vector3d(3.0, 0.0, 0.0);
  post.z = 0.0;
  wall.box_size = Eigen::Vector3d(0.2, 30.0, 10.0);
  wall.position = Eigen::Vector3d(8.1, 0.0, 0.0);
  wall.z = 0.0;
  config.objects = {post, wall};
  const sim::World world = sim::World::build(config, 1);
  const robot::RobotModel rover = load_rover();
  EmbreeScene scene(world, rover);
  scene.update(0, Eigen::Isometry3d(Eigen::Translation3d(0, 0, -100)), std::vector<double>(4, 0.0));
  const auto count_between = [&](bool mixed) {
    SpiralConfig flat;
    flat.nod_depth = 0.0;  // a level ring: 2000 pulses per revolution sweep the post's edges
    LaserConfig c = helpmate_spiral(flat);
    c.noise = false;
    c.mixed_pixels = mixed;
    LaserModel laser(c, world.materials(), sim::Material{}, 1);
    std::vector<robot::LaserReturn> out;
    const Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    laser.scan(0, robot::from_seconds(0.8), T, T, scene, 1, out);
    int between = 0;
    for (const auto& r : out)
      between += r.range > 3.2f && r.range < 7.9f && std::abs(r.azimuth) < 0.2f;
    return between;
  };
  EXPECT_EQ(count_between(false), 0);
  // Ten revolutions cross the two edges of the post 20 times; at probability 0.3 about six
  // of those crossings blend. At least one, in a deterministic stream.
  EXPECT_GT(count_between(true), 0);
}

TEST(Laser, CsvPatternErrorsNameTheLine) {
  const auto file = std::filesystem::path(CROSSBENCH_BINARY_DIR) / "test_tmp" / "bad_pattern.csv";
  {
    std::ofstream out(file);
    out << "time_s,azimuth_deg,elevation_deg\n0,0,0\n0.001,1,0\n0.0005,2,0\n";
  }
  try {
    make_csv_pattern(file);
    ADD_FAILURE();
  } catch (const robot::InputError& e) {
    ASSERT_EQ(e.problems().size(), 1u);
    EXPECT_EQ(e.problems()[0].line, 4);
  }
}

}  // namespace
}  // namespace crossbench::test

namespace crossbench::test {
namespace {

TEST(LaserFaultsInTheLoop, AWrongMountCharacteristicDoublesAFlatWallAsItPredicts) {
  // A wall 2 m ahead, 8 m high; the rotating UTM-30 at its foot sees its upper part twice
  // per mount turn, with the fan's front half and, over the top, its back half. An encoder
  // error of a1 sin(phi) has opposite signs on the two passes, so the wall comes out as two
  // surfaces; at (2, y) a turn of delta moves a point along x by 2 cos(delta) - y sin(delta) - 2.
  sim::WorldConfig config = world_with(sim::FlatTerrain{-5.0}, 60.0, 1.0);
  sim::ObjectConfig wall;
  wall.box_size = Eigen::Vector3d(0.2, 8.0, 16.0);
  wall.position = Eigen::Vector3d(2.1, 0.0, 0.0);
  wall.z = 0.0;  // its centre: the wall spans z = -8 .. 8
  config.objects.push_back(wall);
  Bench bench(config);
  LaserConfig c = exact(rotating_utm30());
  LaserModel laser(c, bench.world.materials(), robot_material(), 1);
  robot::LaserScan scan;
  scan.sensor = "utm30";
  scan.returns = bench.scan(laser, robot::from_seconds(2.0), at(0, 0, 0), at(0, 0, 0));
  const std::vector<Ray> rays = laser.last_rays();

  sim::FaultConfig f;
  f.type = sim::FaultType::kAngleCharacteristic;
  f.characteristic = {0.01, 0.0, 0.0, 0.0};  // 0.57 deg
  sim::FaultInjector faults({f}, 1, robot::from_seconds(10), {{"utm30", 30.0}});
  std::vector<robot::LaserScan> out;
  faults.on_slice(scan, robot::from_seconds(2.0), out);
  ASSERT_EQ(out.size(), 1u);

  double sum[2] = {0, 0}, predicted[2] = {0, 0};
  int n[2] = {0, 0};
  for (std::size_t i = 0; i < scan.returns.size(); ++i) {
    const auto& r = out[0].returns[i];
    if (r.range <= 0.f) continue;
    const Eigen::Vector3d truth = (rays[i].origin + r.range * rays[i].direction).cast<double>();
    if (std::abs(truth.x() - 2.0) > 1e-3 || truth.y() < 1.5 || truth.y() > 2.5 || truth.z() < 2.5)
      continue;
    const double ce = std::cos(r.elevation);
    const Eigen::Vector3d reported =
        r.range *
        Eigen::Vector3d(ce * std::cos(r.azimuth), ce * std::sin(r.azimuth), std::sin(r.elevation));
    const double phi = std::fmod(M_PI * robot::to_seconds(r.stamp), 2 * M_PI);  // 0.5 rev/s
    const double delta = 0.01 * std::sin(phi);
    const int half = std::cos(phi - std::atan2(truth.y(), truth.x())) > 0 ? 0 : 1;
    sum[half] += reported.x() - 2.0;
    predicted[half] += 2.0 * std::cos(delta) - truth.y() * std::sin(delta) - 2.0;
    ++n[half];
  }
  ASSERT_GT(n[0], 50);
  ASSERT_GT(n[1], 50);
  const double front = sum[0] / n[0], back = sum[1] / n[1];
  std::printf("wall from the front half %+.1f mm, from the back half %+.1f mm (%d, %d points)\n",
              1e3 * front, 1e3 * back, n[0], n[1]);
  EXPECT_NEAR(front, predicted[0] / n[0], 1e-3);
  EXPECT_NEAR(back, predicted[1] / n[1], 1e-3);
  EXPECT_GT(std::abs(front - back), 0.02);  // two surfaces, 2 x 2 m x 0.01 x sin(phi) apart
}

// A narrow, high corridor around the rotating UTM-30, scanned for two mount turns with a
// wrong characteristic; the calibration sees only the returns. The fan's back half looks
// over the top at 45 deg and more: the corridor's walls above the scanner are what both
// passes see (a floor or a ceiling is no help: turning about the vertical keeps it in place).
struct CalibrationCorridor {
  explicit CalibrationCorridor(bool noise) : bench(corridor()) {
    LaserConfig c = rotating_utm30();
    if (!noise) c = exact(c);
    LaserModel laser(c, bench.world.materials(), robot_material(), 1);
    robot::LaserScan scan;
    scan.sensor = "utm30";
    scan.returns = bench.scan(laser, robot::from_seconds(4.0), at(0, 0, 1), at(0, 0, 1));
    rays = laser.last_rays();
    sim::FaultConfig f;
    f.type = sim::FaultType::kAngleCharacteristic;
    f.characteristic = truth;
    sim::FaultInjector faults({f}, 1, robot::from_seconds(10), {{"utm30", 30.0}});
    std::vector<robot::LaserScan> out;
    faults.on_slice(scan, 0, out);
    returns = out.at(0).returns;
  }
  static sim::WorldConfig corridor() {
    sim::WorldConfig config = world_with(sim::FlatTerrain{}, 20.0, 0.5);
    const auto wall = [&](double x, double y, double sx, double sy) {
      sim::ObjectConfig w;
      w.box_size = Eigen::Vector3d(sx, sy, 5.0);
      w.position = Eigen::Vector3d(x, y, 0.0);
      config.objects.push_back(w);
    };
    wall(0, 0.9, 12.0, 0.2);  // faces at y = +-0.8
    wall(0, -0.9, 12.0, 0.2);
    wall(6.1, 0, 0.2, 2.0);
    wall(-6.1, 0, 0.2, 2.0);
    return config;
  }
  // The north wall's face (y = 0.8), 1 to 3 m along, as the front and the back pass place
  // it with the characteristic `c` taken out of the reported angles: mean offsets and their
  // standard errors.
  void wall_passes(const mapping::MountCharacteristic& c, double mean[2], double error[2]) const {
    double sum[2] = {0, 0}, sum2[2] = {0, 0};
    int n[2] = {0, 0};
    for (std::size_t i = 0; i < returns.size(); ++i) {
      const auto& r = returns[i];
      if (r.range <= 0.f) continue;
      const Eigen::Vector3d truth_point =
          (rays[i].origin + r.range * rays[i].direction).cast<double>();
      if (std::abs(truth_point.y() - 0.8) > 1e-3 || std::abs(truth_point.x()) < 1.0 ||
          std::abs(truth_point.x()) > 3.0)
        continue;
      const Eigen::Vector3d p =
          Eigen::Vector3d(0, 0, 1) + r.range * mapping::corrected_direction(r, {}, c);
      const double phi = M_PI * robot::to_seconds(r.stamp);
      const int half = std::cos(phi - std::atan2(truth_point.y(), truth_point.x())) > 0 ? 0 : 1;
      // A turn by delta moves (x, 0.8) across the wall by x sin(delta): opposite signs on
      // the two sides, so fold them.
      const double off = (p.y() - 0.8) * (truth_point.x() > 0 ? 1.0 : -1.0);
      sum[half] += off;
      sum2[half] += off * off;
      ++n[half];
    }
    for (int h = 0; h < 2; ++h) {
      mean[h] = sum[h] / std::max(1, n[h]);
      error[h] = std::sqrt(std::max(0.0, sum2[h] / std::max(1, n[h]) - mean[h] * mean[h]) /
                           std::max(1, n[h]));
    }
  }
  // Odd harmonics 0.57 and -0.34 deg, which double contours, and an even one, which cannot.
  mapping::MountCharacteristic truth{0.01, -0.006, 0.004, 0.0};
  Bench bench;
  std::vector<Ray> rays;
  std::vector<robot::LaserReturn> returns;
};

TEST(MountCalibration, FindsTheOddHarmonicsAndTheWallComesOutAsOneSurface) {
  const CalibrationCorridor room(false);
  const auto t0 = std::chrono::steady_clock::now();
  const auto result = mapping::calibrate_mount(room.returns, {});
  std::printf("calibration %.2f s\n",
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  const auto& c = result.characteristic;
  std::printf(
      "a1 %.5f b1 %.5f rad (truth %.5f %.5f), %zu matches, rms %.1f -> %.1f mm, %d rounds\n", c[0],
      c[1], room.truth[0], room.truth[1], result.matches, 1e3 * result.rms_before_m,
      1e3 * result.rms_after_m, result.iterations);
  EXPECT_NEAR(c[0], room.truth[0], 2e-4);
  EXPECT_NEAR(c[1], room.truth[1], 2e-4);
  double before[2], after[2], error[2];
  room.wall_passes({0, 0, 0, 0}, before, error);
  room.wall_passes(c, after, error);
  std::printf("wall passes apart: %.1f mm before, %.2f mm after\n",
              1e3 * std::abs(before[0] - before[1]), 1e3 * std::abs(after[0] - after[1]));
  EXPECT_GT(std::abs(before[0] - before[1]), 0.01);  // two surfaces
  EXPECT_LT(std::abs(after[0] - after[1]), 0.001);   // one
}

TEST(MountCalibration, WithTheUtmsNoiseTheWallComesOutAsOneWithinTheNoise) {
  const CalibrationCorridor room(true);
  const auto result = mapping::calibrate_mount(room.returns, {});
  const auto& c = result.characteristic;
  const double sigma = std::sqrt(result.covariance.trace() / 2.0);
  std::printf(
      "a1 %.5f b1 %.5f rad (truth %.5f %.5f, sigma %.5f), %zu matches, rms %.1f -> %.1f mm\n", c[0],
      c[1], room.truth[0], room.truth[1], sigma, result.matches, 1e3 * result.rms_before_m,
      1e3 * result.rms_after_m);
  EXPECT_NEAR(c[0], room.truth[0], 1e-3);
  EXPECT_NEAR(c[1], room.truth[1], 1e-3);
  double before[2], after[2], error[2];
  room.wall_passes({0, 0, 0, 0}, before, error);
  room.wall_passes(c, after, error);
  const double bound = 3.0 * std::hypot(error[0], error[1]);  // the means' own noise
  std::printf("wall passes apart: %.1f mm before, %.1f mm after (noise bound %.1f mm)\n",
              1e3 * std::abs(before[0] - before[1]), 1e3 * std::abs(after[0] - after[1]),
              1e3 * bound);
  EXPECT_GT(std::abs(before[0] - before[1]), bound);
  EXPECT_LT(std::abs(after[0] - after[1]), bound);
}

TEST(ScanDeskew, AScanTakenWhileDrivingAtAWallReadsAsTakenFromOnePose) {
  // The rotating UTM-30 closes a 3D scan in 1 s while the rover drives at 1 m/s towards a
  // wall whose face is at x = 6; the fan's front half sweeps the wall in the scan's first
  // tenths of a second. Placed from the scan's last pose, the raw returns put the wall up to
  // the distance driven since too far; deskewed with the poses of their own times (the
  // odometry's, here exact) they lie on one plane 5 m ahead.
  sim::WorldConfig config = world_with(sim::FlatTerrain{}, 40.0, 0.5);
  sim::ObjectConfig wall;
  wall.box_size = Eigen::Vector3d(0.2, 12.0, 4.0);
  wall.position = Eigen::Vector3d(6.1, 0.0, 0.0);
  config.objects.push_back(wall);
  Bench bench(config);
  LaserModel laser(exact(rotating_utm30()), bench.world.materials(), robot_material(), 1);
  const robot::TimeNs end = robot::from_seconds(1.0);
  const auto returns = bench.scan(laser, end, at(0, 0, 1), at(1, 0, 1));
  const std::vector<Ray> rays = laser.last_rays();
  mapping::PoseBuffer poses;
  for (int k = 0; k <= 100; ++k) {
    mapping::StampedPose p;
    p.stamp = robot::from_seconds(0.01 * k);
    p.T_map_base = at(0.01 * k, 0, 1);
    poses.add(p);
  }
  const auto deskewed =
      mapping::deskew_scan(returns, poses, Eigen::Isometry3d::Identity(), end, 0.0);
  ASSERT_TRUE(deskewed);
  // Beams keep the returns' order, those with an echo only.
  double worst = 0.0, raw_worst = 0.0;
  int on_wall = 0;
  std::size_t b = 0;
  for (std::size_t i = 0; i < returns.size(); ++i) {
    const auto& r = returns[i];
    if (!(r.range > 0.f)) continue;
    const auto& beam = deskewed->beams[b++];
    const Eigen::Vector3d truth = (rays[i].origin + r.range * rays[i].direction).cast<double>();
    if (std::abs(truth.x() - 6.0) > 1e-3 || std::abs(truth.y()) > 5.0) continue;
    ++on_wall;
    worst = std::max(worst, std::abs(beam.point.x() - 5.0));
    const double ce = std::cos(r.elevation);
    const double raw_x = r.range * ce * std::cos(r.azimuth);  // as if from the last pose
    raw_worst = std::max(raw_worst, std::abs(raw_x - 5.0));
    EXPECT_NEAR(beam.origin.x(), robot::to_seconds(r.stamp) - 1.0, 0.002);
  }
  ASSERT_EQ(b, deskewed->beams.size());
  std::printf("%d wall returns: raw up to %.3f m off the plane, deskewed within %.2f mm\n", on_wall,
              raw_worst, 1e3 * worst);
  ASSERT_GT(on_wall, 1000);
  EXPECT_GT(raw_worst, 0.8);
  EXPECT_LT(worst, 0.002);  // a chunk of 32 returns spans under a millisecond: under 1 mm
}

}  // namespace
}  // namespace crossbench::test
