#pragma once
// Drops the returns that hit the robot itself, from its collision geometry: a point is the
// robot's if it lies within a margin of one of the collision shapes (boxes, cylinders and
// spheres exactly; meshes by their bounding box), with every joint at zero. Wheels are
// cylinders about their axle, so their rotation does not matter.
#include <Eigen/Geometry>
#include <vector>

#include "robot/robot_model.hpp"

namespace crossbench::mapping {

class SelfFilter {
 public:
  SelfFilter() = default;
  // `margin`: the default; a query may ask for a wider one (up to `max_margin`).
  SelfFilter(const robot::RobotModel& robot, double margin, double max_margin = 0.5);
  bool is_robot(const Eigen::Vector3d& p_base) const { return is_robot(p_base, margin_); }
  bool is_robot(const Eigen::Vector3d& p_base, double margin) const;
  double margin() const { return margin_; }

 private:
  struct Solid {
    robot::Shape::Kind kind;
    Eigen::Isometry3d T_shape_base;  // base frame into the shape frame
    Eigen::Vector3d half_extents;    // box or mesh bounds (centred at `centre`)
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    double radius = 0.0;
    double half_length = 0.0;
  };
  std::vector<Solid> solids_;
  Eigen::AlignedBox3d bounds_;  // quick reject, base frame, grown by the largest margin
  double margin_ = 0.0;
};

}  // namespace crossbench::mapping
