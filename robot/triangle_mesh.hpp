#pragma once
// An indexed triangle set: the common currency of collision and ray casting.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

namespace crossbench::robot {

struct TriangleMesh {
  std::vector<Eigen::Vector3f> vertices;
  std::vector<Eigen::Vector3i> triangles;  // counter-clockwise seen from outside

  bool empty() const { return triangles.empty(); }
  // Appends `other` with its vertices mapped by `T_this_other`.
  void append(const TriangleMesh& other,
              const Eigen::Isometry3d& T_this_other = Eigen::Isometry3d::Identity());
};

}  // namespace crossbench::robot
