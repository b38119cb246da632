#pragma once
// The seed report's 2D occupancy grids. The local map is centred on the robot and scrolls
// with it (a circular buffer); the composite map is the global superposition of local maps,
// fed by projecting what each local cell learnt since its last projection. Evidence of an
// obstacle is spread over the robot's pose error ellipse (weakened with the distance from
// its cell), so that an uncertain pose widens obstacles; evidence of free space stays in
// its cell, so that it never erodes them.
//
// Which 3D returns are obstacles (stated, configurable): a return whose height above the
// robot's ground plane (the plane of its wheel contacts, tilted with the robot) lies in
// [obstacle_min_height_m, obstacle_max_height_m] marks its cell towards occupied. A beam
// marks cells towards free only where it passes below clear_height_m over them: there, any
// obstacle of the band would have stopped it. A beam passing higher proves nothing about a
// low box under it. So a return from the ground clears the last stretch of its beam; a
// horizontal 2D scanner needs clear_height_m above its own height. Cells behind an obstacle
// return, up to where the beam's extension reaches clear_height_m (its geometric shadow at
// that height), are flagged shadowed; a shadowed cell that no beam updated is occluded.
#include <Eigen/Core>
#include <cstdint>
#include <span>
#include <vector>

#include "mapping/grid_window.hpp"
#include "mapping/occupancy_table.hpp"
#include "mapping/scan_projection.hpp"

namespace crossbench::mapping {

enum class CellState : std::uint8_t { kUnknown, kFree, kOccupied, kOccluded };

struct OccupancyConfig {
  double resolution_m = 0.05;
  double local_size_m = 24.0;
  double composite_size_m = 100.0;
  double p_hit = 0.7;   // P_occ of the endpoint cell (the sensor's probability factor)
  double p_pass = 0.4;  // P_occ of the cells the beam passes
  double p_min = 0.05;  // clamps, so that a moved obstacle can be cleared again
  double p_max = 0.97;
  double obstacle_min_height_m = 0.15;
  double obstacle_max_height_m = 2.0;
  double clear_height_m = 0.15;
  double shadow_max_range_m = 30.0;
  // Classification of a cell's probability.
  double occupied_above = 0.6;
  double free_below = 0.4;
  // Pose uncertainty is spread over at most this many cells from the projected cell.
  int max_spread_cells = 4;
};

// Cell flags shared by local and composite maps.
namespace cell_flag {
constexpr std::uint8_t kUpdated = 1;   // some beam gave evidence
constexpr std::uint8_t kShadowed = 2;  // behind an obstacle return
constexpr std::uint8_t kDirty = 4;     // changed since the last projection (local only)
}  // namespace cell_flag

class OccupancyGrid {
 public:
  OccupancyGrid(const GridWindow& window, OccupancyLevel initial = OccupancyTable::kUnknown);
  const GridWindow& window() const { return window_; }
  GridWindow& window() { return window_; }
  OccupancyLevel level(CellIndex c) const { return level_[window_.index(c)]; }
  std::uint8_t flags(CellIndex c) const { return flags_[window_.index(c)]; }
  CellState state(CellIndex c, const OccupancyConfig& config) const;
  std::vector<OccupancyLevel>& levels() { return level_; }
  std::vector<std::uint8_t>& flags() { return flags_; }
  const std::vector<OccupancyLevel>& levels() const { return level_; }
  const std::vector<std::uint8_t>& flags() const { return flags_; }

 private:
  GridWindow window_;
  std::vector<OccupancyLevel> level_;
  std::vector<std::uint8_t> flags_;
};

class LocalOccupancyMap {
 public:
  LocalOccupancyMap(const OccupancyConfig& config, const Eigen::Vector2d& centre);
  // Scrolls the window to `centre`; cells that leave are dropped (project first).
  void move_to(const Eigen::Vector2d& centre);
  void insert(std::span<const Beam> beams);
  const OccupancyGrid& grid() const { return grid_; }
  const OccupancyTable& table() const { return table_; }
  const OccupancyConfig& config() const { return config_; }
  // Cells changed since the last projection, and what each held then.
  const std::vector<std::uint32_t>& dirty() const { return dirty_; }
  OccupancyLevel projected_level(std::uint32_t storage) const { return projected_[storage]; }
  void note_projected(std::uint32_t storage) { projected_[storage] = grid_.levels()[storage]; }
  void mark_projected();  // clears the dirty list

 private:
  void touch(std::size_t i);

  OccupancyConfig config_;
  OccupancyTable table_;
  OccupancyGrid grid_;
  std::vector<OccupancyLevel> projected_;
  std::vector<std::uint32_t> dirty_;
};

class CompositeOccupancyMap {
 public:
  CompositeOccupancyMap(const OccupancyConfig& config, const Eigen::Vector2d& centre);
  // Fuses what the local map learnt since its last projection; the robot was at
  // `robot_xy` with covariance (x, y, yaw) when it learnt it.
  void project(LocalOccupancyMap& local, const Eigen::Vector2d& robot_xy,
               const Eigen::Matrix3d& covariance_xy_yaw);
  const OccupancyGrid& grid() const { return grid_; }
  const OccupancyConfig& config() const { return config_; }

 private:
  struct Tap {
    int dx, dy, weight;  // weight in OccupancyTable::kWeights units
  };
  std::vector<Tap> kernel(const Eigen::Matrix2d& covariance) const;

  OccupancyConfig config_;
  OccupancyTable table_;
  OccupancyGrid grid_;
};

}  // namespace crossbench::mapping
