#include "mapping/drivability.hpp"

#include <algorithm>
#include <cmath>

namespace crossbench::mapping {

namespace {
// Max minus min over a square window of half-width `r` cells, by a row pass and a column
// pass over window positions; NaN where the window holds an unknown cell.
std::vector<float> height_range(const HeightGrid& g, int r) {
  const int n = g.window.cells();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::vector<float> lo(g.window.cell_count()), hi(g.window.cell_count());
  const auto at = [&](int i, int j) { return g.window.index(g.window.at(i, j)); };
  std::vector<float> row_lo(n * n), row_hi(n * n);
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      float a = std::numeric_limits<float>::infinity(), b = -a;
      for (int k = std::max(0, i - r); k <= std::min(n - 1, i + r); ++k) {
        const std::size_t s = at(k, j);
        const float h = g.state[s] == HeightState::kUnknown ? nan : g.height[s];
        if (std::isnan(h)) {
          a = b = nan;
          break;
        }
        a = std::min(a, h);
        b = std::max(b, h);
      }
      row_lo[j * n + i] = a;
      row_hi[j * n + i] = b;
    }
  }
  std::vector<float> range(g.window.cell_count(), nan);
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      float a = std::numeric_limits<float>::infinity(), b = -a;
      bool unknown = false;
      for (int k = std::max(0, j - r); k <= std::min(n - 1, j + r) && !unknown; ++k) {
        const float ka = row_lo[k * n + i], kb = row_hi[k * n + i];
        unknown = std::isnan(ka);
        a = std::min(a, ka);
        b = std::max(b, kb);
      }
      range[at(i, j)] = unknown ? nan : b - a;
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
