// URDF loading: the shipped rover and a ROS-style six-wheeler, against their hand-computed
// masses and wheel geometry, and the errors promised for broken robots.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "robot/input_error.hpp"
#include "robot/robot_model.hpp"
#include "tests/test_support.hpp"

namespace crossbench::test {
namespace {

namespace fs = std::filesystem;

std::string ros_ws() { return source_dir() + "/tests/data/ros_ws"; }
std::string six_wheel_urdf() {
  return ros_ws() + "/crossbench_test_rover/urdf/six_wheel_rover.urdf";
}

// Masses and lengths are exact in the URDF; 1e-9 only absorbs floating-point sums.
constexpr double kExact = 1e-9;

TEST(RobotModel, ShippedRoverHasItsMassesAndWheels) {
  const robot::RobotModel m = load_rover();
  EXPECT_EQ(m.name, "field_rover");
  EXPECT_NEAR(m.total_mass(), 36.0 + 2.0 + 4 * 2.5, kExact);
  ASSERT_EQ(m.bodies.size(), 5u);  // base (with mast, laser mount, imu) + 4 wheels
  EXPECT_NEAR(m.base().mass, 38.0, kExact);
  ASSERT_EQ(m.wheels.size(), 4u);
  int left = 0;
  for (const auto& w : m.wheels) {
    EXPECT_NEAR(w.radius, 0.17, kExact);
    EXPECT_NEAR(w.width, 0.12, kExact);
    EXPECT_EQ(w.forward_sign, 1.0);
    EXPECT_NEAR(w.effort_limit, 40.0, kExact);
    EXPECT_NEAR(w.velocity_limit, 12.0, kExact);
    left += w.left ? 1 : 0;
  }
  EXPECT_EQ(left, 2);
  EXPECT_NEAR(m.track_width(), 0.74, kExact);
  EXPECT_NEAR(m.wheelbase(), 0.56, kExact);
  // The mast is fixed to the base: it is flattened into the base body, frames kept.
  const auto laser = m.T_base_link("laser_mount");
  ASSERT_TRUE(laser.has_value());
  EXPECT_NEAR(laser->translation().x(), 0.25, kExact);
  EXPECT_NEAR(laser->translation().z(), 0.205 + 0.55, kExact);
  // Combined com: base 36 kg at (-0.0139, 0, 0.13), ballast set against the mast's 2 kg at
  // (0.25, 0, 0.205 + 0.25), so that the rover balances over its wheels.
  EXPECT_NEAR(m.base().com_body.z(), (36.0 * 0.13 + 2.0 * 0.455) / 38.0, kExact);
  EXPECT_NEAR(m.base().com_body.x(), (36.0 * -0.0139 + 2.0 * 0.25) / 38.0, kExact);
  EXPECT_LT(std::abs(m.base().com_body.x()), 1e-3);
  EXPECT_TRUE(m.warnings.empty());
}

TEST(RobotModel, SixWheelerFromARosPackageLoadsWithDefaultsAndWarnings) {
  ::setenv("ROS_PACKAGE_PATH", ("/nonexistent:" + ros_ws()).c_str(), 1);
  robot::RobotModelOptions options;
  options.default_wheel_effort = 7.0;
  options.default_wheel_velocity = 3.0;
  const robot::RobotModel m = robot::load_robot_model(six_wheel_urdf(), options);
  EXPECT_NEAR(m.total_mass(), 36.0, kExact);
  EXPECT_EQ(m.base().name, "base_footprint");
  ASSERT_EQ(m.wheels.size(), 6u);
  for (const auto& w : m.wheels) {
    EXPECT_NEAR(w.radius, 0.12, kExact);
    EXPECT_EQ(w.width, 0.0);                         // spheres
    EXPECT_EQ(w.forward_sign, w.left ? 1.0 : -1.0);  // right-side axes point -y
    const bool middle = w.joint.find("middle") != std::string::npos;
    EXPECT_NEAR(w.effort_limit, middle ? 7.0 : 15.0, kExact) << w.joint;
    EXPECT_NEAR(w.velocity_limit, middle ? 3.0 : 8.0, kExact) << w.joint;
    // base_link sits 0.12 m above the footprint; the wheels are at its origin height.
    EXPECT_NEAR(w.position_base.z(), 0.12, kExact);
  }
  EXPECT_NEAR(m.track_width(), 0.64, kExact);
  EXPECT_NEAR(m.wheelbase(), 0.8, kExact);
  // The STL chassis: a 1.0 x 0.5 x 0.2 box, 12 triangles.
  ASSERT_EQ(m.base().collisions.size(), 1u);
  const robot::Shape& chassis = m.base().collisions[0].shape;
  EXPECT_EQ(chassis.kind, robot::Shape::Kind::kMesh);
  EXPECT_EQ(chassis.mesh.triangles.size(), 12u);
  float max_x = 0.f;
  for (const auto& v : chassis.mesh.vertices) max_x = std::max(max_x, v.x());
  EXPECT_NEAR(max_x, 0.5f, 1e-6f);
  // Missing visual mesh and the frozen revolute head joint are warnings, not errors.
  ASSERT_EQ(m.warnings.size(), 2u);
  bool visual = false, frozen = false;
  for (const auto& w : m.warnings) {
    visual = visual || w.find("chassis_visual.dae") != std::string::npos;
    frozen = frozen || w.find("head_joint") != std::string::npos;
  }
  EXPECT_TRUE(visual);
  EXPECT_TRUE(frozen);
}

class BrokenUrdf : public ::testing::Test {
 protected:
  fs::path write(const std::string& name, const std::string& text) {
    const fs::path dir = fs::path(CROSSBENCH_BINARY_DIR) / "test_tmp" / "urdf";
    fs::create_directories(dir);
    const fs::path file = dir / name;
    std::ofstream(file) << text;
    return file;
  }
  // Throws and returns the message, or fails the test.
  std::string error_of(const fs::path& file) {
    try {
      robot::load_robot_model(file);
    } catch (const robot::InputError& e) {
      return e.what();
    }
    ADD_FAILURE() << "no error for " << file;
    return "";
  }
};

const char* kWheel =
    R"(<link name="w"><inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>
       <collision><geometry><cylinder radius="0.1" length="0.05"/></geometry></collision></link>
       <joint name="wj" type="continuous"><parent link="base"/><child link="w"/><origin xyz="0 0.2 0"/><axis xyz="0 1 0"/></joint>)";

// A one-wheel robot whose base link has the given collision geometry.
std::string robot_with_base(const std::string& geometry) {
  return std::string(R"(<robot name="r"><link name="base">
      <inertial><mass value="5"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>
      <collision><geometry>)") +
         geometry + "</geometry></collision></link>" + kWheel + "</robot>";
}

TEST_F(BrokenUrdf, MissingCollisionMeshNamesTheFileAndTheLink) {
  const auto file =
      write("missing_mesh.urdf", robot_with_base(R"(<mesh filename="meshes/nope.stl"/>)"));
  const std::string message = error_of(file);
  EXPECT_NE(message.find("missing_mesh.urdf"), std::string::npos) << message;
  EXPECT_NE(message.find("link base"), std::string::npos) << message;
  EXPECT_NE(message.find("nope.stl"), std::string::npos) << message;
}

TEST_F(BrokenUrdf, CorruptCollisionMeshIsAnError) {
  const fs::path dir = fs::path(CROSSBENCH_BINARY_DIR) / "test_tmp" / "urdf";
  fs::create_directories(dir);
  std::ofstream(dir / "garbage.stl") << "solid x\n this is not an stl file\n";
  const auto file =
      write("corrupt_mesh.urdf", robot_with_base(R"(<mesh filename="garbage.stl"/>)"));
  const std::string message = error_of(file);
  EXPECT_NE(message.find("link base"), std::string::npos) << message;
  EXPECT_NE(message.find("garbage.stl"), std::string::npos) << message;
}

TEST_F(BrokenUrdf, MalformedXmlIsAnErrorNamingTheFile) {
  const auto file = write("malformed.urdf", "<robot name='r'><link name='base'></robot>");
  const std::string message = error_of(file);
  EXPECT_NE(message.find("malformed.urdf"), std::string::npos) << message;
  EXPECT_NE(message.find("not a valid URDF"), std::string::npos) << message;
}

TEST_F(BrokenUrdf, RobotWithoutWheelsIsAnError) {
  const auto file = write("no_wheels.urdf", R"(<robot name="r"><link name="base">
      <inertial><mass value="5"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>
      <collision><geometry><box size="1 1 1"/></geometry></collision></link></robot>)");
  EXPECT_NE(error_of(file).find("no drive wheels"), std::string::npos);
}

TEST_F(BrokenUrdf, WheelsOnOneSideOnlyAreAnError) {
  // kWheel sits at y = +0.2: a left wheel and nothing on the right.
  const auto file = write("one_side.urdf", robot_with_base(R"(<box size="1 1 1"/>)"));
  EXPECT_NE(error_of(file).find("one side only"), std::string::npos);
}

TEST_F(BrokenUrdf, UnknownPackageIsAnError) {
  ::setenv("ROS_PACKAGE_PATH", ros_ws().c_str(), 1);
  const auto file = write("bad_package.urdf",
                          robot_with_base(R"(<mesh filename="package://no_such_pkg/m.stl"/>)"));
  const std::string message = error_of(file);
  EXPECT_NE(message.find("ROS_PACKAGE_PATH"), std::string::npos) << message;
  EXPECT_NE(message.find("link base"), std::string::npos) << message;
}

TEST_F(BrokenUrdf, MissingFileIsAnError) {
  EXPECT_NE(error_of("/nonexistent/robot.urdf").find("URDF file not found"), std::string::npos);
}

}  // namespace
}  // namespace crossbench::test
