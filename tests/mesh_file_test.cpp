// Mesh files through Assimp: the formats URDF robots use, with their scale.
#include <gtest/gtest.h>

#include "robot/input_error.hpp"
#include "robot/mesh_file.hpp"
#include "tests/test_support.hpp"

namespace crossbench::test {
namespace {

std::string mesh(const std::string& name) { return source_dir() + "/tests/data/meshes/" + name; }

TEST(MeshFile, ReadsObjWithScale) {
  const robot::TriangleMesh m = robot::load_mesh_file(mesh("tetra.obj"), Eigen::Vector3d(2, 3, 4));
  EXPECT_EQ(m.triangles.size(), 4u);
  Eigen::Vector3f hi = Eigen::Vector3f::Zero();
  for (const auto& v : m.vertices) hi = hi.cwiseMax(v);
  EXPECT_EQ(hi, Eigen::Vector3f(2, 3, 4));  // exact: small integers scale exactly in float
}

TEST(MeshFile, ReadsColladaKeepingZUpAsRosDoes) {
  const robot::TriangleMesh m = robot::load_mesh_file(mesh("quad.dae"));
  EXPECT_EQ(m.triangles.size(), 2u);
  for (const auto& v : m.vertices) EXPECT_FLOAT_EQ(v.z(), 0.5f);
}

TEST(MeshFile, ReadsStl) {
  const robot::TriangleMesh m = robot::load_mesh_file(
      source_dir() + "/tests/data/ros_ws/crossbench_test_rover/meshes/chassis.stl");
  EXPECT_EQ(m.triangles.size(), 12u);
}

TEST(MeshFile, MissingAndCorruptFilesAreErrorsNamingTheFile) {
  try {
    robot::load_mesh_file(mesh("none.stl"));
    ADD_FAILURE();
  } catch (const robot::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("none.stl"), std::string::npos);
  }
  EXPECT_THROW(robot::load_mesh_file(source_dir() + "/tests/data/meshes/README.md"),
               robot::InputError);
}

}  // namespace
}  // namespace crossbench::test
