// The world model: objects placed on the terrain as triangles of the one shared set, and
// scripted motion along paths.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "robot/input_error.hpp"
#include "tests/test_support.hpp"

namespace crossbench::test {
namespace {

TEST(World, StaticObjectRestsOnTheTerrainAsTrianglesOfItsOwn) {
  sim::WorldConfig config =
      world_with(sim::PlaneTerrain{10.0 * std::numbers::pi / 180.0, 0.0, 0.0}, 20.0);
  config.materials.push_back(sim::Material{"rock", 0.9, 0.01, 0.2, 1.3});
  sim::ObjectConfig box;
  box.box_size = Eigen::Vector3d(1.0, 2.0, 0.5);
  box.position = Eigen::Vector3d(3.0, 1.0, 0.0);
  box.material = "rock";
  config.objects.push_back(box);
  const sim::World world = sim::World::build(config, 1);
  const auto& mesh = world.static_mesh();
  ASSERT_EQ(mesh.triangles.size(), world.terrain_triangle_count() + 12);
  float lowest = 1e9f;
  for (std::size_t t = world.terrain_triangle_count(); t < mesh.triangles.size(); ++t) {
    EXPECT_EQ(world.triangle_object()[t], 0);
    EXPECT_EQ(world.triangle_material()[t], 1);
    for (int k = 0; k < 3; ++k) lowest = std::min(lowest, mesh.vertices[mesh.triangles[t][k]].z());
  }
  // Without a z the box's bottom sits at the ground height under its centre.
  EXPECT_NEAR(lowest, world.terrain().height(3.0, 1.0), 1e-5);
  EXPECT_EQ(world.triangle_object()[0], -1);
}

TEST(World, MovingObjectFollowsItsPathAtItsSpeed) {
  sim::WorldConfig config = world_with(sim::FlatTerrain{0.5}, 20.0);
  sim::ObjectConfig walker;
  walker.kind = sim::ObjectConfig::Kind::kCylinder;
  walker.radius_m = 0.25;
  walker.length_m = 1.7;
  walker.path = {Eigen::Vector2d(0, -4), Eigen::Vector2d(0, 4), Eigen::Vector2d(4, 4)};
  walker.speed_mps = 2.0;
  config.objects.push_back(walker);
  const sim::World world = sim::World::build(config, 1);
  ASSERT_EQ(world.moving_objects().size(), 1u);
  EXPECT_EQ(world.static_mesh().triangles.size(), world.terrain_triangle_count());
  const sim::MovingObject& m = world.moving_objects()[0];
  const auto at = [&](double t) {
    return m.T_world_object(robot::from_seconds(t), world.terrain());
  };
  EXPECT_TRUE(
      at(1.0).translation().isApprox(Eigen::Vector3d(0, -2, 0.5 + 0.85), 1e-6));  // float heights
  EXPECT_NEAR(test::yaw_of(at(1.0)), std::numbers::pi / 2.0, 1e-9);  // heading along its leg
  EXPECT_TRUE(at(5.0).translation().isApprox(Eigen::Vector3d(2, 4, 1.35), 1e-6));
  // The loop closes back to the start: 8 + 4 + sqrt(80) = 20.94 m, 10.47 s per lap.
  const double lap = (8.0 + 4.0 + std::sqrt(80.0)) / 2.0;
  EXPECT_TRUE(at(lap + 1.0).translation().isApprox(at(1.0).translation(), 1e-6));
}

TEST(World, UnknownMaterialIsAnInputError) {
  sim::WorldConfig config = world_with(sim::FlatTerrain{}, 10.0);
  config.terrain.material = "lava";
  EXPECT_THROW(sim::World::build(config, 1), robot::InputError);
}

}  // namespace
}  // namespace crossbench::test
