// The multiresolution surfel map and surfel registration, on geometry with known answers and
// on simulated scans of the planetary world with known offsets.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <numbers>
#include <random>

#include <Eigen/Eigenvalues>
#include <sstream>

#include "mapping/pcl_registration.hpp"
#include "mapping/surfel_map.hpp"
#include "mapping/surfel_registration.hpp"
#include "mapping/surfel_slam.hpp"
#include "sim/laser/embree_scene.hpp"
#include "sim/laser/laser_model.hpp"
#include "sim/world.hpp"
#include "tests/test_support.hpp"
#include "tools/scenario/scenario.hpp"

namespace crossbench::test {
namespace {

using mapping::SurfelMap;
using mapping::SurfelMapConfig;
constexpr double kDeg = std::numbers::pi / 180.0;

TEST(SurfelMap, ASurfelIsTheMeanAndCovarianceOfItsCellsPoints) {
  SurfelMapConfig c;
  c.levels = 2;
  c.half_cells = 4;
  c.finest_cell_m = 1.0;
  SurfelMap map(c);
  // A 5 x 5 grid of points on z = 0.3 inside cell (0, 0, 0), 0.1 m apart.
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 5; ++j) map.insert(Eigen::Vector3d(0.3 + 0.1 * i, 0.3 + 0.1 * j, 0.3));
  mapping::Surfel s;
  ASSERT_TRUE(map.surfel(0, Eigen::Vector3i::Zero(), s));
  EXPECT_EQ(s.points, 25);
  EXPECT_NEAR((s.mean - Eigen::Vector3d(0.5, 0.5, 0.3)).norm(), 0.0, 1e-6);
  // Sample variance of x: 5 points each at -0.2, -0.1, 0, 0.1, 0.2, so 0.5 / 24; the points
  // lie in a plane.
  EXPECT_NEAR(s.covariance(0, 0), 0.5 / 24, 1e-6);
  EXPECT_NEAR(s.covariance(1, 1), 0.5 / 24, 1e-6);
  EXPECT_NEAR(s.covariance(2, 2), 0.0, 1e-9);
  EXPECT_NEAR(s.covariance(0, 1), 0.0, 1e-9);
  // The level-1 cell holding them is inside the finer window, so surfels(1) skips it.
  EXPECT_TRUE(map.covered_by_finer(1, Eigen::Vector3i::Zero()));
  EXPECT_EQ(map.surfels(1).size(), 0u);
  EXPECT_EQ(map.surfels(1, false).size(), 1u);
  EXPECT_EQ(map.all_surfels().size(), 1u);
}

TEST(SurfelMap, TheRingBufferKeepsTheLatestPointsAndTheirStatistics) {
  SurfelMapConfig c;
  c.levels = 1;
  c.half_cells = 2;
  c.max_points_per_cell = 100;
  SurfelMap map(c);
  for (int i = 0; i < 100; ++i) map.insert(Eigen::Vector3d(0.01 * (i % 10), 0.01 * (i / 10), 0.1));
  for (int i = 0; i < 100; ++i) map.insert(Eigen::Vector3d(0.01 * (i % 10), 0.01 * (i / 10), 0.4));
  mapping::Surfel s;
  ASSERT_TRUE(map.surfel(0, Eigen::Vector3i::Zero(), s));
  EXPECT_EQ(s.points, 100);
  EXPECT_NEAR(s.mean.z(), 0.4, 1e-6);  // the first hundred left the buffer and the surfel
  EXPECT_NEAR(s.covariance(2, 2), 0.0, 1e-9);
  EXPECT_EQ(map.points(0, Eigen::Vector3i::Zero())->size(), 100u);
}

TEST(SurfelMap, RecentringForgetsWhatLeftTheWindowAndCopiesNothing) {
  SurfelMapConfig c;
  c.levels = 1;
  c.half_cells = 2;  // 4 cells of 0.5 m: [-1, 1) around the centre
  SurfelMap map(c);
  for (int i = 0; i < 20; ++i) map.insert(Eigen::Vector3d(0.1 + 0.01 * i, 0.1, 0.1));
  EXPECT_EQ(map.cells_with_points(0), 1u);
  map.recentre(Eigen::Vector3d(3.0, 0, 0));  // cell 0 is out of the window now
  EXPECT_EQ(map.cells_with_points(0), 0u);
  map.insert(Eigen::Vector3d(3.1, 0.1, 0.1));
  map.recentre(Eigen::Vector3d::Zero());  // back: the old points are not there any more
  mapping::Surfel s;
  EXPECT_FALSE(map.surfel(0, Eigen::Vector3i::Zero(), s));
  EXPECT_EQ(map.cells_with_points(0), 0u);
}

TEST(SurfelMap, RangeNoiseAlongGrazingBeamsDoesNotTiltTheSurfel) {
  // A 40 cm floor patch seen from 5 m away and 1 m up (11 deg grazing), 5 cm range noise: the
  // noise smears points along the beams, which tilts the scatter's normal towards the sensor
  // by about sigma^2 sin cos / var(x) = 1.7 deg; the cell takes the noise's known covariance
  // out. (The patch sits mid-cell, so that the noise does not carry points across borders.)
  SurfelMapConfig c;
  c.levels = 1;
  c.finest_cell_m = 1.0;
  c.max_points_per_cell = 0;
  SurfelMap aware(c), plain(c);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> in_cell(0.3, 0.7);
  std::normal_distribution<double> noise(0.0, 0.05);
  const Eigen::Vector3d sensor(-4.5, 0.5, 1.5);
  for (int i = 0; i < 4000; ++i) {
    const Eigen::Vector3d surface(in_cell(rng), in_cell(rng), 0.5);
    const Eigen::Vector3d beam = (surface - sensor).normalized();
    const Eigen::Vector3d p = surface + noise(rng) * beam;
    aware.insert(p, beam, 0.05);
    plain.insert(p);
  }
  const auto tilt_deg = [](const SurfelMap& map) {
    mapping::Surfel s;
    EXPECT_TRUE(map.surfel(0, Eigen::Vector3i::Zero(), s));
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(s.covariance);
    return std::acos(std::abs(es.eigenvectors().col(0).z())) / kDeg;
  };
  EXPECT_GT(tilt_deg(plain), 1.0);
  EXPECT_LT(tilt_deg(aware), 0.3);
}

// Ray casting against a floor (z = 0), a wall (x = 6) and, when `person`, a person-sized box
// at x = 3: the beams of one scan from a sensor 1 m up.
std::vector<mapping::ScanBeam> room_scan(bool person) {
  const Eigen::Vector3d origin(0, 0, 1);
  std::vector<mapping::ScanBeam> beams;
  for (double az = -30; az <= 30; az += 0.5)
    for (double el = -30; el <= 15; el += 0.5) {
      const Eigen::Vector3d d(std::cos(el * kDeg) * std::cos(az * kDeg),
                              std::cos(el * kDeg) * std::sin(az * kDeg), std::sin(el * kDeg));
      double t = (6.0 - origin.x()) / d.x();                // wall
      if (d.z() < 0) t = std::min(t, -origin.z() / d.z());  // floor
      if (person) {  // slabs of the box [2.8, 3.2] x [-0.2, 0.2] x [0, 1.8]
        const Eigen::Vector3d lo(2.8, -0.2, 0.0), hi(3.2, 0.2, 1.8);
        double t0 = 0, t1 = 1e9;
        for (int a = 0; a < 3; ++a) {
          if (std::abs(d[a]) < 1e-12) {
            if (origin[a] < lo[a] || origin[a] > hi[a]) t0 = 1e9;
            continue;
          }
          double ta = (lo[a] - origin[a]) / d[a], tb = (hi[a] - origin[a]) / d[a];
          if (ta > tb) std::swap(ta, tb);
          t0 = std::max(t0, ta);
          t1 = std::min(t1, tb);
        }
        if (t0 <= t1 && t0 < t) t = t0;
      }
      beams.push_back({origin, origin + t * d, 0.0});
    }
  return beams;
}

TEST(SurfelMap, APersonWhoWalkedAwayLeavesNoGhostAfterThreeScans) {
  SurfelMapConfig c;
  c.finest_cell_m = 0.25;
  SurfelMap map(c);
  for (int k = 0; k < 3; ++k) map.insert_scan(room_scan(true));
  // The cells that only the person's points reached, at every level.
  SurfelMap statics(c);
  statics.insert_scan(room_scan(false));
  std::vector<std::pair<int, Eigen::Vector3i>> person_cells;
  for (const auto& b : room_scan(true))
    for (int l = 0; l < c.levels; ++l) {
      const Eigen::Vector3i key = map.cell_of(l, b.point);
      if (!map.in_window(l, key)) continue;
      const auto* static_points = statics.points(l, key);
      if (static_points && !static_points->empty()) continue;
      if (std::find(person_cells.begin(), person_cells.end(), std::make_pair(l, key)) ==
          person_cells.end())
        person_cells.emplace_back(l, key);
    }
  ASSERT_GT(person_cells.size(), 10u);
  for (const auto& [l, key] : person_cells) ASSERT_TRUE(map.occupied(l, key));

  for (int k = 0; k < 3; ++k) map.insert_scan(room_scan(false));
  int ghosts = 0;
  for (const auto& [l, key] : person_cells) {
    const auto* points = map.points(l, key);
    if ((points && !points->empty()) || map.occupied(l, key)) ++ghosts;
  }
  EXPECT_EQ(ghosts, 0) << "of " << person_cells.size() << " cells on the person's place";
  // The wall behind the person's place stays, at the levels that reach it (6 m: not the
  // finest, whose window ends at 4 m).
  const Eigen::Vector3d wall = room_scan(false)[static_cast<std::size_t>(60 * 91 + 60)].point;
  ASSERT_NEAR(wall.x(), 6.0, 1e-9);
  for (int l = 1; l < c.levels; ++l) EXPECT_TRUE(map.occupied(l, map.cell_of(l, wall)));
}

TEST(SurfelMap, ImpossibleParametersAreRefused) {
  SurfelMapConfig c;
  c.finest_cell_m = 0.0;
  EXPECT_THROW(SurfelMap{c}, std::invalid_argument);
  c = {};
  c.levels = 0;
  EXPECT_THROW(SurfelMap{c}, std::invalid_argument);
}

struct Return {
  Eigen::Vector3d point, beam;
  double sigma_m;
};

// Full 3D scans of the rotating UTM-30 in the report's industrial lab (walls, cabinets,
// cartons), as world points, the rover parked out of the rays' way. The lab, not the
// planetary field: one scan of gently rolling ground constrains the pose along the ground
// only through its few rocks, which is the SLAM's business (many scans), not this test's.
class LabScans : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    scenario_ = new tools::Scenario(tools::load_scenario(source_dir() + "/worlds/lab.yaml"));
    world_ = new sim::World(sim::World::build(scenario_->world, scenario_->seed));
    scene_ = new sim::laser::EmbreeScene(*world_, scenario_->robot);
    scene_->update(0, Eigen::Isometry3d(Eigen::Translation3d(0, 0, -100)),
                   std::vector<double>(scenario_->robot.wheels.size(), 0.0));
  }
  static void TearDownTestSuite() {
    delete scene_;
    delete world_;
    delete scenario_;
  }

  static std::vector<Return> scan(const Eigen::Isometry3d& T_world_sensor, bool noise,
                                  std::uint64_t seed = 1) {
    sim::laser::LaserConfig config = sim::laser::rotating_utm30();
    config.noise = noise;
    config.quantize = noise;
    config.mixed_pixels = false;
    sim::laser::LaserModel laser(config, world_->materials(), sim::Material{}, seed);
    std::vector<robot::LaserReturn> returns;
    laser.scan(0, config.pattern->scan_period(), T_world_sensor, T_world_sensor, *scene_, 1,
               returns);
    std::vector<Return> points;
    const std::vector<sim::laser::Ray> rays = laser.last_rays();
    for (std::size_t i = 0; i < returns.size(); ++i) {
      if (returns[i].range <= 0.f) continue;
      const auto& ray = rays[i];
      const double sigma = !noise                                    ? 0.0
                           : returns[i].range < config.sigma_break_m ? config.sigma_near_m
                                                                     : config.sigma_far_m;
      points.push_back({(ray.origin + returns[i].range * ray.direction).cast<double>(),
                        ray.direction.cast<double>(), sigma});
    }
    return points;
  }

  // The sensor 0.8 m over the floor at (x, y), level.
  static Eigen::Isometry3d sensor_at(double x, double y) {
    return Eigen::Isometry3d(Eigen::Translation3d(x, y, world_->terrain().height(x, y) + 0.8));
  }

  static tools::Scenario* scenario_;
  static sim::World* world_;
  static sim::laser::EmbreeScene* scene_;
};
tools::Scenario* LabScans::scenario_ = nullptr;
sim::World* LabScans::world_ = nullptr;
sim::laser::EmbreeScene* LabScans::scene_ = nullptr;

