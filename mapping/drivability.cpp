#include "mapping/drivability.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

namespace crossbench::mapping {

namespace {
// Max minus min over a square window of half-width `r` cells (clipped at the grid's edges),
// by a row pass and a column pass over window positions; NaN where the window holds an
// unknown cell. Each pass doubles runs over contiguous memory, in place (the padding
// neutral: +inf for the min, -inf for the max, seen for the unknown flag).
std::vector<float> height_range(const HeightGrid& g, int r) {
  const int n = g.window.cells();
  const int padded = n + 2 * r;
  const float inf = std::numeric_limits<float>::infinity();
  // Padded rows and columns: (n + 2r) x (n + 2r), row-major, the grid at (r, r).
  const std::size_t cells = static_cast<std::size_t>(padded) * padded;
  std::vector<float> lo(cells, inf), hi(cells, -inf);
  std::vector<std::uint8_t> unknown(cells, 0);
  g.window.for_each_position([&](int i, int j, std::size_t s) {
    const std::size_t d = static_cast<std::size_t>(j + r) * padded + (i + r);
    if (g.state[s] == HeightState::kUnknown) {
      unknown[d] = 1;
    } else {
      lo[d] = hi[d] = g.height[s];
    }
  });
  // In place: v[x] becomes the combination of v[x + k * step], k = 0..2r, by doubling runs
  // (min, max and or allow overlapping runs); entries whose run would leave the padded grid
  // are left partial, and none of them is read.
  const auto pass = [&](std::ptrdiff_t step) {
    const std::ptrdiff_t total = static_cast<std::ptrdiff_t>(cells);
    const auto combine = [&](std::ptrdiff_t offset) {
      for (std::ptrdiff_t x = 0; x + offset < total; ++x) {
        lo[x] = std::min(lo[x], lo[x + offset]);
        hi[x] = std::max(hi[x], hi[x + offset]);
        unknown[x] |= unknown[x + offset];
      }
    };
    const int length = 2 * r + 1;
    int have = 1;
    while (2 * have <= length) {
      combine(have * step);
      have *= 2;
    }
    if (have < length) combine((length - have) * step);
  };
  pass(1);       // rows: x now stands for the window starting at x
  pass(padded);  // columns: the square whose lower-left corner is x
  std::vector<float> range(g.window.cell_count());
  const float nan = std::numeric_limits<float>::quiet_NaN();
  g.window.for_each_position([&](int i, int j, std::size_t s) {
    const std::size_t d = static_cast<std::size_t>(j) * padded + i;  // centre (i + r, j + r)
    range[s] = unknown[d] ? nan : hi[d] - lo[d];
  });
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
