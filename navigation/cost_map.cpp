#include "navigation/cost_map.hpp"

#include <cmath>

namespace crossbench::navigation {

void CostMap::inflate(double radius_m) {
  const int r = static_cast<int>(std::ceil(radius_m / window_.resolution()));
  std::vector<std::uint8_t> lethal(cost_.size(), 0);
  for (std::size_t i = 0; i < cost_.size(); ++i) lethal[i] = std::isinf(cost_[i]);
  const double r2 = (radius_m / window_.resolution()) * (radius_m / window_.resolution());
  for (int j = 0; j < window_.cells(); ++j) {
    for (int i = 0; i < window_.cells(); ++i) {
      const mapping::CellIndex c = window_.at(i, j);
      if (!lethal[window_.index(c)]) continue;
      for (int dy = -r; dy <= r; ++dy) {
        for (int dx = -r; dx <= r; ++dx) {
          if (dx * dx + dy * dy > r2) continue;
          const mapping::CellIndex q{c.x + dx, c.y + dy};
          if (window_.contains(q)) cost_[window_.index(q)] = kLethal;
        }
      }
    }
  }
}

void CostMap::add_caution(double radius_m, float cost) {
  if (radius_m <= 0.0 || cost <= 0.f) return;
  const double res = window_.resolution();
  const int r = static_cast<int>(std::ceil(radius_m / res));
  std::vector<float> extra(cost_.size(), 0.f);
  const auto lethal_inside = [&](mapping::CellIndex c) {
    for (const auto& d : {mapping::CellIndex{1, 0}, mapping::CellIndex{-1, 0},
                          mapping::CellIndex{0, 1}, mapping::CellIndex{0, -1}}) {
      const mapping::CellIndex q{c.x + d.x, c.y + d.y};
      if (window_.contains(q) && !std::isinf(cost_[window_.index(q)])) return false;
    }
    return true;
  };
  // The extra cost at each offset within the radius, once.
  struct Offset {
    int dx, dy;
    float extra;
  };
  std::vector<Offset> kernel;
  for (int dy = -r; dy <= r; ++dy) {
    for (int dx = -r; dx <= r; ++dx) {
      const double d = std::sqrt(double(dx * dx + dy * dy)) * res;
      if (d < radius_m) kernel.push_back({dx, dy, static_cast<float>(cost * (1.0 - d / radius_m))});
    }
  }
  for (int j = 0; j < window_.cells(); ++j) {
    for (int i = 0; i < window_.cells(); ++i) {
      const mapping::CellIndex c = window_.at(i, j);
      const std::size_t k = window_.index(c);
      if (!std::isinf(cost_[k]) && headings_[k] == 0xFF) continue;
      // Inside a lethal blob: the nearest lethal cell to any free cell is on the blob's
      // border (a step from an inner one towards it stays lethal), so inner ones add nothing.
      if (std::isinf(cost_[k]) && lethal_inside(c)) continue;
      for (const Offset& o : kernel) {
        const mapping::CellIndex q{c.x + o.dx, c.y + o.dy};
        if (!window_.contains(q)) continue;
        float& e = extra[window_.index(q)];
        e = std::max(e, o.extra);
      }
    }
  }
  for (std::size_t k = 0; k < cost_.size(); ++k) cost_[k] += extra[k];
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
      for (int h = 0; h < mapping::kHeadings && config.use_crossability; ++h) {
        const mapping::Crossing x = crossability.at(c, h);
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
