#include "mapping/self_filter.hpp"

#include <algorithm>
#include <cmath>

namespace crossbench::mapping {

SelfFilter::SelfFilter(const robot::RobotModel& robot, double margin, double max_margin)
    : margin_(margin) {
  for (const auto& body : robot.bodies) {
    const Eigen::Isometry3d T_base_body =
        body.parent < 0 ? Eigen::Isometry3d::Identity() : body.T_parent_body;
    for (const auto& collision : body.collisions) {
      const Eigen::Isometry3d T_base_shape = T_base_body * collision.T_body_shape;
      Solid s{collision.shape.kind, T_base_shape.inverse(), Eigen::Vector3d::Zero()};
      Eigen::Vector3d reach = Eigen::Vector3d::Zero();  // bounding half extents, shape frame
      switch (collision.shape.kind) {
        case robot::Shape::Kind::kBox:
          s.half_extents = collision.shape.box_size / 2;
          reach = s.half_extents;
          break;
        case robot::Shape::Kind::kCylinder:
          s.radius = collision.shape.radius;
          s.half_length = collision.shape.length / 2;
          reach = {s.radius, s.radius, s.half_length};
          break;
        case robot::Shape::Kind::kSphere:
          s.radius = collision.shape.radius;
          reach = Eigen::Vector3d::Constant(s.radius);
          break;
        case robot::Shape::Kind::kMesh: {
          Eigen::AlignedBox3d box;
          for (const auto& v : collision.shape.mesh.vertices) box.extend(v.cast<double>());
          if (box.isEmpty()) continue;
          s.centre = box.center();
          s.half_extents = box.sizes() / 2;
          reach = s.half_extents + s.centre.cwiseAbs();
          break;
        }
      }
      // Corners of the shape's bounds, in the base frame, for the quick reject.
      for (int corner = 0; corner < 8; ++corner) {
        const Eigen::Vector3d c((corner & 1) ? reach.x() : -reach.x(),
                                (corner & 2) ? reach.y() : -reach.y(),
                                (corner & 4) ? reach.z() : -reach.z());
        bounds_.extend(T_base_shape * c);
      }
      solids_.push_back(s);
    }
  }
  if (!bounds_.isEmpty()) {
    bounds_.min().array() -= std::max(margin, max_margin);
    bounds_.max().array() += std::max(margin, max_margin);
  }
}

bool SelfFilter::is_robot(const Eigen::Vector3d& p_base, double margin) const {
  if (bounds_.isEmpty() || !bounds_.contains(p_base)) return false;
  for (const auto& s : solids_) {
    const Eigen::Vector3d p = s.T_shape_base * p_base;
    switch (s.kind) {
      case robot::Shape::Kind::kBox:
      case robot::Shape::Kind::kMesh:
        if (((p - s.centre).cwiseAbs() - s.half_extents).maxCoeff() <= margin) return true;
        break;
      case robot::Shape::Kind::kCylinder:
        if (std::hypot(p.x(), p.y()) <= s.radius + margin &&
            std::abs(p.z()) <= s.half_length + margin) {
          return true;
        }
        break;
      case robot::Shape::Kind::kSphere:
        if (p.norm() <= s.radius + margin) return true;
        break;
    }
  }
  return false;
}

}  // namespace crossbench::mapping