// Cells of 0.25 / 0.5 / 1 m spanning 8 / 16 / 32 m: the lab is 20 m long.
SurfelMap map_of(const std::vector<Return>& points, const Eigen::Vector3d& centre,
                 int max_points = 1000) {
  SurfelMapConfig c;
  c.finest_cell_m = 0.25;
  c.max_points_per_cell = max_points;
  SurfelMap map(c, centre);
  for (const auto& r : points) map.insert(r.point, r.beam, r.sigma_m);
  return map;
}

struct PoseError {
  double translation_m, rotation_deg;
};
PoseError error_of(const Eigen::Isometry3d& estimate, const Eigen::Isometry3d& truth) {
  const Eigen::Isometry3d E = truth.inverse() * estimate;
  return {E.translation().norm(), Eigen::AngleAxisd(E.linear()).angle() / kDeg};
}

// The second scan is taken 0.3 m and 5 deg away from the first (about an axis tilted off the
// vertical), but its points are placed as if it had been taken from the first pose:
// registration from the identity must find the offset between them. Returns the error.
PoseError register_offset_scan(
    const Eigen::Isometry3d& T1,
    const std::function<std::vector<Return>(const Eigen::Isometry3d&, std::uint64_t)>& scan) {
  const Eigen::Isometry3d offset =
      Eigen::Translation3d(0.2, -0.2, 0.1) *
      Eigen::AngleAxisd(5 * kDeg, Eigen::Vector3d(0.1, 0.1, 1).normalized()) *
      Eigen::Isometry3d::Identity();
  const Eigen::Isometry3d T2 = T1 * offset;
  const Eigen::Isometry3d T_believed_true = T1 * T2.inverse();
  std::vector<Return> scene_points;
  for (auto r : scan(T2, 2)) {
    r.point = T_believed_true * r.point;
    r.beam = T_believed_true.linear() * r.beam;
    scene_points.push_back(r);
  }
  const SurfelMap model = map_of(scan(T1, 1), T1.translation());
  const SurfelMap scene = map_of(scene_points, T1.translation(), 0);
  const auto result = mapping::register_surfels(scene, model, Eigen::Isometry3d::Identity());
  const auto e = error_of(result.T_model_scene, T_believed_true.inverse());
  std::printf("at (%.0f, %.0f): %d surfels (%d matched), %d iterations, error %.2f mm %.3f deg\n",
              T1.translation().x(), T1.translation().y(), result.surfels, result.matched,
              result.iterations, 1e3 * e.translation_m, e.rotation_deg);
  EXPECT_TRUE(result.converged);
  return e;
}

