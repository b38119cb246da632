#pragma once
// The ground grid's planes within a radius of a point, kept when the grid has long moved on:
// a key view's ground, which a loop's later key view is aligned against (ground_refinement.hpp's
// align_ground). Cells are those of the grid (the same resolution and global indices), stored
// densely over the radius's square in floats: 16 bytes a cell, 100 kB for an 8 m radius at
// 0.2 m, where the grid's moments would take 2.8 MB.
#include <Eigen/Core>

#include <cstdint>
#include <vector>

#include "mapping/ground_grid.hpp"

namespace crossbench::mapping {

class GroundPatch {
 public:
  GroundPatch() = default;
  // The planes of `grid` whose cells' centres lie within `radius_m` of `centre` (local frame).
  GroundPatch(const GroundGrid& grid, const Eigen::Vector2d& centre, double radius_m);

  // Each cell's plane taken again from `grid` where it has one (the scans since filled it out);
  // cells the grid no longer holds (its window moved on) keep theirs.
  void update(const GroundGrid& grid);

  // The plane of the cell under (x, y), as GroundGrid::plane_at: false where none was kept.
  bool plane_at(double x, double y, GroundPlane& out) const;
  // Every kept plane.
  std::vector<GroundPlane> planes() const;
  std::size_t size() const { return count_; }
  bool empty() const { return count_ == 0; }

 private:
  struct Cell {
    float height = 0.f;  // NaN: no plane
    float slope_x = 0.f, slope_y = 0.f;
    float residual_variance = 0.f;
  };
  GroundPlane plane_of(int i, int j, const Cell& c) const;
  void take(const GroundGrid& grid);

  Eigen::Vector2d centre_ = Eigen::Vector2d::Zero();
  double radius_m_ = 0.0;

  double resolution_ = 0.0;
  std::int32_t origin_x_ = 0, origin_y_ = 0;  // global index of the lower-left cell
  int side_ = 0;                              // cells per side
  std::vector<Cell> cells_;
  std::size_t count_ = 0;
};

}  // namespace crossbench::mapping
