#include "sim/heightfield.hpp"

#include <algorithm>
#include <cmath>

namespace crossbench::sim {

Heightfield::Heightfield(Eigen::Vector2d origin, double resolution, int nx, int ny, float fill)
    : origin_(origin),
      resolution_(resolution),
      nx_(nx),
      ny_(ny),
      heights_(static_cast<std::size_t>(nx) * ny, fill) {}

bool Heightfield::contains(double x, double y) const {
  const Eigen::Vector2d hi = max_corner();
  return x >= origin_.x() && y >= origin_.y() && x <= hi.x() && y <= hi.y();
}

void Heightfield::locate(double x, double y, int& ix, int& iy, double& fx, double& fy) const {
  const double gx = std::clamp((x - origin_.x()) / resolution_, 0.0, nx_ - 1.0);
  const double gy = std::clamp((y - origin_.y()) / resolution_, 0.0, ny_ - 1.0);
  ix = std::min(static_cast<int>(gx), nx_ - 2);
  iy = std::min(static_cast<int>(gy), ny_ - 2);
  fx = gx - ix;
  fy = gy - iy;
}

double Heightfield::height(double x, double y) const {
  int ix, iy;
  double fx, fy;
  locate(x, y, ix, iy, fx, fy);
  const double h00 = at(ix, iy), h10 = at(ix + 1, iy), h01 = at(ix, iy + 1),
               h11 = at(ix + 1, iy + 1);
  // Below the diagonal (fx >= fy) the triangle is (00, 10, 11); above it, (00, 11, 01).
  if (fx >= fy) return h00 + fx * (h10 - h00) + fy * (h11 - h10);
  return h00 + fy * (h01 - h00) + fx * (h11 - h01);
}

Eigen::Vector3d Heightfield::normal(double x, double y) const {
  int ix, iy;
  double fx, fy;
  locate(x, y, ix, iy, fx, fy);
  const double h00 = at(ix, iy), h10 = at(ix + 1, iy), h01 = at(ix, iy + 1),
               h11 = at(ix + 1, iy + 1);
  const double dhdx = (fx >= fy ? h10 - h00 : h11 - h01) / resolution_;
  const double dhdy = (fx >= fy ? h11 - h10 : h01 - h00) / resolution_;
  return Eigen::Vector3d(-dhdx, -dhdy, 1.0).normalized();
}

robot::TriangleMesh Heightfield::to_mesh() const {
  robot::TriangleMesh mesh;
  mesh.vertices.reserve(heights_.size());
  for (int iy = 0; iy < ny_; ++iy) {
    for (int ix = 0; ix < nx_; ++ix) {
      const Eigen::Vector2d p = node(ix, iy);
      mesh.vertices.emplace_back(static_cast<float>(p.x()), static_cast<float>(p.y()), at(ix, iy));
    }
  }
  mesh.triangles.reserve(static_cast<std::size_t>(nx_ - 1) * (ny_ - 1) * 2);
  for (int iy = 0; iy + 1 < ny_; ++iy) {
    for (int ix = 0; ix + 1 < nx_; ++ix) {
      const int v00 = iy * nx_ + ix, v10 = v00 + 1, v01 = v00 + nx_, v11 = v01 + 1;
      mesh.triangles.emplace_back(v00, v10, v11);
      mesh.triangles.emplace_back(v00, v11, v01);
    }
  }
  return mesh;
}

}  // namespace crossbench::sim