const Eigen::Vector2d kLabPlaces[] = {{0, 0}, {4, -1}, {-4, 1}};

TEST_F(LabScans, RegistrationFromTheIdentityRecoversAKnownOffsetWithoutNoise) {
  for (const auto& xy : kLabPlaces) {
    const auto e = register_offset_scan(
        sensor_at(xy.x(), xy.y()),
        [](const Eigen::Isometry3d& T, std::uint64_t seed) { return scan(T, false, seed); });
    EXPECT_LT(e.translation_m, 0.01) << xy.transpose();
    EXPECT_LT(e.rotation_deg, 0.2) << xy.transpose();
  }
}

// Vertical fan lines from a sensor 1.1 m over a floor, in a corner of two walls (y = 3.1 and
// x = 4.1), with the UTM's 3 cm range noise along each beam: a fan every 3 deg of azimuth
// from `first_deg`, beams every 0.5 deg of elevation, out to 8 m. The surfaces lie off the
// cells' borders (a surface on a border is split by the noise into two surfels biased either
// way: mapping README).
std::vector<Return> corner_fan_lines(double first_deg, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, 0.03);
  std::vector<Return> out;
  for (double az = first_deg; az < 360.0; az += 3.0) {
    for (double el = -60.0; el <= 60.0; el += 0.5) {
      const Eigen::Vector3d d(std::cos(el * kDeg) * std::cos(az * kDeg),
                              std::cos(el * kDeg) * std::sin(az * kDeg), std::sin(el * kDeg));
      double range = 8.0;
      if (d.z() < 0) range = std::min(range, -1.1 / d.z());
      if (d.y() > 0) range = std::min(range, 3.1 / d.y());
      if (d.x() > 0) range = std::min(range, 4.1 / d.x());
      if (range >= 8.0 || d.z() * range > 1.5) continue;  // out of reach, over the walls
      out.push_back({(range + noise(rng)) * d, d, 0.03});
    }
  }
  return out;
}

