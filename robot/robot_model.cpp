#include "robot/robot_model.hpp"

#include <console_bridge/console.h>

#include <urdf_parser/urdf_parser.h>
#include <algorithm>
#include <cmath>

#include "robot/input_error.hpp"
#include "robot/mesh_file.hpp"
#include "robot/resource_path.hpp"

namespace crossbench::robot {
namespace {

namespace fs = std::filesystem;

// urdfdom reports through console_bridge; keep its words for our error message.
class CapturingOutput : public console_bridge::OutputHandler {
 public:
  CapturingOutput() { console_bridge::useOutputHandler(this); }
  ~CapturingOutput() override { console_bridge::restorePreviousOutputHandler(); }
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR) {
      if (!errors.empty()) errors += "; ";
      errors += text;
    }
  }
  std::string errors;
};

Eigen::Isometry3d to_isometry(const urdf::Pose& pose) {
  double qx, qy, qz, qw;
  pose.rotation.getQuaternion(qx, qy, qz, qw);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::Quaterniond(qw, qx, qy, qz).normalized().toRotationMatrix();
  T.translation() = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  return T;
}

Eigen::Vector3d to_vector(const urdf::Vector3& v) { return {v.x, v.y, v.z}; }

JointType joint_type(int urdf_type) {
  switch (urdf_type) {
    case urdf::Joint::CONTINUOUS:
      return JointType::kContinuous;
    case urdf::Joint::REVOLUTE:
      return JointType::kRevolute;
    case urdf::Joint::PRISMATIC:
      return JointType::kPrismatic;
    case urdf::Joint::FIXED:
      return JointType::kFixed;
    default:
      return JointType::kOther;
  }
}

class Builder {
 public:
  Builder(const fs::path& file, const RobotModelOptions& options)
      : file_(file), options_(options) {}

  RobotModel build(const urdf::ModelInterface& urdf) {
    model_.name = urdf.getName();
    model_.urdf_file = file_;
    model_.bodies.emplace_back();
    model_.bodies[0].name = urdf.getRoot()->name;
    add_link(*urdf.getRoot(), 0, Eigen::Isometry3d::Identity());
    for (auto& body : model_.bodies) finish_inertia(body);
    for (std::size_t i = 0; i < model_.bodies.size(); ++i) {
      if (model_.bodies[i].mass <= 0.0) {
        throw problem(model_.bodies[i].name,
                      "rigid body has no mass: give it (or a link fixed to it) an <inertial>");
      }
    }
    const auto left = std::count_if(model_.wheels.begin(), model_.wheels.end(),
                                    [](const Wheel& w) { return w.left; });
    if (!model_.wheels.empty() && (left == 0 || left == static_cast<long>(model_.wheels.size()))) {
      throw problem(
          "",
          "drive wheels on one side only: a skid-steer base needs wheels left (y > 0) and right");
    }
    if (model_.wheels.empty()) {
      throw problem("",
                    "no drive wheels: expected continuous joints whose child link has a "
                    "cylinder or sphere collision");
    }
    return std::move(model_);
  }

 private:
  InputError problem(const std::string& link, const std::string& message) const {
    return InputError(
        InputProblem{file_.string(), 0, 0, link.empty() ? "" : "link " + link, message});
  }

  // Mass properties are summed about the body origin first, then moved to the com.
  struct MassSum {
    double mass = 0.0;
    Eigen::Vector3d first_moment = Eigen::Vector3d::Zero();
    Eigen::Matrix3d inertia_origin = Eigen::Matrix3d::Zero();  // about the body origin
  };

  void add_link(const urdf::Link& link, int body_index, const Eigen::Isometry3d& T_body_link) {
    model_.frames[link.name] = Frame{body_index, T_body_link};
    add_inertial(link, body_index, T_body_link);
    add_collisions(link, body_index, T_body_link);
    check_visuals(link);
    for (const auto& joint : link.child_joints) {
      const urdf::LinkConstSharedPtr child = find_child(link, joint->child_link_name);
      const Eigen::Isometry3d T_parent_child = to_isometry(joint->parent_to_joint_origin_transform);
      const JointType type = joint_type(joint->type);
      if (type == JointType::kFixed) {
        add_link(*child, body_index, T_body_link * T_parent_child);
      } else if (type == JointType::kContinuous && body_index == 0 && has_round_collision(*child)) {
        add_wheel(*joint, *child, T_body_link * T_parent_child);
      } else {
        model_.warnings.push_back("joint " + joint->name +
                                  " is not a drive wheel and is frozen "
                                  "at position 0");
        add_link(*child, body_index, T_body_link * T_parent_child);
      }
    }
  }

  urdf::LinkConstSharedPtr find_child(const urdf::Link& link, const std::string& name) const {
    for (const auto& child : link.child_links) {
      if (child->name == name) return child;
    }
    throw problem(link.name, "child link " + name + " not found");
  }

