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
  // Pool: every known fine cell raises the coarse cell it falls in. Which coarse column (row)
  // a fine column (row) falls in depends on that column (row) alone: found once, not per cell.
  const auto coarse_of = [&](bool column) {
    std::vector<int> to(fw.cells(), -1);
    for (int i = 0; i < fw.cells(); ++i) {
      const Eigen::Vector2d p = fw.centre_of(column ? fw.at(i, 0) : fw.at(0, i));
      const mapping::CellIndex c = cw.cell_of(p.x(), p.y());
      const int k = column ? c.x - cw.origin().x : c.y - cw.origin().y;
      if (k >= 0 && k < cells) to[i] = k;
    }
    return to;
  };
  const std::vector<int> coarse_column = coarse_of(true), coarse_row = coarse_of(false);
  // The coarse cell's storage index, split as index() is: row base plus column.
  std::vector<std::size_t> row_base(fw.cells()), column(fw.cells());
  for (int i = 0; i < fw.cells(); ++i) {
    if (coarse_row[i] >= 0)
      row_base[i] = static_cast<std::size_t>(cw.storage_row(coarse_row[i])) * cells;
    if (coarse_column[i] >= 0)
      column[i] = static_cast<std::size_t>(cw.storage_column(coarse_column[i]));
  }
  // Raw pointers: through the vectors, every store to a state (a byte) would make the
  // compiler reload every vector's data pointer.
  const mapping::HeightState* const fine_state = fine.state.data();
  const float* const fine_height = fine.height.data();
  mapping::HeightState* const pooled_state = pooled.state.data();
  float* const pooled_height = pooled.height.data();
  const int* const to_row = coarse_row.data();
  const int* const to_column = coarse_column.data();
  fw.for_each_position([&](int i, int j, std::size_t fi) {
    // Only what was seen: an occluded cell's estimate is a bound (the lowest beam over it)
    // or a guess, and planning on it walls off every shadow; the unknown policy decides.
    if (to_row[j] < 0 || to_column[i] < 0) return;
    if (fine_state[fi] != mapping::HeightState::kKnown) return;
    const std::size_t ci = row_base[j] + column[i];
    if (pooled_state[ci] != mapping::HeightState::kKnown || fine_height[fi] > pooled_height[ci])
      pooled_height[ci] = fine_height[fi];
    pooled_state[ci] = mapping::HeightState::kKnown;  // seen beats guessed
  });
  // Fill: unknown cells take the mean of the known cells within the radius. On a dense copy
  // with a margin of the radius; a summed count of known cells skips, in one look, the many
  // cells with none in reach.
  mapping::HeightGrid filled = pooled;
  // The 1e-9: 0.3 / 0.1 is 2.9999999999999996 in floating point, and 0.3 m means three cells.
  const int r = static_cast<int>(std::floor(config.fill_radius_m / res + 1e-9));
  const int dense = cells + 2 * r;
  std::vector<float> height(static_cast<std::size_t>(dense) * dense, 0.f);
  std::vector<std::int32_t> known_sum(static_cast<std::size_t>(dense + 1) * (dense + 1), 0);
  std::vector<std::uint8_t> known(static_cast<std::size_t>(dense) * dense, 0);
  cw.for_each_position([&](int i, int j, std::size_t k) {
    if (pooled.state[k] == mapping::HeightState::kUnknown) return;
    const std::size_t d = static_cast<std::size_t>(j + r) * dense + (i + r);
    known[d] = 1;
    height[d] = pooled.height[k];
  });
  const auto sum_at = [&](int i, int j) -> std::int32_t& {
    return known_sum[static_cast<std::size_t>(j) * (dense + 1) + i];
  };
  for (int j = 0; j < dense; ++j) {
    for (int i = 0; i < dense; ++i) {
      sum_at(i + 1, j + 1) = known[static_cast<std::size_t>(j) * dense + i] + sum_at(i, j + 1) +
                             sum_at(i + 1, j) - sum_at(i, j);
    }
  }
  std::vector<std::ptrdiff_t> disc;  // in the order the sum runs: rows up, then columns
  for (int dy = -r; dy <= r; ++dy) {
    for (int dx = -r; dx <= r; ++dx) {
      if (dx * dx + dy * dy <= r * r) disc.push_back(static_cast<std::ptrdiff_t>(dy) * dense + dx);
    }
  }
  cw.for_each_position([&](int i, int j, std::size_t k) {
    if (pooled.state[k] != mapping::HeightState::kUnknown) return;
    // Dense cell (i + r, j + r); its square of half-width r spans dense i .. i + 2r.
    if (sum_at(i + 2 * r + 1, j + 2 * r + 1) - sum_at(i, j + 2 * r + 1) - sum_at(i + 2 * r + 1, j) +
            sum_at(i, j) ==
        0) {
      return;
    }
    const std::ptrdiff_t d = static_cast<std::ptrdiff_t>(j + r) * dense + (i + r);
    double sum = 0.0;
    int n = 0;
    // Without a branch: an unknown dense cell's height is 0, and adding +0.0 to the sum
    // (which starts at +0.0) changes nothing.
    for (const std::ptrdiff_t o : disc) {
      sum += height[d + o];
      n += known[d + o];
    }
    if (n == 0) return;
    filled.height[k] = static_cast<float>(sum / n);
    filled.state[k] = mapping::HeightState::kOccluded;  // estimated, not seen
  });
  return filled;
}

}  // namespace crossbench::navigation
