#pragma once
// The planner's view of the ground: a cost per cell and, per heading, whether the robot may
// drive through it that way. Built from the maps of mapping/:
//   - a cell is lethal where it is blocked for every heading, or within the inflation
//     radius of such a cell: the part of the footprint that reaches beyond the
//     crossability baselines (half the wheelbase), which the blocked cells already keep
//     clear;
//   - otherwise its cost is the drivability cost (0 for flat ground, up to the sum of its
//     weights, 1, where the small scale sees a step: crossability says which way it goes);
//   - a move along heading k may enter a cell only if that heading is traversable there, so
//     a ramp is climbed along its slope and a step taken downwards only;
//   - cells near a hazard (a lethal cell or one that some heading may not enter: a step, a
//     ramp's side) cost extra, falling linearly to nothing `caution_radius_m` out, so that
//     paths keep a margin from edges that odometry drift would otherwise put a wheel over;
//   - unknown cells follow the policy: optimistic (cost `unknown_cost`, every heading
//     allowed: explore an unknown field) or pessimistic (lethal: a careful robot).
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <span>
#include <vector>

#include "mapping/crossability.hpp"
#include "mapping/drivability.hpp"
#include "mapping/grid_window.hpp"

namespace crossbench::navigation {

enum class UnknownPolicy { kOptimistic, kPessimistic };

struct CostMapConfig {
  // The rover's half-width out to its tyres (0.43 m) less half its wheelbase (0.28 m).
  double inflation_radius_m = 0.15;
  UnknownPolicy unknown = UnknownPolicy::kOptimistic;
  float unknown_cost = 0.5f;
  double caution_radius_m = 0.6;  // beyond the inflation
  float caution_cost = 1.0f;      // next to a hazard
  // An ablation: false ignores crossability (every heading allowed, nothing lethal for it;
  // the drivability cost stays), the planner that CI shows failing the step world.
  bool use_crossability = true;
  mapping::DrivabilityConfig drivability;
};

constexpr float kLethal = std::numeric_limits<float>::infinity();

// The crossability heading (0 = +x, counter-clockwise by 45 deg) nearest to a direction.
inline int heading_bin(double yaw) {
  const int k = static_cast<int>(std::lround(yaw / (std::numbers::pi / 4.0)));
  return ((k % 8) + 8) % 8;
}

class CostMap {
 public:
  explicit CostMap(const mapping::GridWindow& window)
      : window_(window), cost_(window.cell_count(), 0.f), headings_(window.cell_count(), 0xFF) {}
  const mapping::GridWindow& window() const { return window_; }
  float cost(mapping::CellIndex c) const {
    return window_.contains(c) ? cost_[window_.index(c)] : kLethal;
  }
  // May the robot enter `c` driving along heading k (0 = +x, counter-clockwise by 45 deg)?
  bool allows(mapping::CellIndex c, int heading) const {
    return window_.contains(c) && ((headings_[window_.index(c)] >> heading) & 1);
  }
  void set(mapping::CellIndex c, float cost, std::uint8_t headings = 0xFF) {
    set_stored(window_.index(c), cost, headings);
  }
  // The same by storage index (GridWindow::index).
  void set_stored(std::size_t k, float cost, std::uint8_t headings) {
    cost_[k] = cost;
    headings_[k] = headings;
  }
  // May the robot meet `c` along heading k without a step in the way, whatever the slope and
  // roll there? A step is met at any angle, while a slope's roll grows smoothly with the
  // heading, so a motion between two headings' bins must be step-free in both (the OMPL
  // planner's segments). Every heading unless set_step_free() was called.
  bool step_free(mapping::CellIndex c, int heading) const {
    return window_.contains(c) &&
           (step_free_.empty() || ((step_free_[window_.index(c)] >> heading) & 1));
  }
  // The headings that the crossability of the same heights under steps_only() limits does not
  // block (unknown counts as free: the policy for unknown cells is the allowed headings').
  void set_step_free(const mapping::CrossabilityMap& steps);
  // Every cell's cost and allowed headings, by storage index (GridWindow::index).
  std::span<const float> stored_costs() const { return cost_; }
  std::span<const std::uint8_t> stored_headings() const { return headings_; }
  // Every cell whose centre lies within `radius_m` of `centre` becomes lethal.
  void set_lethal_disc(const Eigen::Vector2d& centre, double radius_m);
  // Every cell whose centre lies outside the rectangle [min, max] becomes lethal.
  void keep_inside(const Eigen::Vector2d& min, const Eigen::Vector2d& max);
  // The footprint: every cell within `radius_m` of a lethal cell becomes lethal.
  void inflate(double radius_m);
  // Cells within `radius_m` of a hazard (lethal, or not every heading allowed) cost up to
  // `cost` more, falling linearly with distance.
  void add_caution(double radius_m, float cost);

 private:
  mapping::GridWindow window_;
  std::vector<float> cost_;
  std::vector<std::uint8_t> headings_;   // bit k: heading k allowed
  std::vector<std::uint8_t> step_free_;  // bit k: no step along heading k; empty: all free
};

// The limits with slopes and roll out of the way (their limits at 89 deg): crossability under
// them blocks a heading for a step alone.
mapping::CrossabilityLimits steps_only(mapping::CrossabilityLimits limits);

// The cost map of a height grid and its crossability (same window).
CostMap build_cost_map(const mapping::HeightGrid& heights,
                       const mapping::CrossabilityMap& crossability, const CostMapConfig& config);

}  // namespace crossbench::navigation
