#pragma once
// Ground truth for the maps, from the world the simulator built (tools/ sees both sides):
// the true top height of every cell (terrain and static objects), the bare terrain under
// it, and metrics of a run's composite maps against them.
#include <Eigen/Core>
#include <array>
#include <vector>

#include "mapping/map_builder.hpp"
#include "sim/world.hpp"

namespace crossbench::tools {

struct MapTruth {
  mapping::HeightGrid top;    // highest static surface over each cell centre
  std::vector<float> ground;  // terrain alone, same cells
  explicit MapTruth(const mapping::GridWindow& window)
      : top(window), ground(window.cell_count(), 0.f) {}
};

// Rasterizes the world's static triangles (moving objects are left out) into `window`.
MapTruth true_heights(const sim::World& world, const mapping::GridWindow& window);

// The lowest ground within `radius_m` of each cell (sampled every other cell): a surface
// that rises above it by an obstacle's height stands out of its surroundings, as a rock or
// a box does and a slope does not.
std::vector<float> lowest_ground(const MapTruth& truth, double radius_m);

struct MapMetrics {
  // Elevation over the composite's known cells.
  std::size_t elevation_cells = 0;
  double elevation_rmse_m = 0.0;
  double elevation_mean_abs_m = 0.0;
  double elevation_mean_error_m = 0.0;  // map minus truth: a bias shows the pose's z error
  // The same over the ground at least kEdgeMargin from any obstacle: a wall taller than
  // the scanner has a top that no return reaches, and range noise spreads an obstacle's
  // returns over the cells beside it, so those say little about the ground.
  static constexpr double kEdgeMargin = 0.15;  // [m]
  std::size_t ground_cells = 0;
  double ground_elevation_rmse_m = 0.0;
  // Occupancy over the cells the composite calls free or occupied, within one cell (a mapped
  // obstacle cell is right if a true one is within a cell, a missed one is a free cell with
  // no mapped obstacle within a cell); truly occupied means a
  // static surface rising over obstacle_min_height above the lowest ground within
  // kReliefRadius.
  static constexpr double kReliefRadius = 0.4;  // [m], about the rover's half length
  std::size_t occupied_true_positive = 0, occupied_false_positive = 0, occupied_false_negative = 0;
  std::size_t free_true = 0;
  double occupancy_precision = 0.0, occupancy_recall = 0.0;
  // Crossability, all headings pooled: [truth: traversable, blocked][map: unknown,
  // traversable, blocked], over cells whose true crossability is known.
  std::array<std::array<std::size_t, 3>, 2> crossability{};
  double crossability_agreement = 0.0;  // of the cells the map decided
  // Coverage: known composite cells, and the fraction of cells within `coverage_radius_m`
  // of the driven path that are known.
  double known_area_m2 = 0.0;
  double coverage_near_path = 0.0;
  double coverage_radius_m = 5.0;
};

MapMetrics map_metrics(mapping::MapBuilder& maps, const sim::World& world,
                       const std::vector<Eigen::Vector2d>& path, double coverage_radius_m = 5.0);

}  // namespace crossbench::tools
