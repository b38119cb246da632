#include "robot/triangle_mesh.hpp"

namespace crossbench::robot {

void TriangleMesh::append(const TriangleMesh& other, const Eigen::Isometry3d& T_this_other) {
  const int offset = static_cast<int>(vertices.size());
  const Eigen::Isometry3f T = T_this_other.cast<float>();
  vertices.reserve(vertices.size() + other.vertices.size());
  for (const auto& v : other.vertices) vertices.push_back(T * v);
  triangles.reserve(triangles.size() + other.triangles.size());
  for (const auto& t : other.triangles) triangles.push_back(t + Eigen::Vector3i::Constant(offset));
}

}  // namespace crossbench::robot
