#include "navigation/cost_map.hpp"

#include <algorithm>
#include <cmath>
#include <span>
#include <stdexcept>

namespace crossbench::navigation {

namespace {
// Bits 0, 2, ..., 14 of `pairs` (one per heading) as bits 0..7.
std::uint8_t gather_pair_bits(std::uint32_t pairs) {
  pairs = (pairs | (pairs >> 1)) & 0x3333u;
  pairs = (pairs | (pairs >> 2)) & 0x0F0Fu;
  pairs = (pairs | (pairs >> 4)) & 0x00FFu;
  return static_cast<std::uint8_t>(pairs);
}

// Whether two windows cover the same cells in the same storage order, so that one storage
// index serves both.
bool same_storage(const mapping::GridWindow& a, const mapping::GridWindow& b) {
  return a.cells() == b.cells() && a.origin() == b.origin() &&
         a.index(b.origin()) == b.index(b.origin());
}

// Squared distance, in cells, from every cell of an n x n grid (row-major window positions)
// to the nearest source cell; exact up to `reach` cells along either axis, and beyond that
// more than reach^2, which every caller treats as far. Per column the distance to the
// nearest source in it (capped at reach + 1), then per row the least dx^2 + dy^2 over the
// columns within reach, offset by offset over contiguous rows. It replaces painting a disc
// around every source. T holds up to (reach + 1)^2 + reach^2: 16 bits up to kNarrowReach,
// where the row passes run twice as many lanes as with 32 bits.
constexpr int kNarrowReach = 127;
template <class T>
std::vector<T> squared_distances(const std::vector<std::uint8_t>& source, int n, int reach) {
  const int far = reach + 1;
  const int padded = n + 2 * reach;
  std::vector<T> column(static_cast<std::size_t>(n) * padded, static_cast<T>(far * far));
  // Up the rows and back down, every column at once (contiguous, vectorized): `last` holds
  // each column's nearest source row so far.
  std::vector<std::int32_t> last(static_cast<std::size_t>(n), -far);
  for (int j = 0; j < n; ++j) {
    const std::uint8_t* from = source.data() + static_cast<std::size_t>(j) * n;
    T* to = column.data() + static_cast<std::size_t>(j) * padded + reach;
    for (int i = 0; i < n; ++i) {
      last[i] = from[i] ? j : last[i];  // a store either way: GCC vectorizes it
      const int d = std::min(far, j - last[i]);
      to[i] = static_cast<T>(d * d);
    }
  }
  std::fill(last.begin(), last.end(), n - 1 + far);
  for (int j = n - 1; j >= 0; --j) {
    const std::uint8_t* from = source.data() + static_cast<std::size_t>(j) * n;
    T* to = column.data() + static_cast<std::size_t>(j) * padded + reach;
    for (int i = 0; i < n; ++i) {
      last[i] = from[i] ? j : last[i];  // a store either way: GCC vectorizes it
      const int d = std::min(far, last[i] - j);
      to[i] = std::min(to[i], static_cast<T>(d * d));
    }
  }
  std::vector<T> distance(source.size());
  for (int j = 0; j < n; ++j) {
    const T* row = column.data() + static_cast<std::size_t>(j) * padded + reach;
    T* out = distance.data() + static_cast<std::size_t>(j) * n;
    for (int i = 0; i < n; ++i) out[i] = row[i];
    for (int k = 1; k <= reach; ++k) {
      const T k2 = static_cast<T>(k * k);
      for (int i = 0; i < n; ++i)
        out[i] = std::min(out[i], static_cast<T>(k2 + std::min(row[i - k], row[i + k])));
    }
  }
  return distance;
}

// f(squared_distances(...)) in the narrowest type that holds them.
template <class F>
void with_squared_distances(const std::vector<std::uint8_t>& source, int n, int reach, F&& f) {
  if (reach <= kNarrowReach) {
    f(squared_distances<std::int16_t>(source, n, reach));
  } else {
    f(squared_distances<std::int32_t>(source, n, reach));
  }
}
}  // namespace

void CostMap::set_lethal_disc(const Eigen::Vector2d& centre, double radius_m) {
  const mapping::CellIndex lo = window_.cell_of(centre.x() - radius_m, centre.y() - radius_m);
  const mapping::CellIndex hi = window_.cell_of(centre.x() + radius_m, centre.y() + radius_m);
  for (std::int32_t y = lo.y; y <= hi.y; ++y) {
    for (std::int32_t x = lo.x; x <= hi.x; ++x) {
      const mapping::CellIndex c{x, y};
      if (!window_.contains(c) || (window_.centre_of(c) - centre).norm() > radius_m) continue;
      set(c, kLethal, 0);
    }
  }
}

void CostMap::keep_inside(const Eigen::Vector2d& min, const Eigen::Vector2d& max) {
  const int last = window_.cells() - 1;
  const Eigen::Vector2d lo = window_.centre_of(window_.at(0, 0));
  const Eigen::Vector2d hi = window_.centre_of(window_.at(last, last));
  if ((lo.array() >= min.array()).all() && (hi.array() <= max.array()).all()) return;
  window_.for_each_position([&](int i, int j, std::size_t k) {
    const Eigen::Vector2d p = window_.centre_of(window_.at(i, j));
    if (p.x() < min.x() || p.x() > max.x() || p.y() < min.y() || p.y() > max.y())
      set_stored(k, kLethal, 0);
  });
}

void CostMap::inflate(double radius_m) {
  const int n = window_.cells();
  const int r = static_cast<int>(std::ceil(radius_m / window_.resolution()));
  const double r2 = (radius_m / window_.resolution()) * (radius_m / window_.resolution());
  std::vector<std::uint8_t> lethal(cost_.size(), 0);
  window_.for_each_position([&](int i, int j, std::size_t s) {
    lethal[static_cast<std::size_t>(j) * n + i] = std::isinf(cost_[s]);
  });
  with_squared_distances(lethal, n, r, [&](const auto& d2) {
    window_.for_each_position([&](int i, int j, std::size_t s) {
      if (d2[static_cast<std::size_t>(j) * n + i] <= r2) cost_[s] = kLethal;
    });
  });
}

void CostMap::add_caution(double radius_m, float cost) {
  if (radius_m <= 0.0 || cost <= 0.f) return;
  const int n = window_.cells();
  const double res = window_.resolution();
  const int r = static_cast<int>(std::ceil(radius_m / res));
  // Hazards: lethal cells and cells that some heading may not enter. The extra cost falls
  // with the distance to the nearest one; the largest of the hazards' extras is the nearest's.
  std::vector<std::uint8_t> hazard(cost_.size(), 0);
  window_.for_each_position([&](int i, int j, std::size_t s) {
    hazard[static_cast<std::size_t>(j) * n + i] = std::isinf(cost_[s]) || headings_[s] != 0xFF;
  });
  // The extra for each squared distance in cells that can occur (up to 2 (r + 1)^2), once.
  std::vector<float> extra(static_cast<std::size_t>(2 * (r + 1) * (r + 1) + 1), 0.f);
  for (std::size_t q = 0; q < extra.size(); ++q) {
    const double d = std::sqrt(double(q)) * res;
    if (d < radius_m) extra[q] = static_cast<float>(cost * (1.0 - d / radius_m));
  }
  with_squared_distances(hazard, n, r, [&](const auto& d2) {
    window_.for_each_position([&](int i, int j, std::size_t s) {
      const auto q = static_cast<std::size_t>(d2[static_cast<std::size_t>(j) * n + i]);
      if (q < extra.size()) cost_[s] += extra[q];
    });
  });
}

void CostMap::set_step_free(const mapping::CrossabilityMap& steps) {
  if (!same_storage(steps.window(), window_))
    throw std::invalid_argument("CostMap::set_step_free: crossability on another window");
  const std::span<const std::uint16_t> bits = steps.stored_bits();
  step_free_.resize(bits.size());
  for (std::size_t k = 0; k < bits.size(); ++k) {
    // Blocked is 10 in a heading's pair of bits: free is every other pair.
    const std::uint32_t low = bits[k] & 0x5555u, high = (bits[k] >> 1) & 0x5555u;
    step_free_[k] = static_cast<std::uint8_t>(~gather_pair_bits(high & ~low));
  }
}

mapping::CrossabilityLimits steps_only(mapping::CrossabilityLimits limits) {
  constexpr double kOutOfTheWay = 89.0 * std::numbers::pi / 180.0;
  limits.climb_rad = limits.descent_rad = limits.roll_rad = kOutOfTheWay;
  return limits;
}

CostMap build_cost_map(const mapping::HeightGrid& heights,
                       const mapping::CrossabilityMap& crossability, const CostMapConfig& config) {
  CostMap map(heights.window);
  const std::vector<float> drivability = mapping::drivability_cost(heights, config.drivability);
  const mapping::GridWindow& w = heights.window;
  // Cell by cell in storage order: the three grids share the window, so one index.
  if (!same_storage(crossability.window(), w))
    throw std::invalid_argument("build_cost_map: crossability on another window than the heights");
  const std::span<const std::uint16_t> bits = crossability.stored_bits();
  const bool optimistic = config.unknown == UnknownPolicy::kOptimistic;
  // A step the small scale calls lethal may still be driven down: crossability says which
  // way; the cost only says it is rough.
  const float sum_weights =
      static_cast<float>(config.drivability.small.weight + config.drivability.large.weight);
  const float unknown_cell_cost = optimistic ? config.unknown_cost : kLethal;
  for (std::size_t k = 0; k < w.cell_count(); ++k) {
    // Two bits per heading: traversable is 01, unknown 00. Each heading's pair folded to one
    // bit, then the eight bits gathered into a byte.
    std::uint8_t allowed = 0xFF, unknown = 0;
    if (config.use_crossability) {
      const std::uint32_t low = bits[k] & 0x5555u, high = (bits[k] >> 1) & 0x5555u;
      const std::uint8_t traversable = gather_pair_bits(low & ~high);
      unknown = gather_pair_bits(~(low | high) & 0x5555u);
      allowed = optimistic ? traversable | unknown : traversable;
    }
    const bool cell_unknown =
        heights.state[k] == mapping::HeightState::kUnknown || std::isnan(drivability[k]);
    // Chosen, not branched to: the loop stays one straight line.
    const float known_cost = std::isinf(drivability[k]) ? sum_weights : drivability[k];
    const float cost = cell_unknown || unknown == 0xFF ? unknown_cell_cost
                       : allowed == 0                  ? kLethal
                                                       : known_cost;
    map.set_stored(k, cost, allowed);
  }
  map.inflate(config.inflation_radius_m);
  map.add_caution(config.caution_radius_m, config.caution_cost);
  return map;
}

}  // namespace crossbench::navigation
