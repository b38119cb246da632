#include "mapping/drivability.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <utility>

namespace crossbench::mapping {

namespace {
// Max minus min over the squares of half-widths r_small <= r_large around every cell
// (clipped at the grid's edges), NaN where the square holds an unknown cell; in storage
// order. One padded copy of the grid, then row and column passes that double runs in place
// over contiguous memory (min, max and or allow overlapping runs; the padding is neutral:
// +inf for the min, -inf for the max, seen for the unknown flag). The larger squares grow
// from the smaller ones' runs, so the grid is copied and the first passes run once.
struct HeightRanges {
  std::vector<float> small, large;
};
HeightRanges height_ranges(const HeightGrid& g, int r_small, int r_large) {
  const int n = g.window.cells();
  const int margin = r_large;
  const int padded = n + 2 * margin;
  const float inf = std::numeric_limits<float>::infinity();
  // (n + 2 margin)^2, row-major, the grid at (margin, margin).
  const std::size_t cells = static_cast<std::size_t>(padded) * padded;
  std::vector<float> lo(cells, inf), hi(cells, -inf);
  std::vector<std::uint8_t> unknown(cells, 0);
  g.window.for_each_position([&](int i, int j, std::size_t s) {
    const std::size_t d = static_cast<std::size_t>(j + margin) * padded + (i + margin);
    if (g.state[s] == HeightState::kUnknown) {
      unknown[d] = 1;
    } else {
      lo[d] = hi[d] = g.height[s];
    }
  });
  // v[x] becomes the combination of v[x + k step], k = 0..length-1, from runs of `have`:
  // entries whose run would leave the padded grid are left partial, and none of them is read.
  const auto pass = [&](std::ptrdiff_t step, int have, int length) {
    const std::ptrdiff_t total = static_cast<std::ptrdiff_t>(cells);
    const auto combine = [&](std::ptrdiff_t offset) {
      for (std::ptrdiff_t x = 0; x + offset < total; ++x) {
        lo[x] = std::min(lo[x], lo[x + offset]);
        hi[x] = std::max(hi[x], hi[x + offset]);
        unknown[x] |= unknown[x + offset];
      }
    };
    while (2 * have <= length) {
      combine(have * step);
      have *= 2;
    }
    if (have < length) combine((length - have) * step);
  };
  // The square of half-width r centred on window cell (i, j) starts at padded (i + margin - r,
  // j + margin - r) once both passes ran.
  const auto ranges = [&](int r) {
    std::vector<float> range(g.window.cell_count());
    const float nan = std::numeric_limits<float>::quiet_NaN();
    g.window.for_each_position([&](int i, int j, std::size_t s) {
      const std::size_t d = static_cast<std::size_t>(j + margin - r) * padded + (i + margin - r);
      range[s] = unknown[d] ? nan : hi[d] - lo[d];
    });
    return range;
  };
  const int small = 2 * r_small + 1, large = 2 * r_large + 1;
  HeightRanges out;
  pass(1, 1, small);       // rows: x now stands for the run starting at x
  pass(padded, 1, small);  // columns: the square whose lower-left corner is x
  out.small = ranges(r_small);
  pass(1, small, large);  // the small squares' rows of runs grown to the large width
  pass(padded, small, large);
  out.large = ranges(r_large);
  return out;
}
}  // namespace

std::vector<float> drivability_cost(const HeightGrid& heights, const DrivabilityConfig& config) {
  const double res = heights.window.resolution();
  const auto cells = [&](double radius) {
    return std::max(1, static_cast<int>(std::lround(radius / res)));
  };
  // Both scales from one copy of the grid: the smaller squares' runs grow into the larger.
  const int r_small = cells(config.small.radius_m), r_large = cells(config.large.radius_m);
  HeightRanges ranges =
      height_ranges(heights, std::min(r_small, r_large), std::max(r_small, r_large));
  if (r_small > r_large) std::swap(ranges.small, ranges.large);
  const std::vector<float>& small = ranges.small;
  const std::vector<float>& large = ranges.large;
  std::vector<float> cost(small.size());
  for (std::size_t i = 0; i < cost.size(); ++i) {
    if (std::isnan(small[i])) {
      cost[i] = small[i];
    } else if (small[i] > config.lethal_step_m) {
      cost[i] = kLethalCost;
    } else {
      const double s = std::min(1.0, small[i] / config.small.full_cost_difference_m);
      // Near the edge of the known area the large square may be unknown: the small one speaks.
      const double l =
          std::isnan(large[i]) ? s : std::min(1.0, large[i] / config.large.full_cost_difference_m);
      cost[i] = static_cast<float>(config.small.weight * s + config.large.weight * l);
    }
  }
  return cost;
}

}  // namespace crossbench::mapping
