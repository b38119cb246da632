#include "navigation/planning_grid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "mapping/combine_runs.hpp"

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
  // Coarse column k pools the fine columns [begin[k], end[k]) (window order; the mapping
  // only grows with the column, so they are one run).
  std::vector<int> begin(cells, 0), end(cells, 0);
  for (int i = fw.cells() - 1; i >= 0; --i) {
    if (coarse_column[i] >= 0) begin[coarse_column[i]] = i;
  }
  for (int i = 0; i < fw.cells(); ++i) {
    if (coarse_column[i] >= 0) end[coarse_column[i]] = i + 1;
  }
  // Row by row: the fine row's seen heights (-inf where not seen) in window order, without a
  // branch (vectorized), then each coarse cell's run of them into its highest, in window
  // order, from which the fill's dense copy is taken directly. The pooling itself is bound
  // by reading the fine map (1.2 MB a plan): on the flagship it went from 29 to 25 ms over
  // the run's 35 plans, the fill's preparation from 25 to 5 ms and the fill from 11 to 7.
  constexpr float kNone = -std::numeric_limits<float>::infinity();
  std::vector<float> seen(fw.cells());
  std::vector<float> highest(static_cast<std::size_t>(cells) * cells, kNone);  // window order
  const mapping::HeightState* const fine_state = fine.state.data();
  const float* const fine_height = fine.height.data();
  const int split = fw.cells() - fw.storage_column(0);
  for (int j = 0; j < fw.cells(); ++j) {
    if (coarse_row[j] < 0) continue;
    const std::size_t row = static_cast<std::size_t>(fw.storage_row(j)) * fw.cells();
    const std::size_t first = row + static_cast<std::size_t>(fw.storage_column(0));
    // Only what was seen: an occluded cell's estimate is a bound (the lowest beam over it)
    // or a guess, and planning on it walls off every shadow; the unknown policy decides.
    for (int i = 0; i < split; ++i) {
      const std::size_t fi = first + static_cast<std::size_t>(i);
      const float h = fine_height[fi];  // loaded either way: a select, not a branch
      seen[i] = fine_state[fi] == mapping::HeightState::kKnown ? h : kNone;
    }
    for (int i = split; i < fw.cells(); ++i) {
      const std::size_t fi = row + static_cast<std::size_t>(i - split);
      const float h = fine_height[fi];  // loaded either way: a select, not a branch
      seen[i] = fine_state[fi] == mapping::HeightState::kKnown ? h : kNone;
    }
    float* const top = highest.data() + static_cast<std::size_t>(coarse_row[j]) * cells;
    for (int k = 0; k < cells; ++k) {
      float m = top[k];
      for (int i = begin[k]; i < end[k]; ++i) m = m < seen[i] ? seen[i] : m;
      top[k] = m;
    }
  }
  cw.for_each_position([&](int i, int j, std::size_t k) {
    const float h = highest[static_cast<std::size_t>(j) * cells + i];
    if (h == kNone) return;
    pooled.height[k] = h;
    pooled.state[k] = mapping::HeightState::kKnown;  // seen beats guessed
  });
  // Fill, in place: unknown cells take the mean of the known cells within the radius. On a
  // dense copy with a margin of the radius; a dilation of the known cells skips, in one look,
  // the many cells with none in reach.
  // The 1e-9: 0.3 / 0.1 is 2.9999999999999996 in floating point, and 0.3 m means three cells.
  const int r = static_cast<int>(std::floor(config.fill_radius_m / res + 1e-9));
  const int dense = cells + 2 * r;
  const std::size_t dense_cells = static_cast<std::size_t>(dense) * dense;
  std::vector<float> height(dense_cells, 0.f);
  std::vector<std::uint8_t> known(dense_cells, 0);
  // From the pooled heights in window order, row by row and without a branch.
  for (int j = 0; j < cells; ++j) {
    const float* const from = highest.data() + static_cast<std::size_t>(j) * cells;
    const std::size_t d = static_cast<std::size_t>(j + r) * dense + r;
    for (int i = 0; i < cells; ++i) {
      known[d + i] = from[i] != kNone;
      height[d + i] = from[i] != kNone ? from[i] : 0.f;
    }
  }
  // any_near[x]: a known cell in the square of side 2r + 1 whose lower-left cell is x. By
  // runs doubled along the rows, then the columns (contiguous, vectorized passes); the runs
  // of the last rows and columns leave the array partial, and none of them is read.
  std::vector<std::uint8_t> any_near = known;
  const auto either = [](std::uint8_t a, std::uint8_t b) {
    return static_cast<std::uint8_t>(a | b);
  };
  mapping::combine_runs(any_near, 1, 2 * r + 1, either);
  mapping::combine_runs(any_near, dense, 2 * r + 1, either);
  std::vector<std::ptrdiff_t> disc;  // in the order the sum runs: rows up, then columns
  for (int dy = -r; dy <= r; ++dy) {
    for (int dx = -r; dx <= r; ++dx) {
      if (dx * dx + dy * dy <= r * r) disc.push_back(static_cast<std::ptrdiff_t>(dy) * dense + dx);
    }
  }
  cw.for_each_position([&](int i, int j, std::size_t k) {
    if (pooled.state[k] != mapping::HeightState::kUnknown) return;
    // Dense cell (i + r, j + r); its square of half-width r spans dense i .. i + 2r.
    if (!any_near[static_cast<std::size_t>(j) * dense + i]) return;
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
    pooled.height[k] = static_cast<float>(sum / n);
    pooled.state[k] = mapping::HeightState::kOccluded;  // estimated, not seen
  });
  return pooled;
}

}  // namespace crossbench::navigation
