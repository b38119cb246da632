#pragma once
// The seed report's 2.5D maps: every cell has a height and a state, known (a return landed
// in it), occluded (hidden behind an obstacle; its height estimated) or unknown.
//
// Known heights carry a variance and are fused by a Kalman update, gated against outliers
// as in elevation mapping for rough terrain: a return within gate_sigma of the cell's
// estimate is fused; a higher one replaces it (something stands there: the top of an
// obstacle wins over its sides and over the ground beside it) once `confirm_taller` such
// returns in a row agree; a lower one is ignored.
//
// Occluded cells get their height by one of the report's two methods:
//  - kLinear ("linear progressing"): along the line from the sensor through the cell,
//    interpolated between the nearest known cells before and behind the shadow;
//  - kMinimum ("discrete minimisation"): the lowest height at which any beam passed over
//    the cell, the lowest surface the passing beams allow (kLinear where none passed).
//
// The composite map aggregates local maps by this rule base (local state -> composite state):
//   local unknown                       -> composite unchanged
//   local known,    composite not known -> known, the local cell's new returns
//   local known,    composite known     -> the local cell's new returns added (the local
//                                          map gated them); if the local cell started
//                                          afresh (a taller surface, or seen again after
//                                          scrolling out), its estimate goes through the
//                                          same gate as a return
//   local occluded, composite unknown   -> occluded, the local estimate
//   local occluded, composite occluded  -> occluded, the lower estimate (both are upper
//                                          bounds) for kMinimum, the newer for kLinear
//   local occluded, composite known     -> unchanged (seen beats guessed)
// Only returns fused since the last projection are projected, so each enters once.
#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <span>
#include <vector>

#include "mapping/grid_window.hpp"
#include "mapping/scan_projection.hpp"

namespace crossbench::mapping {

enum class HeightState : std::uint8_t { kUnknown, kKnown, kOccluded };
enum class OcclusionFill { kLinear, kMinimum };

struct ElevationConfig {
  double resolution_m = 0.05;
  double local_size_m = 24.0;
  double composite_size_m = 100.0;
  double gate_sigma = 3.0;
  int confirm_taller = 2;             // consistent returns above the gate that replace a cell
  double min_height_sigma_m = 0.005;  // floor under a return's height spread
  double cell_slope = 0.58;           // slope (tan) assumed within a cell, for its height spread
  // Returns this high above the robot's ground plane cast shadows (as the occupancy band).
  double shadow_min_height_m = 0.15;
  double shadow_max_range_m = 30.0;
  OcclusionFill fill = OcclusionFill::kMinimum;
  double fill_search_m = 2.0;  // kLinear looks this far along the line for known cells
  // A change smaller than this is not reported to the crossability maps.
  double change_threshold_m = 0.01;
};

// Heights and states on a window: what crossability and drivability read.
struct HeightGrid {
  GridWindow window;
  std::vector<float> height;
  std::vector<float> variance;
  std::vector<HeightState> state;
  explicit HeightGrid(const GridWindow& w)
      : window(w),
        height(w.cell_count(), 0.f),
        variance(w.cell_count(), 0.f),
        state(w.cell_count(), HeightState::kUnknown) {}
  HeightState state_at(CellIndex c) const {
    return window.contains(c) ? state[window.index(c)] : HeightState::kUnknown;
  }
};

// Cells whose height or state changed by more than the threshold since the last call.
class ChangeLog {
 public:
  explicit ChangeLog(std::size_t cells) : reported_(cells, 0.f), listed_(cells, 0) {}
  void note(std::size_t i, float height, bool state_changed, float threshold) {
    if (listed_[i]) return;
    if (state_changed || std::abs(height - reported_[i]) > threshold) {
      listed_[i] = 1;
      changed_.push_back(static_cast<std::uint32_t>(i));
    }
  }
  // Hands out the changed cells and takes their heights as reported.
  std::vector<std::uint32_t> take(const std::vector<float>& heights);
  void reset(std::size_t i) { reported_[i] = 0.f; }

 private:
  std::vector<float> reported_;
  std::vector<std::uint8_t> listed_;
  std::vector<std::uint32_t> changed_;
};

class LocalElevationMap {
 public:
  LocalElevationMap(const ElevationConfig& config, const Eigen::Vector2d& centre);
  void move_to(const Eigen::Vector2d& centre);
  void insert(std::span<const Beam> beams);
  // Estimates the heights of occluded cells touched since the last call; `sensor_xy` is
  // where the beams came from (the robot).
  void fill_occluded(const Eigen::Vector2d& sensor_xy);
  const HeightGrid& grid() const { return grid_; }
  const ElevationConfig& config() const { return config_; }
  std::vector<std::uint32_t> take_changes() { return changes_.take(grid_.height); }

 private:
  friend class CompositeElevationMap;
  void touch(std::size_t i);
  void fuse(std::size_t i, float z, float var);
  float linear_fill(CellIndex c, const Eigen::Vector2d& sensor_xy, bool& found) const;

  ElevationConfig config_;
  HeightGrid grid_;
  std::vector<float> bound_;         // lowest beam height over the cell
  std::vector<std::uint8_t> flags_;  // shadowed, dirty
  std::vector<float> new_info_;      // sum of 1/var of returns fused since projection
  std::vector<float> new_weighted_;  // sum of z/var of the same
  std::vector<float> candidate_;     // a taller surface waiting for confirmation
  std::vector<std::uint8_t> candidates_;
  std::vector<std::uint32_t> dirty_;  // touched since the last projection
  ChangeLog changes_;
};

class CompositeElevationMap {
 public:
  CompositeElevationMap(const ElevationConfig& config, const Eigen::Vector2d& centre);
  void project(LocalElevationMap& local);
  const HeightGrid& grid() const { return grid_; }
  std::vector<std::uint32_t> take_changes() { return changes_.take(grid_.height); }

 private:
  ElevationConfig config_;
  HeightGrid grid_;
  std::vector<float> info_;      // sum of 1/var of the returns behind each known height
  std::vector<float> weighted_;  // sum of z/var of the same
  ChangeLog changes_;
};

}  // namespace crossbench::mapping
