#pragma once
// The seed report's crossability maps, per heading. For heading k (k * 45 deg counter-
// clockwise from the map's +x, so 0 is east and 2 north; k and k + 4 are opposite), a cell
// is traversable when, over the robot's own baselines centred on the cell:
//   - the slope along the heading, the difference of the mean heights (three cells each)
//     under the two axles of a robot centred on the cell, over the wheelbase, is at most
//     tan(climb) uphill and tan(descent) downhill;
//   - the slope across it, the same under the two tracks over the track width, is at most
//     tan(roll);
//   - no rise over step_window along the heading, within the wheelbase, under the centre
//     line or either track, exceeds step_up, and no drop exceeds step_down, on the
//     profiles' 3-medians (a one-cell spike is noise, not a step). The window spans at least two
//     cells, never neighbours only: range noise, mixed pixels and pooling spread a sharp edge over
//     two cells, and an 18 cm step must not pass as two of 9. On a ramp (both halves of the
//     baseline rising the same way by more than ramp_rad, over seen cells only) rises and drops
//     are measured from the robot's pitch line, the smaller of the two halves' slopes, as a wheel
//     meets them: else a 15 deg ramp's own rise takes 5.4 cm of 8.5 over the 0.1 m planning
//     grid's two-cell window, and the map's few centimetres of noise blocked the climb (ramp
//     world, seeds 1-32: 15 successes, 30 with it). Gentler ground keeps the raw rise, the
//     careful side: credited there too, the rubble world's rover drove onto rocks it could not
//     climb (22 successes of 32 against 23). A lone rock or a step rises under one half only
//     and gets no credit; an occluded cell's height (the lowest beam over it) can spread a
//     step's foot into a slope, hence seen cells only;
// non-traversable otherwise, and unknown if any cell used is unknown. Occluded cells count
// with their estimated heights. So a ramp steeper than the roll limit is crossable up and
// down but not across, and a step that may be descended but not climbed is crossable in one
// direction only.
#include <cstdint>
#include <span>
#include <vector>

#include "mapping/elevation_map.hpp"
#include "mapping/grid_window.hpp"

namespace crossbench::mapping {

struct CrossabilityLimits {
  double climb_rad = 0.436;    // 25 deg
  double descent_rad = 0.524;  // 30 deg
  double roll_rad = 0.262;     // 15 deg
  double step_up_m = 0.08;
  double step_down_m = 0.2;
  double step_window_m = 0.1;  // a 20 deg ramp rises 3.6 cm over it
  // A ramp: both halves of the baseline rising the same way more steeply than this. Its
  // steps are measured from the robot's pitch line (see the header comment).
  double ramp_rad = 0.1396;         // 8 deg
  double baseline_along_m = 0.56;   // the wheelbase
  double baseline_across_m = 0.74;  // the track
};

enum class Crossing : std::uint8_t { kUnknown = 0, kTraversable = 1, kBlocked = 2 };
enum class CrossingSummary : std::uint8_t { kUnknown, kAllHeadings, kSomeHeadings, kNoHeading };
constexpr int kHeadings = 8;
// The cell step along axis a = 0..3 (headings a and a + 4, which are opposite).
constexpr int kAxisStep[4][2] = {{1, 0}, {1, 1}, {0, 1}, {-1, 1}};

class CrossabilityMap {
 public:
  CrossabilityMap(const GridWindow& window, const CrossabilityLimits& limits);
  // Re-evaluation in two halves, each after following the height grid's window if it
  // scrolled: `mark` notes every cell whose baselines reach one of the `changed` cells of
  // `heights` (cheap), `refresh` evaluates them, so a map is evaluated only when read.
  void mark(const HeightGrid& heights, std::span<const std::uint32_t> changed);
  void refresh(const HeightGrid& heights);
  // Every cell afresh.
  void update_all(const HeightGrid& heights);
  Crossing at(CellIndex c, int heading) const {
    return static_cast<Crossing>((bits_at(c) >> (2 * heading)) & 3);
  }
  // All eight headings, 2 bits each (heading k in bits 2k and 2k + 1); 0 outside.
  std::uint16_t bits_at(CellIndex c) const {
    return window_.contains(c) ? bits_[window_.index(c)] : std::uint16_t{0};
  }
  // bits_at() of every cell, by storage index (GridWindow::index).
  std::span<const std::uint16_t> stored_bits() const { return bits_; }
  CrossingSummary summary(CellIndex c) const;
  const GridWindow& window() const { return window_; }
  const CrossabilityLimits& limits() const { return limits_; }
  // The crossability of one cell computed from scratch, for ground truth and tests.
  static std::uint16_t evaluate(const HeightGrid& heights, CellIndex c,
                                const CrossabilityLimits& limits);

  // The limits turned into cell counts and tangents for one resolution.
  struct Rules {
    double tan_climb = 0, tan_descent = 0, tan_roll = 0, tan_ramp = 0, step_up = 0, step_down = 0;
    int along[4] = {}, across[4] = {}, window[4] = {};  // per axis, in cells
    double step[4] = {};                                // cell spacing along each axis [m]
    // A profile's slope is (sum of its last three heights - sum of its first three) times
    // this: the mean heights' difference over the baseline, with one multiplication.
    double along_scale[4] = {}, across_scale[4] = {};
    double half_scale[4] = {};  // the same over half the baseline
    // The run of d cells along axis a [m], in float as the heights are: a rise over d cells
    // is measured from the robot's pitch line, which rises along * pitch_run(a, d) over it.
    float pitch_run(int a, int d) const { return static_cast<float>(d * step[a]); }
    int reach = 0;  // farthest cell a profile reads, in cells along x or y
    Rules(double resolution, const CrossabilityLimits& limits);
  };
  static std::uint16_t evaluate(const HeightGrid& heights, CellIndex c, const Rules& rules);

 private:
  // Follows the height grid's window if it scrolled, marking the cells whose baselines
  // reached the rows or columns that scrolled out.
  void follow(const HeightGrid& heights);
  // Marks the blocks [bx0, bx1] x [by0, by1] (block indices) for refresh, once each.
  void mark_blocks(std::int32_t bx0, std::int32_t bx1, std::int32_t by0, std::int32_t by1);
  // Evaluates the cells [lo, lo + (width, height)) of the window together.
  void store_rectangle(const HeightGrid& heights, CellIndex lo, int width, int height);

  GridWindow window_;
  CrossabilityLimits limits_;
  Rules rules_;
  std::vector<std::uint16_t> bits_;           // 2 bits per heading
  std::vector<std::int64_t> pending_;         // blocks to re-evaluate
  std::vector<std::uint8_t> pending_slot_;    // per wrapped block slot: marked and pending
  std::vector<std::uint16_t> rectangle_;      // scratch of store_rectangle
  std::vector<std::int64_t> changed_blocks_;  // scratch of mark: blocks with a changed cell
  std::vector<std::uint8_t> changed_slot_;    // their flags, as pending_slot_
};

}  // namespace crossbench::mapping
