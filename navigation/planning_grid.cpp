#include "navigation/planning_grid.hpp"

#include <algorithm>
#include <cmath>

namespace crossbench::navigation {

mapping::HeightGrid planning_grid(const mapping::HeightGrid& fine,
                                  const PlanningGridConfig& config) {
  const mapping::GridWindow& fw = fine.window;
  const double res = std::max(config.resolution_m, fw.resolution());
  const int cells = static_cast<int>(std::floor(fw.cells() * fw.resolution() / res));
  const Eigen::Vector2d centre = fw.centre_of(fw.at(fw.cells() / 2, fw.cells() / 2)) -
                                 Eigen::Vector2d::Constant(0.5 * fw.resolution());
  mapping::HeightGrid pooled(mapping::GridWindow(res, cells, centre));
  const mapping::GridWindow& cw = pooled.window;
  // Pool: every known fine cell raises the coarse cell it falls in.
  for (int j = 0; j < fw.cells(); ++j) {
    for (int i = 0; i < fw.cells(); ++i) {
      const mapping::CellIndex f = fw.at(i, j);
      const std::size_t fi = fw.index(f);
      // Only what was seen: an occluded cell's estimate is a bound (the lowest beam over it)
      // or a guess, and planning on it walls off every shadow; the unknown policy decides.
      if (fine.state[fi] != mapping::HeightState::kKnown) continue;
      const Eigen::Vector2d p = fw.centre_of(f);
      const mapping::CellIndex c = cw.cell_of(p.x(), p.y());
      if (!cw.contains(c)) continue;
      const std::size_t ci = cw.index(c);
      if (pooled.state[ci] != mapping::HeightState::kKnown || fine.height[fi] > pooled.height[ci]) {
        pooled.height[ci] = fine.height[fi];
      }
      // Seen beats guessed: a coarse cell is known if any fine cell under it is.
      if (fine.state[fi] == mapping::HeightState::kKnown ||
          pooled.state[ci] == mapping::HeightState::kUnknown) {
        pooled.state[ci] = fine.state[fi];
      }
    }
  }
  // Fill: unknown cells take the mean of the known cells within the radius.
  mapping::HeightGrid filled = pooled;
  const int r = static_cast<int>(std::floor(config.fill_radius_m / res));
  for (int j = 0; j < cells; ++j) {
    for (int i = 0; i < cells; ++i) {
      const mapping::CellIndex c = cw.at(i, j);
      if (pooled.state[cw.index(c)] != mapping::HeightState::kUnknown) continue;
      double sum = 0.0;
      int n = 0;
      for (int dy = -r; dy <= r; ++dy) {
        for (int dx = -r; dx <= r; ++dx) {
          if (dx * dx + dy * dy > r * r) continue;
          const mapping::CellIndex q{c.x + dx, c.y + dy};
          if (pooled.state_at(q) == mapping::HeightState::kUnknown) continue;
          sum += pooled.height[cw.index(q)];
          ++n;
        }
      }
      if (n == 0) continue;
      filled.height[cw.index(c)] = static_cast<float>(sum / n);
      filled.state[cw.index(c)] = mapping::HeightState::kOccluded;  // estimated, not seen
    }
  }
  return filled;
}

}  // namespace crossbench::navigation
