#include "navigation/cost_map.hpp"

#include <algorithm>
#include <cmath>

namespace crossbench::navigation {

namespace {
// Squared distance, in cells, from every cell of an n x n grid (row-major window positions)
// to the nearest source cell; exact up to `reach` cells along either axis, and beyond that
// more than reach^2, which every caller treats as far. Per column the distance to the
// nearest source in it (capped at reach + 1), then per row the least dx^2 + dy^2 over the
// columns within reach, offset by offset over contiguous rows. It replaces painting a disc
// around every source.
std::vector<std::int32_t> squared_distances(const std::vector<std::uint8_t>& source, int n,
                                            int reach) {
  const int far = reach + 1;
  const int padded = n + 2 * reach;
  std::vector<std::int32_t> column(static_cast<std::size_t>(n) * padded, far * far);
  for (int i = 0; i < n; ++i) {
    int last = -far;
    for (int j = 0; j < n; ++j) {
      if (source[static_cast<std::size_t>(j) * n + i]) last = j;
      const int d = std::min(far, j - last);
      column[static_cast<std::size_t>(j) * padded + reach + i] = d * d;
    }
    last = n - 1 + far;
    for (int j = n - 1; j >= 0; --j) {
      if (source[static_cast<std::size_t>(j) * n + i]) last = j;
      const int d = std::min(far, last - j);
      std::int32_t& q = column[static_cast<std::size_t>(j) * padded + reach + i];
      q = std::min(q, d * d);
    }
  }
  std::vector<std::int32_t> distance(source.size());
  for (int j = 0; j < n; ++j) {
    const std::int32_t* row = column.data() + static_cast<std::size_t>(j) * padded + reach;
    std::int32_t* out = distance.data() + static_cast<std::size_t>(j) * n;
    for (int i = 0; i < n; ++i) out[i] = row[i];
    for (int k = 1; k <= reach; ++k) {
      for (int i = 0; i < n; ++i)
        out[i] = std::min(out[i], k * k + std::min(row[i - k], row[i + k]));
    }
  }
  return distance;
}
}  // namespace

void CostMap::inflate(double radius_m) {
  const int n = window_.cells();
  const int r = static_cast<int>(std::ceil(radius_m / window_.resolution()));
  const double r2 = (radius_m / window_.resolution()) * (radius_m / window_.resolution());
  std::vector<std::uint8_t> lethal(cost_.size(), 0);
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      lethal[static_cast<std::size_t>(j) * n + i] =
          std::isinf(cost_[window_.index(window_.at(i, j))]);
    }
  }
  const std::vector<std::int32_t> d2 = squared_distances(lethal, n, r);
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      if (d2[static_cast<std::size_t>(j) * n + i] <= r2)
        cost_[window_.index(window_.at(i, j))] = kLethal;
    }
  }
}

void CostMap::add_caution(double radius_m, float cost) {
  if (radius_m <= 0.0 || cost <= 0.f) return;
  const int n = window_.cells();
  const double res = window_.resolution();
  const int r = static_cast<int>(std::ceil(radius_m / res));
  // Hazards: lethal cells and cells that some heading may not enter. The extra cost falls
  // with the distance to the nearest one; the largest of the hazards' extras is the nearest's.
  std::vector<std::uint8_t> hazard(cost_.size(), 0);
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      const std::size_t k = window_.index(window_.at(i, j));
      hazard[static_cast<std::size_t>(j) * n + i] = std::isinf(cost_[k]) || headings_[k] != 0xFF;
    }
  }
  const std::vector<std::int32_t> d2 = squared_distances(hazard, n, r);
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      const std::int32_t q = d2[static_cast<std::size_t>(j) * n + i];
      const double d = std::sqrt(double(q)) * res;
      if (d < radius_m) {
        cost_[window_.index(window_.at(i, j))] += static_cast<float>(cost * (1.0 - d / radius_m));
      }
    }
  }
}

CostMap build_cost_map(const mapping::HeightGrid& heights,
                       const mapping::CrossabilityMap& crossability, const CostMapConfig& config) {
  CostMap map(heights.window);
  const std::vector<float> drivability = mapping::drivability_cost(heights, config.drivability);
  const mapping::GridWindow& w = heights.window;
  for (int j = 0; j < w.cells(); ++j) {
    for (int i = 0; i < w.cells(); ++i) {
      const mapping::CellIndex c = w.at(i, j);
      const std::size_t k = w.index(c);
      std::uint8_t allowed = config.use_crossability ? 0 : 0xFF;
      int unknown = 0;
      const std::uint16_t bits = crossability.bits_at(c);
      for (int h = 0; h < mapping::kHeadings && config.use_crossability; ++h) {
        const auto x = static_cast<mapping::Crossing>((bits >> (2 * h)) & 3);
        if (x == mapping::Crossing::kTraversable) allowed |= static_cast<std::uint8_t>(1 << h);
        if (x == mapping::Crossing::kUnknown) {
          ++unknown;
          if (config.unknown == UnknownPolicy::kOptimistic)
            allowed |= static_cast<std::uint8_t>(1 << h);
        }
      }
      const bool cell_unknown =
          heights.state[k] == mapping::HeightState::kUnknown || std::isnan(drivability[k]);
      if (cell_unknown || unknown == mapping::kHeadings) {
        map.set(c, config.unknown == UnknownPolicy::kOptimistic ? config.unknown_cost : kLethal,
                allowed);
      } else if (allowed == 0) {
        map.set(c, kLethal, 0);
      } else {
        // A step the small scale calls lethal may still be driven down: crossability says
        // which way; the cost only says it is rough.
        const float sum_weights =
            static_cast<float>(config.drivability.small.weight + config.drivability.large.weight);
        map.set(c, std::isinf(drivability[k]) ? sum_weights : drivability[k], allowed);
      }
    }
  }
  map.inflate(config.inflation_radius_m);
  map.add_caution(config.caution_radius_m, config.caution_cost);
  return map;
}

}  // namespace crossbench::navigation