  // True when the link, or a link fixed to it, has a cylinder or sphere collision.
  static bool has_round_collision(const urdf::Link& link) {
    for (const auto& c : link.collision_array) {
      if (c->geometry && (c->geometry->type == urdf::Geometry::CYLINDER ||
                          c->geometry->type == urdf::Geometry::SPHERE)) {
        return true;
      }
    }
    for (const auto& joint : link.child_joints) {
      if (joint->type != urdf::Joint::FIXED) continue;
      for (const auto& child : link.child_links) {
        if (child->name == joint->child_link_name && has_round_collision(*child)) return true;
      }
    }
    return false;
  }

  void add_wheel(const urdf::Joint& joint, const urdf::Link& child,
                 const Eigen::Isometry3d& T_base_body) {
    const int index = static_cast<int>(model_.bodies.size());
    Body body;
    body.name = child.name;
    body.parent = 0;
    body.joint = joint.name;
    body.joint_type = JointType::kContinuous;
    body.T_parent_body = T_base_body;
    body.axis_body = to_vector(joint.axis);
    if (body.axis_body.norm() < 1e-9)
      throw problem(child.name, "joint " + joint.name + " has a zero axis");
    body.axis_body.normalize();
    const bool has_limit = joint.limits != nullptr;
    body.effort_limit = has_limit && joint.limits->effort > 0 ? joint.limits->effort
                                                              : options_.default_wheel_effort;
    body.velocity_limit = has_limit && joint.limits->velocity > 0 ? joint.limits->velocity
                                                                  : options_.default_wheel_velocity;
    model_.bodies.push_back(body);
    add_link(child, index, Eigen::Isometry3d::Identity());

    const Body& built = model_.bodies[index];
    Wheel wheel;
    wheel.body = index;
    wheel.joint = joint.name;
    wheel.position_base = T_base_body.translation();
    wheel.left = wheel.position_base.y() > 0.0;
    wheel.axis_base = T_base_body.linear() * built.axis_body;
    wheel.effort_limit = built.effort_limit;
    wheel.velocity_limit = built.velocity_limit;
    // A positive rate about axis a rolls the base along a x z; its x part is a_y.
    if (std::abs(wheel.axis_base.y()) < 0.7) {
      throw problem(child.name, "wheel joint " + joint.name +
                                    " axis is not lateral (expected "
                                    "roughly along the base's y axis)");
    }
    wheel.forward_sign = wheel.axis_base.y() > 0 ? 1.0 : -1.0;
    for (const auto& c : built.collisions) {
      if (c.shape.kind == Shape::Kind::kCylinder) {
        wheel.radius = c.shape.radius;
        wheel.width = c.shape.length;
        const Eigen::Vector3d cylinder_axis = c.T_body_shape.linear().col(2);
        if (std::abs(cylinder_axis.dot(built.axis_body)) < 0.99) {
          model_.warnings.push_back("wheel " + child.name +
                                    ": cylinder axis is not the joint axis");
        }
        break;
      }
      if (c.shape.kind == Shape::Kind::kSphere) {
        wheel.radius = c.shape.radius;
        break;
      }
    }
    model_.wheels.push_back(wheel);
  }

  void add_inertial(const urdf::Link& link, int body_index, const Eigen::Isometry3d& T_body_link) {
    if (!link.inertial) return;
    const urdf::Inertial& in = *link.inertial;
    if (!(in.mass >= 0.0) || !std::isfinite(in.mass)) throw problem(link.name, "mass must be >= 0");
    Eigen::Matrix3d I;
    I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
    if (!I.allFinite()) throw problem(link.name, "inertia is not finite");
    const Eigen::Isometry3d T_body_inertial = T_body_link * to_isometry(in.origin);
    const Eigen::Matrix3d R = T_body_inertial.linear();
    const Eigen::Vector3d c = T_body_inertial.translation();
    MassSum& sum = sums_[body_index];
    sum.mass += in.mass;
    sum.first_moment += in.mass * c;
    sum.inertia_origin +=
        R * I * R.transpose() +
        in.mass * (c.squaredNorm() * Eigen::Matrix3d::Identity() - c * c.transpose());
  }

  void finish_inertia(Body& body) {
    const int index = static_cast<int>(&body - model_.bodies.data());
    const MassSum& sum = sums_[index];
    body.mass = sum.mass;
    if (sum.mass <= 0.0) return;
    body.com_body = sum.first_moment / sum.mass;
    const Eigen::Vector3d& c = body.com_body;
    body.inertia_body =
        sum.inertia_origin -
        sum.mass * (c.squaredNorm() * Eigen::Matrix3d::Identity() - c * c.transpose());
  }

