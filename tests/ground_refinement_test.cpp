// The fine ground grid and a scan's pose refined on it, on surfaces with known answers.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "mapping/ground_grid.hpp"
#include "mapping/ground_patch.hpp"
#include "mapping/ground_refinement.hpp"
#include "mapping/surfel_registration.hpp"

namespace crossbench::test {
namespace {

using mapping::GroundGrid;
using mapping::GroundPatch;
using mapping::GroundPlane;
using mapping::ScanBeam;
using Matrix6 = Eigen::Matrix<double, 6, 6>;
constexpr double kDeg = std::numbers::pi / 180.0;

// Rough ground: slopes every way at 1-2 m, a few centimetres high.
double bumpy(double x, double y) {
  return 0.06 * std::sin(2 * std::numbers::pi * x / 1.3) +
         0.05 * std::sin(2 * std::numbers::pi * (0.6 * x + 0.8 * y) / 1.7) +
         0.04 * std::cos(2 * std::numbers::pi * y / 2.1);
}

// Points of z = surface(x, y) scattered over a square of half-side `half` round (cx, cy).
template <typename Surface>
std::vector<Eigen::Vector3d> sample(Surface surface, double cx, double cy, double half, int n,
                                    unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-half, half);
  std::vector<Eigen::Vector3d> out;
  for (int i = 0; i < n; ++i) {
    const double x = cx + u(rng), y = cy + u(rng);
    out.emplace_back(x, y, surface(x, y));
  }
  return out;
}

// The points as a noise-free scan from above the origin, for a grid.
std::vector<ScanBeam> beams_of(const std::vector<Eigen::Vector3d>& points) {
  std::vector<ScanBeam> beams;
  for (const Eigen::Vector3d& p : points) beams.push_back({Eigen::Vector3d(0, 0, 1), p, 0.0});
  return beams;
}

// The points as a scan from `T_local_sensor`: beams in the sensor's frame.
std::vector<ScanBeam> as_scan(const std::vector<Eigen::Vector3d>& points,
                              const Eigen::Isometry3d& T_local_sensor) {
  const Eigen::Isometry3d T_sensor_local = T_local_sensor.inverse();
  std::vector<ScanBeam> beams;
  for (const Eigen::Vector3d& p : points)
    beams.push_back({Eigen::Vector3d::Zero(), T_sensor_local * p, 0.0});
  return beams;
}

// A weak prior about the sensor at `s`, carried to the local frame's origin.
Matrix6 weak_prior(const Eigen::Vector3d& s) {
  Eigen::Matrix<double, 6, 1> sigma;
  sigma << 1, 1, 1, 0.1, 0.1, 0.1;
  return mapping::information_about(sigma.cwiseProduct(sigma).cwiseInverse().asDiagonal(), -s);
}

Eigen::Isometry3d sensor_at(double x, double y, double z, double yaw) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translate(Eigen::Vector3d(x, y, z));
  T.rotate(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
  return T;
}

TEST(GroundGrid, ACellsPlaneIsItsPointsHeightAndItsNeighbourhoodsSlope) {
  GroundGrid grid;
  const auto plane = [](double x, double y) { return 0.3 + 0.2 * x - 0.1 * y; };
  grid.insert(beams_of(sample(plane, 1.0, -2.0, 2.0, 20000, 1)), 0.0);
  for (const auto& [x, y] : {std::pair{1.03, -2.11}, std::pair{-0.5, -3.3}, std::pair{2.4, -0.6}}) {
    GroundPlane p;
    ASSERT_TRUE(grid.plane_at(x, y, p)) << x << ", " << y;
    EXPECT_NEAR(p.slope.x(), 0.2, 1e-9);
    EXPECT_NEAR(p.slope.y(), -0.1, 1e-9);
    EXPECT_NEAR(p.height + p.slope.dot(Eigen::Vector2d(x, y) - p.centre), plane(x, y), 1e-9);
    EXPECT_NEAR(p.residual_variance, 0.0, 1e-12);
  }
  GroundPlane p;
  EXPECT_FALSE(grid.plane_at(5.0, 5.0, p)) << "a cell with no points has no plane";
  // Recentred far off, the window forgets what it held there.
  grid.recentre(Eigen::Vector2d(100.0, 0.0));
  grid.recentre(Eigen::Vector2d(0.0, 0.0));
  EXPECT_FALSE(grid.plane_at(1.03, -2.11, p));
}

TEST(GroundGrid, ACellForgetsPastItsPointLimit) {
  mapping::GroundGridConfig config;
  config.max_points = 50;
  GroundGrid grid(config);
  const auto at = [](double h) { return [h](double, double) { return h; }; };
  grid.insert(beams_of(sample(at(0.0), 0.0, 0.0, 1.0, 20000, 2)), 0.0);
  grid.insert(beams_of(sample(at(1.0), 0.0, 0.0, 1.0, 20000, 3)), 0.0);
  GroundPlane p;
  ASSERT_TRUE(grid.plane_at(0.05, 0.05, p));
  // 20,000 points over 100 cells, 200 a cell: the old ones weigh (49/50)^200 = 2 % at the end.
  EXPECT_NEAR(p.height, 1.0, 0.05);
}

TEST(GroundGrid, RangeNoiseAlongGrazingBeamsDoesNotTiltTheFloor) {
  // A floor 4 m off a sensor 0.8 m up: each return moved along its beam by the range noise,
  // out and down together.
  const Eigen::Vector3d sensor(0.0, 0.0, 0.8);
  std::mt19937 rng(10);
  std::uniform_real_distribution<double> u(-0.3, 0.3);
  std::normal_distribution<double> noise(0.0, 0.03);
  std::vector<ScanBeam> beams;
  for (int i = 0; i < 50000; ++i) {
    const Eigen::Vector3d truth(4.0 + u(rng), u(rng), 0.0);
    const Eigen::Vector3d along = (truth - sensor).normalized();
    beams.push_back({sensor, truth + noise(rng) * along, 0.03});
  }
  GroundGrid corrected, uncorrected;
  corrected.insert(beams, 0.03);
  uncorrected.insert(beams, 0.0);
  GroundPlane p, q;
  ASSERT_TRUE(corrected.plane_at(4.05, 0.05, p));
  ASSERT_TRUE(uncorrected.plane_at(4.05, 0.05, q));
  EXPECT_NEAR(p.slope.x(), 0.0, 0.0015);
  EXPECT_LT(q.slope.x(), -0.004) << "taken as it is, the floor slopes down away from the sensor";
}

TEST(GroundRefinement, RecoversAKnownOffsetOnRoughGround) {
  GroundGrid grid;
  grid.insert(beams_of(sample(bumpy, 0.0, 0.0, 8.0, 200000, 4)), 0.0);
  const Eigen::Isometry3d truth = sensor_at(0.5, -0.3, 0.8, 20 * kDeg);
  const auto scan = as_scan(sample(bumpy, 0.5, -0.3, 6.0, 20000, 5), truth);
  Eigen::Isometry3d offset = sensor_at(0.05, -0.03, 0.02, 0.5 * kDeg);
  const Eigen::Isometry3d start = offset * truth;
  mapping::GroundRefinementConfig config;
  config.range_sigma_m = 0.0;
  const auto r =
      mapping::refine_on_ground(scan, grid, start, weak_prior(start.translation()), config);
  const Eigen::Isometry3d error = truth.inverse() * r.T_local_sensor;
  EXPECT_LT(error.translation().norm(), 0.003) << error.translation().transpose();
  EXPECT_LT(Eigen::AngleAxisd(error.linear()).angle(), 0.05 * kDeg);
  EXPECT_GT(r.points, 5000);
}

TEST(GroundRefinement, OnAFlatFloorFixesTheHeightAndLeavesTheRestToThePrior) {
  GroundGrid grid;
  const auto floor = [](double, double) { return 0.0; };
  grid.insert(beams_of(sample(floor, 0.0, 0.0, 8.0, 200000, 6)), 0.0);
  const Eigen::Isometry3d truth = sensor_at(0.0, 0.0, 0.8, 0.0);
  const auto scan = as_scan(sample(floor, 0.0, 0.0, 6.0, 20000, 7), truth);
  const Eigen::Isometry3d start = sensor_at(0.07, 0.04, 0.83, 0.3 * kDeg);
  const auto r = mapping::refine_on_ground(scan, grid, start, weak_prior(start.translation()));
  EXPECT_NEAR(r.T_local_sensor.translation().z(), 0.8, 0.001);
  EXPECT_NEAR(r.T_local_sensor.translation().x(), 0.07, 1e-4) << "a floor says nothing of x";
  EXPECT_NEAR(r.T_local_sensor.translation().y(), 0.04, 1e-4);
  const Eigen::Matrix3d R = r.T_local_sensor.linear();
  EXPECT_NEAR(std::atan2(R(1, 0), R(0, 0)), 0.3 * kDeg, 1e-6) << "nor of the heading";
}

TEST(GroundRefinement, ASteepFaceIsNotGround) {
  GroundGrid grid;
  // A 56 deg face (a boulder's or a wall's, rising 1.5 m a metre): its slope would pull the
  // scan across it by whatever its planes are off, and no wheel drives on it.
  const auto face = [](double x, double) { return 1.5 * x; };
  grid.insert(beams_of(sample(face, 2.0, 0.0, 0.5, 20000, 8)), 0.0);
  const Eigen::Isometry3d truth = sensor_at(0.0, 0.0, 0.8, 0.0);
  const auto scan = as_scan(sample(face, 2.0, 0.0, 0.5, 5000, 9), truth);
  const Eigen::Isometry3d start = sensor_at(0.05, 0.0, 0.8, 0.0);
  const auto r = mapping::refine_on_ground(scan, grid, start, weak_prior(start.translation()));
  EXPECT_EQ(r.points, 0);
  EXPECT_TRUE(r.T_local_sensor.isApprox(start));
  // The same face at a drivable slope is ground: it fixes the distance along its normal.
  const auto slope = [](double x, double) { return 0.4 * x; };
  GroundGrid drivable;
  drivable.insert(beams_of(sample(slope, 2.0, 0.0, 0.5, 20000, 8)), 0.0);
  const auto on_slope =
      mapping::refine_on_ground(as_scan(sample(slope, 2.0, 0.0, 0.5, 5000, 9), truth), drivable,
                                start, weak_prior(start.translation()));
  EXPECT_GT(on_slope.points, 4000);
  const Eigen::Vector3d normal = Eigen::Vector3d(-0.4, 0.0, 1.0).normalized();
  EXPECT_NEAR(normal.dot(start.translation() - truth.translation()), -0.0186, 1e-4);
  EXPECT_NEAR(normal.dot(on_slope.T_local_sensor.translation() - truth.translation()), 0.0, 0.001);
}

TEST(GroundPatch, KeepsTheGridsPlanesWithinItsRadius) {
  GroundGrid grid;
  grid.insert(beams_of(sample(bumpy, 0.0, 0.0, 8.0, 200000, 11)), 0.0);
  const GroundPatch patch(grid, Eigen::Vector2d(1.0, -1.0), 4.0);
  std::size_t inside = 0;
  for (double y = -5.9; y < 6.0; y += 0.2) {
    for (double x = -5.9; x < 6.0; x += 0.2) {
      GroundPlane from_grid, kept;
      const bool within = (Eigen::Vector2d(x, y) - Eigen::Vector2d(1.0, -1.0)).norm() <= 4.0;
      const bool in_grid = grid.plane_at(x, y, from_grid);
      ASSERT_EQ(patch.plane_at(x, y, kept), within && in_grid) << x << ", " << y;
      if (!(within && in_grid)) continue;
      ++inside;
      EXPECT_NEAR(kept.height, from_grid.height, 1e-6);
      EXPECT_NEAR((kept.slope - from_grid.slope).norm(), 0.0, 1e-6);
      EXPECT_TRUE(kept.centre.isApprox(from_grid.centre));
    }
  }
  // A 4 m radius at 0.2 m holds pi 20^2 cells, about 1257.
  EXPECT_NEAR(static_cast<double>(inside), 1257.0, 40.0);
  EXPECT_EQ(patch.size(), inside);
  EXPECT_EQ(patch.planes().size(), inside);
}

TEST(GroundPatch, AnUpdateTakesNewPlanesAndKeepsThoseTheGridLost) {
  GroundGrid grid;
  const auto level = [](double h) { return [h](double, double) { return h; }; };
  // The west half first; the patch is taken.
  grid.insert(beams_of(sample(level(0.0), -2.0, 0.0, 2.0, 40000, 12)), 0.0);
  GroundPatch patch(grid, Eigen::Vector2d::Zero(), 3.5);
  GroundPlane p;
  ASSERT_TRUE(patch.plane_at(-1.0, 0.5, p));
  EXPECT_FALSE(patch.plane_at(1.0, 0.5, p));
  const std::size_t before = patch.size();
  // The window moves away (the west half leaves it), then comes back over a new east half.
  grid.recentre(Eigen::Vector2d(100.0, 0.0));
  grid.recentre(Eigen::Vector2d(0.0, 0.0));
  grid.insert(beams_of(sample(level(0.5), 2.0, 0.0, 2.0, 40000, 13)), 0.0);
  patch.update(grid);
  ASSERT_TRUE(patch.plane_at(-1.0, 0.5, p)) << "kept where the grid has nothing now";
  EXPECT_NEAR(p.height, 0.0, 1e-6);
  ASSERT_TRUE(patch.plane_at(1.0, 0.5, p)) << "taken where the grid has a plane";
  EXPECT_NEAR(p.height, 0.5, 1e-6);
  EXPECT_GT(patch.size(), before + before / 2);
}

// The ground of one frame seen again from another: the same surface, its points in a frame
// `T_model_scene` away, as a later key view's local frame is from an older one's.
struct TwoViews {
  GroundPatch model, scene;
};
template <typename Surface>
TwoViews two_views(Surface surface, const Eigen::Isometry3d& T_model_scene) {
  const auto points = sample(surface, 0.0, 0.0, 9.0, 400000, 14);
  std::vector<Eigen::Vector3d> in_scene;
  for (const Eigen::Vector3d& p : sample(surface, 0.0, 0.0, 9.0, 400000, 15))
    in_scene.push_back(T_model_scene.inverse() * p);
  GroundGrid model, scene;
  model.insert(beams_of(points), 0.0);
  scene.insert(beams_of(in_scene), 0.0);
  const Eigen::Vector2d scene_centre =
      (T_model_scene.inverse() * Eigen::Vector3d(1, 0, 0)).head<2>();
  return {GroundPatch(model, Eigen::Vector2d(-1.0, 0.0), 7.0),
          GroundPatch(scene, scene_centre, 7.0)};
}

TEST(GroundAlignment, RecoversAKnownOffsetBetweenTwoViewsOfRoughGround) {
  const Eigen::Isometry3d truth = sensor_at(0.3, -0.2, 0.03, 2.0 * kDeg);
  const TwoViews views = two_views(bumpy, truth);
  // From 5 cm, 3 cm and half a degree off, as a loop's surfel registration leaves it.
  const Eigen::Isometry3d start = sensor_at(0.05, 0.03, 0.0, 0.5 * kDeg) * truth;
  const auto r =
      mapping::align_ground(views.scene, views.model, start, weak_prior(Eigen::Vector3d::Zero()));
  const Eigen::Isometry3d error = truth.inverse() * r.T_local_sensor;
  EXPECT_LT(error.translation().norm(), 0.005) << error.translation().transpose();
  EXPECT_LT(Eigen::AngleAxisd(error.linear()).angle(), 0.05 * kDeg);
  EXPECT_GT(r.points, 3000);
  // Its information fixes the heading and the position, to well under the offset.
  const Matrix6 covariance = r.information.inverse();
  EXPECT_LT(std::sqrt(covariance(5, 5)), 0.1 * kDeg);
  EXPECT_LT(std::sqrt(covariance(0, 0)), 0.01);
}

TEST(GroundAlignment, OnAFlatFloorLeavesThePositionAndHeadingToThePrior) {
  const auto floor = [](double, double) { return 0.0; };
  const Eigen::Isometry3d truth = sensor_at(0.3, -0.2, 0.03, 2.0 * kDeg);
  const TwoViews views = two_views(floor, truth);
  const Eigen::Isometry3d start = sensor_at(0.05, 0.03, 0.0, 0.5 * kDeg) * truth;
  const auto r =
      mapping::align_ground(views.scene, views.model, start, weak_prior(Eigen::Vector3d::Zero()));
  EXPECT_NEAR(r.T_local_sensor.translation().z(), 0.0 + truth.translation().z(), 0.002);
  EXPECT_NEAR(r.T_local_sensor.translation().x(), start.translation().x(), 1e-3);
  EXPECT_NEAR(r.T_local_sensor.translation().y(), start.translation().y(), 1e-3);
  const Eigen::Matrix3d R = r.T_local_sensor.linear();
  EXPECT_NEAR(std::atan2(R(1, 0), R(0, 0)), 2.5 * kDeg, 1e-5);
}

}  // namespace
}  // namespace crossbench::test
