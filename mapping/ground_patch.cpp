#include "mapping/ground_patch.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace crossbench::mapping {

GroundPatch::GroundPatch(const GroundGrid& grid, const Eigen::Vector2d& centre, double radius_m)
    : centre_(centre), radius_m_(radius_m), resolution_(grid.config().resolution_m) {
  if (!(radius_m > 0.0)) throw std::invalid_argument("ground patch: radius_m must be positive");
  const int reach = static_cast<int>(std::ceil(radius_m / resolution_));
  origin_x_ = static_cast<std::int32_t>(std::floor(centre.x() / resolution_)) - reach;
  origin_y_ = static_cast<std::int32_t>(std::floor(centre.y() / resolution_)) - reach;
  side_ = 2 * reach + 1;
  cells_.assign(static_cast<std::size_t>(side_) * side_,
                Cell{std::numeric_limits<float>::quiet_NaN(), 0.f, 0.f, 0.f});
  take(grid);
}

void GroundPatch::update(const GroundGrid& grid) {
  if (!cells_.empty()) take(grid);
}

void GroundPatch::take(const GroundGrid& grid) {
  for (int j = 0; j < side_; ++j) {
    for (int i = 0; i < side_; ++i) {
      const Eigen::Vector2d c((origin_x_ + i + 0.5) * resolution_,
                              (origin_y_ + j + 0.5) * resolution_);
      if ((c - centre_).squaredNorm() > radius_m_ * radius_m_) continue;
      GroundPlane plane;
      if (!grid.plane_at(c.x(), c.y(), plane)) continue;
      Cell& cell = cells_[static_cast<std::size_t>(j) * side_ + i];
      if (std::isnan(cell.height)) ++count_;
      cell = {static_cast<float>(plane.height), static_cast<float>(plane.slope.x()),
              static_cast<float>(plane.slope.y()), static_cast<float>(plane.residual_variance)};
    }
  }
}

GroundPlane GroundPatch::plane_of(int i, int j, const Cell& c) const {
  GroundPlane plane;
  plane.centre = {(origin_x_ + i + 0.5) * resolution_, (origin_y_ + j + 0.5) * resolution_};
  plane.height = c.height;
  plane.slope = {c.slope_x, c.slope_y};
  plane.residual_variance = c.residual_variance;
  return plane;
}

bool GroundPatch::plane_at(double x, double y, GroundPlane& out) const {
  if (cells_.empty()) return false;
  const long i = static_cast<long>(std::floor(x / resolution_)) - origin_x_;
  const long j = static_cast<long>(std::floor(y / resolution_)) - origin_y_;
  if (i < 0 || j < 0 || i >= side_ || j >= side_) return false;
  const Cell& c = cells_[static_cast<std::size_t>(j) * side_ + i];
  if (std::isnan(c.height)) return false;
  out = plane_of(static_cast<int>(i), static_cast<int>(j), c);
  return true;
}

std::vector<GroundPlane> GroundPatch::planes() const {
  std::vector<GroundPlane> out;
  out.reserve(count_);
  for (int j = 0; j < side_; ++j)
    for (int i = 0; i < side_; ++i) {
      const Cell& c = cells_[static_cast<std::size_t>(j) * side_ + i];
      if (!std::isnan(c.height)) out.push_back(plane_of(i, j, c));
    }
  return out;
}

}  // namespace crossbench::mapping