TEST(SurfelRegistration, WithRangeNoiseTwoScansOfACornerRegisterWithinTheNoisesBound) {
  // Both scans from the same pose, so the truth is the identity; the scene's fan lines fall
  // halfway between the model's. The bound: a surfel's mean is known along its normal to
  // 3 cm / sqrt(10) = 9.5 mm at worst (10 returns), each direction is fixed by at least 20
  // surfels on each map (checked below on the scene's), so one standard deviation is under
  // 9.5 * sqrt(2 / 20) = 3 mm and three come to 1 cm; over the 3 m the surfels spread, 1 cm
  // is 0.2 deg. With surfels spread in-plane by 10 cells instead of 3 these pairs ended 11-35
  // mm off (mapping/surfel_registration.cpp).
  SurfelMapConfig c;
  c.finest_cell_m = 0.25;
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    SurfelMap model(c), scene(c);
    for (const auto& r : corner_fan_lines(0.0, seed)) model.insert(r.point, r.beam, r.sigma_m);
    for (const auto& r : corner_fan_lines(1.5, seed + 100))
      scene.insert(r.point, r.beam, r.sigma_m);
    // Surfels on each surface: the wall x = 4.1, the wall y = 3.1, the floor z = -1.1.
    int on_surface[3] = {0, 0, 0};
    const double plane[3] = {4.1, 3.1, -1.1};
    for (const auto& s : scene.all_surfels())
      for (int a = 0; a < 3; ++a) on_surface[a] += std::abs(s.mean[a] - plane[a]) < 0.05;
    ASSERT_GE(std::min({on_surface[0], on_surface[1], on_surface[2]}), 20) << seed;
    const auto result = mapping::register_surfels(scene, model, Eigen::Isometry3d::Identity());
    const auto e = error_of(result.T_model_scene, Eigen::Isometry3d::Identity());
    std::printf("seed %d: %d surfels (%d, %d, %d on the walls and floor), error %.2f mm %.3f deg\n",
                static_cast<int>(seed), result.surfels, on_surface[0], on_surface[1], on_surface[2],
                1e3 * e.translation_m, e.rotation_deg);
    EXPECT_LT(e.translation_m, 0.01) << seed;
    EXPECT_LT(e.rotation_deg, 0.2) << seed;
  }
}

}  // namespace
}  // namespace crossbench::test
namespace crossbench::test {
namespace {

// The x y z of every point of an ASCII PCD file.
std::vector<Eigen::Vector3d> read_ascii_pcd(const std::string& file) {
  std::ifstream in(file);
  std::string line;
  while (std::getline(in, line) && line.rfind("DATA", 0) != 0) {
  }
  EXPECT_EQ(line, "DATA ascii") << file;
  std::vector<Eigen::Vector3d> points;
  double x, y, z;
  while (std::getline(in, line))
    if (std::istringstream(line) >> x >> y >> z) points.emplace_back(x, y, z);
  return points;
}

TEST(SurfelRegistration, RecoversAKnownTransformOfTheBunnyOntoItself) {
  // bun0 is 397 points over about 15 cm. Cells of 1.5 / 3 / 6 cm and surfels from 4 points:
  // 47 surfels. This is a narrow setting, measured: 1 or 2 cm cells, or 5 points per surfel,
  // leave 2-53 surfels and miss by 4-33 mm and 4-20 deg, so the test pins this one.
  const auto bunny = read_ascii_pcd(source_dir() + "/tests/data/pcl/bun0.pcd");
  ASSERT_EQ(bunny.size(), 397u);
  SurfelMapConfig c;
  c.levels = 3;
  c.half_cells = 16;
  c.finest_cell_m = 0.015;
  c.min_surfel_points = 4;
  const Eigen::Isometry3d truth =
      Eigen::Translation3d(0.03, -0.03, 0.025) *
      Eigen::AngleAxisd(10 * kDeg, Eigen::Vector3d(1, 2, 3).normalized()) *
      Eigen::Isometry3d::Identity();
  ASSERT_NEAR(truth.translation().norm(), 0.05, 0.001);
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (const auto& p : bunny) centre += p / static_cast<double>(bunny.size());
  SurfelMap model(c, centre), scene(c, centre);
  for (const auto& p : bunny) {
    model.insert(p);
    scene.insert(truth.inverse() * p);
  }
  const auto result = mapping::register_surfels(scene, model, Eigen::Isometry3d::Identity());
  const auto e = error_of(result.T_model_scene, truth);
  std::printf("bunny: %d surfels (%d matched), %d iterations, error %.2f mm %.3f deg\n",
              result.surfels, result.matched, result.iterations, 1e3 * e.translation_m,
              e.rotation_deg);
  EXPECT_LT(e.translation_m, 0.002);
  EXPECT_LT(e.rotation_deg, 1.0);
}

// Both halves of one rotation of the UTM-30 over the planetary field, from one pose: each
// half sees the ground through other parts of the fan, and level ground's surfels leave the
// position along it and the heading to a few rocks. The SLAM holds those with the odometry's
// prediction as a prior (1 cm, 0.1 deg); tilt and height stay loose, for the ground to fix.
TEST(SurfelRegistration, APriorOnPositionAndHeadingHoldsTwoHalvesOfAFieldScanTogether) {
  const auto scenario = tools::load_scenario(source_dir() + "/worlds/default.yaml");
  const sim::World world = sim::World::build(scenario.world, scenario.seed);
  sim::laser::EmbreeScene scene(world, scenario.robot);
  scene.update(0, Eigen::Isometry3d(Eigen::Translation3d(0, 0, -100)),
               std::vector<double>(scenario.robot.wheels.size(), 0.0));
  sim::laser::LaserConfig config = sim::laser::rotating_utm30();
  config.noise = config.quantize = config.mixed_pixels = false;
  const Eigen::Isometry3d T(Eigen::Translation3d(-4, 1, world.terrain().height(-4, 1) + 0.8));
  std::vector<SurfelMap> halves;
  for (int k = 0; k < 2; ++k) {
    sim::laser::LaserModel laser(config, world.materials(), sim::Material{}, 1);
    std::vector<robot::LaserReturn> returns;
    const robot::TimeNs period = config.pattern->scan_period();
    laser.scan(k * period, (k + 1) * period, T, T, scene, 1, returns);
    const std::vector<sim::laser::Ray> rays = laser.last_rays();
    SurfelMap map(SurfelMapConfig{}, Eigen::Vector3d::Zero());  // the SLAM's: 0.5 m cells
    for (std::size_t i = 0; i < returns.size(); ++i) {
      if (returns[i].range <= 0.f) continue;
      const Eigen::Vector3d p =
          (rays[i].origin + returns[i].range * rays[i].direction).cast<double>();
      map.insert(T.inverse() * p, rays[i].direction.cast<double>(), 0.0);
    }
    halves.push_back(std::move(map));
  }
  mapping::SurfelRegistrationConfig with_prior;
  with_prior.prior_information = mapping::prediction_information(mapping::SurfelSlamConfig{});
  const auto held =
      mapping::register_surfels(halves[1], halves[0], Eigen::Isometry3d::Identity(), with_prior);
  // What the prior holds, position and heading, within its own sigmas. The halves also
  // disagree in roll, by 0.18 deg noise-free (each sees one side of the robot through the
  // fan's back, steep beams only, and 0.5 m cells of curved ground have their means where
  // they were sampled): a known limit, in the mapping README, held to 0.3 deg here.
  const Eigen::AngleAxisd rotation(held.T_model_scene.linear());
  EXPECT_LT(held.T_model_scene.translation().norm(), 0.01);
  EXPECT_LT(std::abs(rotation.angle() * rotation.axis().z()) / kDeg, 0.05);
  EXPECT_LT(rotation.angle() / kDeg, 0.3);
  // Without the prior the same pair slides (2.9 m and 23 deg when measured): the test's pair
  // is one that needs it.
  const auto slid = mapping::register_surfels(halves[1], halves[0], Eigen::Isometry3d::Identity());
  EXPECT_GT(error_of(slid.T_model_scene, Eigen::Isometry3d::Identity()).translation_m, 0.3);
}

// Half-rotation scans of the UTM-30 in a shipped world, from level sensor poses 0.75 m over
// the ground at (x, 0), the rover out of the rays' way: beams in the world frame.
class WorldScans {
 public:
  explicit WorldScans(const std::string& world_file, bool noise = true)
      : scenario_(tools::load_scenario(source_dir() + world_file)),
        world_(sim::World::build(scenario_.world, scenario_.seed)),
        scene_(world_, scenario_.robot),
        config_(scenario_.simulation.lasers.front()) {
    scene_.update(0, Eigen::Isometry3d(Eigen::Translation3d(0, 0, -100)),
                  std::vector<double>(scenario_.robot.wheels.size(), 0.0));
    config_.noise = noise;
  }
  const sim::laser::LaserConfig& laser() const { return config_; }
  Eigen::Isometry3d sensor_at(double x) const {
    return Eigen::Isometry3d(Eigen::Translation3d(x, 0, world_.terrain().height(x, 0) + 0.75));
  }
  // Half-rotation k from T, its range noise drawn from `seed`.
  std::vector<mapping::ScanBeam> beams(const Eigen::Isometry3d& T, int k,
                                       std::uint64_t seed) const {
    sim::laser::LaserModel laser(config_, world_.materials(), sim::Material{}, seed);
    std::vector<robot::LaserReturn> returns;
    const robot::TimeNs period = config_.pattern->scan_period();
    laser.scan(k * period, (k + 1) * period, T, T, scene_, 1, returns);
    const std::vector<sim::laser::Ray> rays = laser.last_rays();
    std::vector<mapping::ScanBeam> out;
    for (std::size_t i = 0; i < returns.size(); ++i) {
      if (returns[i].range <= 0.f) continue;
      out.push_back({rays[i].origin.cast<double>(),
                     (rays[i].origin + returns[i].range * rays[i].direction).cast<double>(),
                     config_.noise ? config_.sigma_near_m : 0.0});
    }
    return out;
  }
  // The SLAM's local map of four half-rotations taken 0.3 m apart, the last at x.
  SurfelMap local_map(double x) const {
    SurfelMap map(mapping::SurfelSlamConfig{}.local_map, sensor_at(x).translation());
    for (int k = 4; k >= 1; --k) map.insert_scan(beams(sensor_at(x - 0.3 * (k - 1)), k % 2, k));
    return map;
  }

