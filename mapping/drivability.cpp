#include "mapping/drivability.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

namespace crossbench::mapping {

namespace {
// Max minus min over a square window of half-width `r` cells (clipped at the grid's edges),
// by a row pass and a column pass over window positions; NaN where the window holds an
// unknown cell. Each pass reads padded rows at 2r + 1 offsets over contiguous memory (the
// padding neutral: +inf for the min, -inf for the max, seen for the unknown flag).
std::vector<float> height_range(const HeightGrid& g, int r) {
  const int n = g.window.cells();
  const int padded = n + 2 * r;
  const float inf = std::numeric_limits<float>::infinity();
  // Padded rows and columns: (n + 2r) x (n + 2r), row-major, the grid at (r, r).
  const std::size_t cells = static_cast<std::size_t>(padded) * padded;
  std::vector<float> lo(cells, inf), hi(cells, -inf);
  std::vector<std::uint8_t> unknown(cells, 0);
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      const std::size_t s = g.window.index(g.window.at(i, j));
      const std::size_t d = static_cast<std::size_t>(j + r) * padded + (i + r);
      if (g.state[s] == HeightState::kUnknown) {
        unknown[d] = 1;
      } else {
        lo[d] = hi[d] = g.height[s];
      }
    }
  }
  // One pass: out[x] = combination of in[x + k * step], k = 0..2r, for every x that has
  // them all (the others stay neutral).
  const auto pass = [&](std::ptrdiff_t step) {
    std::vector<float> lo2(cells, inf), hi2(cells, -inf);
    std::vector<std::uint8_t> unknown2(cells, 0);
    const std::ptrdiff_t last = static_cast<std::ptrdiff_t>(cells) - 2 * r * step;
    for (int k = 0; k <= 2 * r; ++k) {
      const std::ptrdiff_t o = k * step;
      for (std::ptrdiff_t x = 0; x < last; ++x) {
        lo2[x] = std::min(lo2[x], lo[x + o]);
        hi2[x] = std::max(hi2[x], hi[x + o]);
        unknown2[x] |= unknown[x + o];
      }
    }
    lo.swap(lo2);
    hi.swap(hi2);
    unknown.swap(unknown2);
  };
  pass(1);       // rows: x now stands for the window starting at x
  pass(padded);  // columns: the square whose lower-left corner is x
  std::vector<float> range(g.window.cell_count());
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      const std::size_t d = static_cast<std::size_t>(j) * padded + i;  // centre (i + r, j + r)
      range[g.window.index(g.window.at(i, j))] = unknown[d] ? nan : hi[d] - lo[d];
    }
  }
  return range;
}
}  // namespace

std::vector<float> drivability_cost(const HeightGrid& heights, const DrivabilityConfig& config) {
  const double res = heights.window.resolution();
  const auto cells = [&](double radius) {
    return std::max(1, static_cast<int>(std::lround(radius / res)));
  };
  const std::vector<float> small = height_range(heights, cells(config.small.radius_m));
  const std::vector<float> large = height_range(heights, cells(config.large.radius_m));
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
