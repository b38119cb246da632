#pragma once
// The robot as the autonomy code and the simulator know it, read from URDF.
//
// Links joined by fixed joints are flattened into one rigid Body. Continuous joints whose
// child carries a cylinder or sphere collision are drive wheels. Any other movable joint is
// frozen at its zero position (with a warning): the vehicle is a base plus wheels.
// xacro is not supported: expand it first (`xacro robot.urdf.xacro > robot.urdf`).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "robot/triangle_mesh.hpp"

namespace crossbench::robot {

struct Shape {
  enum class Kind { kBox, kCylinder, kSphere, kMesh };
  Kind kind = Kind::kBox;
  Eigen::Vector3d box_size = Eigen::Vector3d::Zero();  // full extents [m]
  double radius = 0.0;                                 // cylinder and sphere [m]
  double length = 0.0;                                 // cylinder, along its local z [m]
  std::filesystem::path mesh_file;                     // resolved path, for meshes
  TriangleMesh mesh;                                   // scaled triangles, for meshes
};

struct Collision {
  std::string link;  // URDF link it came from
  Eigen::Isometry3d T_body_shape = Eigen::Isometry3d::Identity();
  Shape shape;
};

enum class JointType { kNone, kContinuous, kRevolute, kPrismatic, kFixed, kOther };

// A rigid group of links. bodies[0] is the base; the others hang on the base by one joint.
struct Body {
  std::string name;  // the group's root link
  double mass = 0.0;
  Eigen::Vector3d com_body = Eigen::Vector3d::Zero();
  Eigen::Matrix3d inertia_body = Eigen::Matrix3d::Zero();  // about the com, body axes
  std::vector<Collision> collisions;

  int parent = -1;  // index into RobotModel::bodies; -1 for the base
  std::string joint;
  JointType joint_type = JointType::kNone;
  Eigen::Isometry3d T_parent_body = Eigen::Isometry3d::Identity();  // at joint position 0
  Eigen::Vector3d axis_body = Eigen::Vector3d::UnitX();             // unit joint axis
  double effort_limit = 0.0;                                        // [N m]
  double velocity_limit = 0.0;                                      // [rad/s]
};

struct Wheel {
  int body = -1;
  std::string joint;
  bool left = false;                                        // y > 0 in the base frame
  double radius = 0.0;                                      // [m]
  double width = 0.0;                                       // cylinder length; 0 for spheres
  Eigen::Vector3d position_base = Eigen::Vector3d::Zero();  // joint origin in the base frame
  Eigen::Vector3d axis_base = Eigen::Vector3d::UnitY();
  // +1 when a positive joint rate drives the base forward (+x), -1 when backward.
  double forward_sign = 1.0;
  double effort_limit = 0.0;    // [N m]
  double velocity_limit = 0.0;  // [rad/s]
};

// Where each URDF link sits on its rigid body.
struct Frame {
  int body = 0;
  Eigen::Isometry3d T_body_link = Eigen::Isometry3d::Identity();
};

struct RobotModel {
  std::string name;
  std::filesystem::path urdf_file;
  std::vector<Body> bodies;
  std::vector<Wheel> wheels;
  std::map<std::string, Frame> frames;
  std::vector<std::string> warnings;

  const Body& base() const { return bodies.front(); }
  double total_mass() const;
  // Pose of a link in the base frame with every joint at zero; nullopt for unknown names.
  std::optional<Eigen::Isometry3d> T_base_link(const std::string& link) const;
  // Mean lateral distance between left and right wheels [m].
  double track_width() const;
  // Longitudinal distance between the frontmost and rearmost wheel axles [m].
  double wheelbase() const;
};

struct RobotModelOptions {
  // Used where a wheel joint has no <limit> (or a zero one).
  double default_wheel_effort = 20.0;    // [N m]
  double default_wheel_velocity = 10.0;  // [rad/s]
};

// Reads a URDF file. Mesh file names may be relative to the URDF, absolute, file:// or
// package://NAME/... (NAME looked up in ROS_PACKAGE_PATH as ROS tools do).
// Throws InputError for unreadable URDF, missing or broken collision meshes (naming the file
// and the link) and robots without drive wheels; a missing visual mesh is a warning.
RobotModel load_robot_model(const std::filesystem::path& urdf_file,
                            const RobotModelOptions& options = {});

}  // namespace crossbench::robot