 private:
  tools::Scenario scenario_;
  sim::World world_;
  sim::laser::EmbreeScene scene_;
  sim::laser::LaserConfig config_;
};

// The beams of `beams` (world frame, taken from `T`) in T's sensor frame.
std::vector<mapping::ScanBeam> in_sensor_frame(std::vector<mapping::ScanBeam> beams,
                                               const Eigen::Isometry3d& T) {
  for (auto& b : beams) {
    b.origin = T.inverse() * b.origin;
    b.point = T.inverse() * b.point;
  }
  return beams;
}

// `beams` (world frame, taken from `T`) as a statistics-only surfel map in T's sensor frame.
SurfelMap sensor_frame_map(const std::vector<mapping::ScanBeam>& beams,
                           const Eigen::Isometry3d& T) {
  SurfelMapConfig config = mapping::SurfelSlamConfig{}.local_map;
  config.max_points_per_cell = 0;
  SurfelMap map(config);
  for (const auto& b : in_sensor_frame(beams, T))
    map.insert(b.point, (b.point - b.origin).normalized(), b.sigma_m);
  return map;
}

// The ramp world's ground is a function of x alone (level, a 15 deg ramp, level above):
// nothing fixes a pose along y, and x only through the ramp's two kinks. Scans of the UTM-30
// there, with its range noise, turn most cells on the slope and beyond into strips (one fan
// line each), whose normals the coarser cell does not give either. Matched as bare points
// against the surfels round them they pulled the scan metres along y (2.0 m from one of the
// three places here; 1.9-4.4 m from all three when the maps took the range noise out): a
// slide that the geometry does not allow anywhere but invents.
// With their normals from their 3x3x3 neighbourhood they stay where they are. The scan 0.3 m
// on from the SLAM's local map is registered from its true pose, without a prior, in its
// sensor frame's cells (as the SLAM registered before register_scan).
TEST(SurfelRegistration, NoisyScansOfARampInventNoSlideAlongIt) {
  const WorldScans field("/worlds/ramp.yaml");
  ASSERT_TRUE(field.laser().noise);
  const mapping::SurfelSlamConfig slam;
  for (const double x : {-4.0, -2.0, 0.0}) {
    const SurfelMap model = field.local_map(x);
    const Eigen::Isometry3d truth = field.sensor_at(x + 0.3);
    // The SLAM's maps take no range noise out (SurfelSlamConfig::model_range_noise), nor here.
    auto beams = field.beams(truth, 0, 9);
    for (auto& b : beams) b.sigma_m = 0.0;
    const auto result =
        mapping::register_surfels(sensor_frame_map(beams, truth), model, truth, slam.registration);
    const Eigen::Isometry3d E = truth.inverse() * result.T_model_scene;
    std::printf("from x = %.0f: %d surfels (%d matched), error x %.1f mm y %.1f mm, %.3f deg\n", x,
                result.surfels, result.matched, 1e3 * E.translation().x(),
                1e3 * E.translation().y(), Eigen::AngleAxisd(E.linear()).angle() / kDeg);
    EXPECT_LT(std::abs(E.translation().y()), 0.1) << x;
    EXPECT_LT(std::abs(E.translation().x()), 0.05) << x;
    EXPECT_LT(Eigen::AngleAxisd(E.linear()).angle() / kDeg, 1.0) << x;
  }
}

// The wheels spin at a ramp's foot: over one 3D scan the odometry's prediction, and the
// prior centred on it, run 0.4 m up the slope ahead of the rover (its wheels turning at
// 0.4 m/s while it stands). The slope and the level ground round it fix x, y is free. The
// data alone land 3-6 cm ahead of the truth here (the range noise's bias), and the Gaussian
// prior of 5 cm keeps 14-16 cm of the slip; the SLAM's Cauchy prior (4 sigmas) yields to the
// surfels when they disagree by that much, and keeps y where the prediction had it. A slip
// of 0.1 m it holds as the Gaussian does (40-53 mm either way): small errors are the wheels'.
TEST(SurfelRegistration, ASpinAtTheRampsFootIsTakenBackByTheScan) {
  const WorldScans field("/worlds/ramp.yaml");
  const mapping::SurfelSlamConfig slam;
  for (const double x : {-2.0, -1.2}) {
    const SurfelMap model = field.local_map(x);
    const Eigen::Isometry3d truth = field.sensor_at(x + 0.3);
    auto beams = field.beams(truth, 0, 9);
    for (auto& b : beams) b.sigma_m = 0.0;  // as the SLAM's maps (model_range_noise off)
    const Eigen::Isometry3d spun = Eigen::Translation3d(0.4, 0, 0) * truth;
    mapping::SurfelRegistrationConfig config = slam.registration;
    config.prior_mean = spun;
    config.prior_information = mapping::prediction_information(slam);
    const auto error_x = [&](double cauchy) {
      config.prior_horizontal_cauchy = cauchy;
      const auto r = mapping::register_scan(in_sensor_frame(beams, truth), model, spun, config);
      const Eigen::Isometry3d E = truth.inverse() * r.T_model_scene;
      EXPECT_LT(std::abs(E.translation().y()), 0.02) << x << " " << cauchy;
      return E.translation().x();
    };
    const double gaussian = error_x(0.0), cauchy = error_x(slam.prediction_slip_sigmas);
    std::printf("from x = %.1f, spun 0.4 m ahead: x error %.1f mm (Gaussian prior %.1f mm)\n", x,
                1e3 * cauchy, 1e3 * gaussian);
    EXPECT_LT(std::abs(cauchy), 0.08) << x;
    EXPECT_LT(std::abs(cauchy), 0.5 * std::abs(gaussian)) << x;
  }
}

// register_scan forms the scan's surfels in the map's own cells. Noise-free scans of the
// rubble world (250 rocks of 10-40 cm and cinder blocks under 0.5 m cells): the scan 0.3 m
// on from the SLAM's local map, registered from its true pose without a prior, stays within
// 3 cm and 0.5 deg of it. In its sensor frame's cells the same scans ended 11-114 mm and up
// to 1.5 m off (printed beside), back towards where the map had been scanned from.
TEST(SurfelRegistration, AScanInTheMapsOwnCellsStaysAtItsTruePoseOnRoughGround) {
  const WorldScans field("/worlds/rubble.yaml", false);
  const mapping::SurfelSlamConfig slam;
  for (const double x : {-4.0, 0.0, 3.0}) {
    const SurfelMap model = field.local_map(x);
    const Eigen::Isometry3d truth = field.sensor_at(x + 0.3);
    const auto beams = field.beams(truth, 0, 9);
    const auto result =
        mapping::register_scan(in_sensor_frame(beams, truth), model, truth, slam.registration);
    const auto e = error_of(result.T_model_scene, truth);
    const auto sensor_frame = error_of(
        mapping::register_surfels(sensor_frame_map(beams, truth), model, truth, slam.registration)
            .T_model_scene,
        truth);
    std::printf("x = %.0f: %.1f mm %.3f deg (in the sensor frame's cells %.1f mm %.3f deg)\n", x,
                1e3 * e.translation_m, e.rotation_deg, 1e3 * sensor_frame.translation_m,
                sensor_frame.rotation_deg);
    EXPECT_LT(e.translation_m, 0.03) << x;
    EXPECT_LT(e.rotation_deg, 0.5) << x;
  }
}

// A scan reaches beyond what the map has seen, as every scan of a robot driving on does: the
// map holds level ground behind x = 0, the scan the same ground (sampled alike, so that every
// surfel they share is the same) from x = -6 to 6 m. Nothing but the ground's edge says where
// along x the scan lies, and the map has no edge at x = 0. Registered from the true pose
// without a prior, it must stay there; the scan's surfels beyond the map, paired with those
// at its edge, pulled it a metre back (two cells).
TEST(SurfelRegistration, AScanReachingBeyondTheMapIsNotDrawnBackToItsEdge) {
  const mapping::SurfelSlamConfig slam;
  const auto ground = [&](double x_end) {
    SurfelMap map(slam.local_map);
    for (double x = -5.975; x < x_end; x += 0.05)
      for (double y = -5.975; y < 6.0; y += 0.05) map.insert(Eigen::Vector3d(x, y, 0.1));
    return map;
  };
  const SurfelMap model = ground(0.0), scene = ground(6.0);
  const auto result =
      mapping::register_surfels(scene, model, Eigen::Isometry3d::Identity(), slam.registration);
  const Eigen::Vector3d t = result.T_model_scene.translation();
  std::printf("%d surfels, %d matched: x %.2f mm, y %.2f mm, z %.2f mm\n", result.surfels,
              result.matched, 1e3 * t.x(), 1e3 * t.y(), 1e3 * t.z());
  EXPECT_LT(t.norm(), 0.002);
  EXPECT_LT(Eigen::AngleAxisd(result.T_model_scene.linear()).angle() / kDeg, 0.05);
}

TEST(PclBaseline, IcpSetUpAsPclsOwnTestReproducesItsBunnyMatrix) {
  // PCL's test/registration: bun0 onto bun4, point-to-point ICP, correspondences within
  // 0.05, 50 iterations, transformation epsilon 1e-8, from the identity. Its matrix is a local
  // optimum, not the truth: this checks that the baseline is configured as PCL means it.
  const auto bun0 = read_ascii_pcd(source_dir() + "/tests/data/pcl/bun0.pcd");
  const auto bun4 = read_ascii_pcd(source_dir() + "/tests/data/pcl/bun4.pcd");
  ASSERT_EQ(bun4.size(), 361u);
  const auto r =
      mapping::pcl_register(mapping::PclMethod::icp, bun0, bun4, Eigen::Matrix4d::Identity());
  EXPECT_TRUE(r.converged);
  const double expected[3][4] = {{0.8806, 0.0365, -0.4724, 0.03453},
                                 {-0.02354, 0.9992, 0.03326, -0.001519},
                                 {0.4732, -0.01817, 0.8808, 0.04116}};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 4; ++j)
      EXPECT_NEAR(r.T_target_source(i, j), expected[i][j], i == 0 && j == 1 ? 1e-2 : 1e-3)
          << "entry (" << i << ", " << j << ")";
}

}  // namespace
}  // namespace crossbench::test
