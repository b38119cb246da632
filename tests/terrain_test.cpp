// Terrain generators against their analytic heights, and the triangles physics will share.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numbers>

#include "sim/png_image.hpp"
#include "sim/terrain_builder.hpp"
#include "tests/test_support.hpp"

namespace crossbench::test {
namespace {

constexpr double kPi = std::numbers::pi;
// Heights are stored as float: 1e-6 relative, i.e. under 1e-5 m for heights of a few metres.
constexpr double kFloat = 1e-5;

sim::TerrainConfig grid(double size, double resolution) {
  sim::TerrainConfig t;
  t.size_x_m = size;
  t.size_y_m = size;
  t.resolution_m = resolution;
  return t;
}

TEST(Terrain, GridIsCentredOnTheOrigin) {
  const sim::Heightfield hf = sim::build_heightfield(grid(10.0, 0.5), 1);
  EXPECT_EQ(hf.nx(), 21);
  EXPECT_EQ(hf.ny(), 21);
  EXPECT_NEAR(hf.origin().x(), -5.0, 1e-12);
  EXPECT_NEAR(hf.max_corner().y(), 5.0, 1e-12);
}

TEST(Terrain, PlaneHasTheAnalyticHeightEverywhere) {
  sim::TerrainConfig t = grid(20.0, 0.25);
  const double slope = 20.0 * kPi / 180.0, uphill = 30.0 * kPi / 180.0;
  t.generators.push_back(sim::PlaneTerrain{slope, uphill, 0.5});
  const sim::Heightfield hf = sim::build_heightfield(t, 1);
  // A plane is linear, so the triangles reproduce it exactly between the nodes too.
  for (double x = -9.9; x < 9.9; x += 0.37) {
    for (double y = -9.9; y < 9.9; y += 0.41) {
      const double expected = 0.5 + std::tan(slope) * (x * std::cos(uphill) + y * std::sin(uphill));
      ASSERT_NEAR(hf.height(x, y), expected, kFloat) << x << " " << y;
    }
  }
  const Eigen::Vector3d n = hf.normal(1.0, 2.0);
  EXPECT_NEAR(std::acos(n.z()), slope, 1e-5);
}

TEST(Terrain, RampRisesLinearlyAndHolds) {
  sim::TerrainConfig t = grid(20.0, 0.1);
  t.generators.push_back(sim::RampTerrain{0.0, 2.0, 6.0, 0.8, {}});
  const sim::Heightfield hf = sim::build_heightfield(t, 1);
  EXPECT_NEAR(hf.height(-3.0, 1.0), 0.0, kFloat);
  EXPECT_NEAR(hf.height(2.0, 0.0), 0.0, kFloat);
  EXPECT_NEAR(hf.height(4.0, -2.0), 0.4, kFloat);
  EXPECT_NEAR(hf.height(5.55, 3.3), 0.8 * 3.55 / 4.0, kFloat);  // between nodes: still linear
  EXPECT_NEAR(hf.height(9.0, 0.0), 0.8, kFloat);
}

TEST(Terrain, StepIsOneCellWide) {
  sim::TerrainConfig t = grid(10.0, 0.1);
  t.generators.push_back(sim::StepTerrain{kPi / 2.0, 1.0, 0.3, {}});  // along +y
  const sim::Heightfield hf = sim::build_heightfield(t, 1);
  EXPECT_NEAR(hf.height(0.0, 0.9), 0.0, kFloat);
  EXPECT_NEAR(hf.height(0.0, 1.0), 0.3, kFloat);
  EXPECT_NEAR(hf.height(0.0, 0.95), 0.15, kFloat);  // the triangles bridge one cell
}

TEST(Terrain, ARegionLimitsAGenerator) {
  // A plateau at x <= 0 with a ramp down from its edge only at y in [3, 6].
  sim::TerrainConfig t = grid(20.0, 0.1);
  t.generators.push_back(sim::StepTerrain{kPi, 0.0, 0.2, {}});
  sim::RampTerrain ramp{kPi, -2.0, 0.0, 0.2, {}};
  ramp.region.min[0] = 0.01, ramp.region.max[0] = 2.0;
  ramp.region.min[1] = 3.0, ramp.region.max[1] = 6.0;
  t.generators.push_back(ramp);
  const sim::Heightfield hf = sim::build_heightfield(t, 1);
  EXPECT_NEAR(hf.height(-1.0, 0.0), 0.2, kFloat);  // the plateau
  EXPECT_NEAR(hf.height(1.0, 0.0), 0.0, kFloat);   // below its edge, outside the region
  EXPECT_NEAR(hf.height(1.0, 4.5), 0.1, kFloat);   // half way down the ramp
  EXPECT_NEAR(hf.height(-1.0, 4.5), 0.2, kFloat);  // the ramp adds nothing on the plateau
  EXPECT_NEAR(hf.height(3.0, 4.5), 0.0, kFloat);   // nor beyond its foot
}

TEST(Terrain, GeneratorsAdd) {
  sim::TerrainConfig t = grid(10.0, 0.1);
  t.generators.push_back(sim::FlatTerrain{0.25});
  t.generators.push_back(sim::RampTerrain{0.0, 0.0, 4.0, 1.0, {}});
  const sim::Heightfield hf = sim::build_heightfield(t, 1);
  EXPECT_NEAR(hf.height(2.0, 0.0), 0.75, kFloat);
}

TEST(Terrain, FractalHasItsRmsHeightAndDependsOnlyOnTheSeed) {
  sim::TerrainConfig t = grid(40.0, 0.1);
  t.generators.push_back(sim::FractalTerrain{0.08, 0.8, 0.4, 8.0});
  const sim::Heightfield a = sim::build_heightfield(t, 7);
  const sim::Heightfield b = sim::build_heightfield(t, 7);
  const sim::Heightfield c = sim::build_heightfield(t, 8);
  double sum = 0.0, sum2 = 0.0, diff = 0.0;
  const std::size_t n = a.data().size();
  for (std::size_t i = 0; i < n; ++i) {
    sum += a.data()[i];
    sum2 += a.data()[i] * a.data()[i];
    ASSERT_EQ(a.data()[i], b.data()[i]);
    diff += std::abs(a.data()[i] - c.data()[i]);
  }
  const double mean = sum / n;
  EXPECT_NEAR(mean, 0.0, 1e-4);  // the generator removes the mean exactly (float sums)
  EXPECT_NEAR(std::sqrt(sum2 / n - mean * mean), 0.08, 1e-4);
  EXPECT_GT(diff / n, 0.02);  // another seed, another terrain
}

TEST(Terrain, RandomFeaturesKeepOutOfClearZones) {
  sim::TerrainConfig t = grid(20.0, 0.1);
  t.clear_zones.push_back({Eigen::Vector2d(3.0, -2.0), 2.0});
  t.generators.push_back(sim::RockTerrain{300, 0.1, 0.3, 0.6});
  t.generators.push_back(sim::CraterTerrain{10, 1.0, 2.0, 0.2, 0.05});
  const sim::Heightfield hf = sim::build_heightfield(t, 3);
  double max_inside = 0.0, max_anywhere = 0.0;
  for (int iy = 0; iy < hf.ny(); ++iy) {
    for (int ix = 0; ix < hf.nx(); ++ix) {
      const double h = std::abs(hf.at(ix, iy));
      max_anywhere = std::max(max_anywhere, h);
      if ((hf.node(ix, iy) - Eigen::Vector2d(3.0, -2.0)).norm() < 2.0)
        max_inside = std::max(max_inside, h);
    }
  }
  EXPECT_GT(max_anywhere, 0.05);
  EXPECT_LT(max_inside, 1e-6);
}

TEST(Terrain, HeightmapPngGivesScaledHeightsNorthUp) {
  const auto dir = std::filesystem::path(CROSSBENCH_BINARY_DIR) / "test_tmp";
  std::filesystem::create_directories(dir);
  // 3 x 3 pixels, 16-bit; the top row (north, +y) is bright.
  sim::GrayImage image{3, 3, 16, {65535, 65535, 65535, 0, 32768, 0, 0, 0, 0}};
  sim::write_gray_png(dir / "hm.png", image);
  sim::TerrainConfig t = grid(2.0, 0.5);
  t.generators.push_back(sim::HeightmapTerrain{dir / "hm.png", 1.0, 2.0, -0.5});
  const sim::Heightfield hf = sim::build_heightfield(t, 1);
  EXPECT_NEAR(hf.height(0.0, 1.0), -0.5 + 2.0, kFloat);  // top row
  EXPECT_NEAR(hf.height(0.0, 0.0), -0.5 + 2.0 * 32768 / 65535.0, kFloat);
  EXPECT_NEAR(hf.height(1.0, -1.0), -0.5, kFloat);
  EXPECT_NEAR(hf.height(0.0, 0.5), -0.5 + 0.5 * (2.0 + 2.0 * 32768 / 65535.0), kFloat);  // bilinear
}

TEST(Terrain, MeshHasTwoTrianglesPerCellOnTheSurface) {
  sim::TerrainConfig t = grid(4.0, 0.5);
  t.generators.push_back(sim::FractalTerrain{0.1, 0.8, 0.5, 4.0});
  const sim::Heightfield hf = sim::build_heightfield(t, 2);
  const robot::TriangleMesh mesh = hf.to_mesh();
  EXPECT_EQ(mesh.triangles.size(), 2u * 8 * 8);
  // Each triangle's centroid lies on the surface that height() describes, facing up.
  for (const auto& tri : mesh.triangles) {
    const Eigen::Vector3f a = mesh.vertices[tri[0]], b = mesh.vertices[tri[1]],
                          c = mesh.vertices[tri[2]];
    const Eigen::Vector3f g = (a + b + c) / 3.f;
    ASSERT_NEAR(g.z(), hf.height(g.x(), g.y()), kFloat);
    ASSERT_GT((b - a).cross(c - a).z(), 0.f);
  }
}

}  // namespace
}  // namespace crossbench::test