  void add_collisions(const urdf::Link& link, int body_index,
                      const Eigen::Isometry3d& T_body_link) {
    for (const auto& c : link.collision_array) {
      if (!c->geometry) continue;
      Collision collision;
      collision.link = link.name;
      collision.T_body_shape = T_body_link * to_isometry(c->origin);
      Shape& shape = collision.shape;
      switch (c->geometry->type) {
        case urdf::Geometry::BOX: {
          const auto& box = static_cast<const urdf::Box&>(*c->geometry);
          shape.kind = Shape::Kind::kBox;
          shape.box_size = to_vector(box.dim);
          if (!(shape.box_size.minCoeff() > 0.0)) throw problem(link.name, "box size must be > 0");
          break;
        }
        case urdf::Geometry::CYLINDER: {
          const auto& cyl = static_cast<const urdf::Cylinder&>(*c->geometry);
          shape.kind = Shape::Kind::kCylinder;
          shape.radius = cyl.radius;
          shape.length = cyl.length;
          if (!(shape.radius > 0.0 && shape.length > 0.0)) {
            throw problem(link.name, "cylinder radius and length must be > 0");
          }
          break;
        }
        case urdf::Geometry::SPHERE: {
          shape.kind = Shape::Kind::kSphere;
          shape.radius = static_cast<const urdf::Sphere&>(*c->geometry).radius;
          if (!(shape.radius > 0.0)) throw problem(link.name, "sphere radius must be > 0");
          break;
        }
        case urdf::Geometry::MESH: {
          const auto& mesh = static_cast<const urdf::Mesh&>(*c->geometry);
          shape.kind = Shape::Kind::kMesh;
          const auto path = resolve_resource(mesh.filename, file_.parent_path());
          if (!path) {
            throw problem(link.name, "collision mesh " + mesh.filename +
                                         ": package not found in ROS_PACKAGE_PATH");
          }
          shape.mesh_file = *path;
          try {
            shape.mesh = load_mesh_file(*path, to_vector(mesh.scale));
          } catch (const InputError& e) {
            throw problem(link.name, "collision mesh " + mesh.filename + ": " + e.what());
          }
          break;
        }
        default:
          throw problem(link.name, "unsupported collision geometry");
      }
      model_.bodies[body_index].collisions.push_back(std::move(collision));
    }
  }

  void check_visuals(const urdf::Link& link) {
    for (const auto& v : link.visual_array) {
      if (!v->geometry || v->geometry->type != urdf::Geometry::MESH) continue;
      const auto& mesh = static_cast<const urdf::Mesh&>(*v->geometry);
      const auto path = resolve_resource(mesh.filename, file_.parent_path());
      std::error_code ec;
      if (!path || !fs::is_regular_file(*path, ec)) {
        model_.warnings.push_back("link " + link.name + ": visual mesh " + mesh.filename +
                                  " not found");
      }
    }
  }

  fs::path file_;
  RobotModelOptions options_;
  RobotModel model_;
  std::map<int, MassSum> sums_;
};

}  // namespace

double RobotModel::total_mass() const {
  double mass = 0.0;
  for (const auto& b : bodies) mass += b.mass;
  return mass;
}

std::optional<Eigen::Isometry3d> RobotModel::T_base_link(const std::string& link) const {
  const auto it = frames.find(link);
  if (it == frames.end()) return std::nullopt;
  const Body& body = bodies[it->second.body];
  const Eigen::Isometry3d T_base_body =
      body.parent < 0 ? Eigen::Isometry3d::Identity() : body.T_parent_body;
  return T_base_body * it->second.T_body_link;
}

double RobotModel::track_width() const {
  double left = 0.0, right = 0.0;
  int n_left = 0, n_right = 0;
  for (const auto& w : wheels) {
    if (w.left) {
      left += w.position_base.y();
      ++n_left;
    } else {
      right += w.position_base.y();
      ++n_right;
    }
  }
  if (n_left == 0 || n_right == 0) return 0.0;
  return left / n_left - right / n_right;
}

double RobotModel::wheelbase() const {
  double front = -1e300, rear = 1e300;
  for (const auto& w : wheels) {
    front = std::max(front, w.position_base.x());
    rear = std::min(rear, w.position_base.x());
  }
  return wheels.empty() ? 0.0 : front - rear;
}

RobotModel load_robot_model(const fs::path& urdf_file, const RobotModelOptions& options) {
  std::error_code ec;
  if (!fs::is_regular_file(urdf_file, ec)) {
    throw InputError(InputProblem{urdf_file.string(), 0, 0, "", "URDF file not found"});
  }
  urdf::ModelInterfaceSharedPtr urdf;
  std::string errors;
  {
    CapturingOutput capture;
    urdf = urdf::parseURDFFile(urdf_file.string());
    errors = capture.errors;
  }
  if (!urdf) {
    throw InputError(InputProblem{urdf_file.string(), 0, 0, "",
                                  "not a valid URDF" + (errors.empty() ? "" : ": " + errors) +
                                      " (xacro files must be expanded first)"});
  }
  return Builder(urdf_file, options).build(*urdf);
}

}  // namespace crossbench::robot
