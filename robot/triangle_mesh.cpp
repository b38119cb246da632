#include "robot/triangle_mesh.hpp"

namespace crossbench::robot {

void TriangleMesh::append(const TriangleMesh& other, const Eigen::Isometry3d& T_this_other) {
  const int offset = static_cast<int>(vertices.size());
  const Eigen::Isometry3f T = T_this_other.cast<float>();
  // No reserve here: an exact reserve per call would defeat the vector's geometric growth
  // and make appending many small objects to a large terrain quadratic.
  for (const auto& v : other.vertices) vertices.push_back(T * v);
  for (const auto& t : other.triangles) triangles.push_back(t + Eigen::Vector3i::Constant(offset));
}

}  // namespace crossbench::robot
