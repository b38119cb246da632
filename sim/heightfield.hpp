#pragma once
// A regular grid of terrain heights and the triangles it stands for.
#include <Eigen/Core>
#include <vector>

#include "robot/triangle_mesh.hpp"

namespace crossbench::sim {

class Heightfield {
 public:
  Heightfield() = default;
  // Nodes at origin + (ix, iy) * resolution, ix < nx, iy < ny; all heights `fill`.
  Heightfield(Eigen::Vector2d origin, double resolution, int nx, int ny, float fill = 0.f);

  int nx() const { return nx_; }
  int ny() const { return ny_; }
  double resolution() const { return resolution_; }
  const Eigen::Vector2d& origin() const { return origin_; }
  Eigen::Vector2d node(int ix, int iy) const {
    return origin_ + resolution_ * Eigen::Vector2d(ix, iy);
  }
  Eigen::Vector2d max_corner() const { return node(nx_ - 1, ny_ - 1); }
  bool contains(double x, double y) const;

  float& at(int ix, int iy) { return heights_[static_cast<std::size_t>(iy) * nx_ + ix]; }
  float at(int ix, int iy) const { return heights_[static_cast<std::size_t>(iy) * nx_ + ix]; }

  const std::vector<float>& data() const { return heights_; }  // row-major, x fastest

  // Height of the triangulated surface (see to_mesh) at (x, y), clamped to the grid.
  double height(double x, double y) const;
  // Upward unit normal of the triangle under (x, y).
  Eigen::Vector3d normal(double x, double y) const;

  // Two triangles per cell, split along the diagonal from (ix, iy) to (ix+1, iy+1).
  robot::TriangleMesh to_mesh() const;

 private:
  // Cell indices and the fractional position inside the cell.
  void locate(double x, double y, int& ix, int& iy, double& fx, double& fy) const;

  Eigen::Vector2d origin_ = Eigen::Vector2d::Zero();
  double resolution_ = 1.0;
  int nx_ = 0;
  int ny_ = 0;
  std::vector<float> heights_;
};

}  // namespace crossbench::sim
