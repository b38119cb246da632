#include "mapping/crossability.hpp"

#include <algorithm>
#include <cmath>

namespace crossbench::mapping {

namespace {
constexpr int kAxis[4][2] = {{1, 0}, {1, 1}, {0, 1}, {-1, 1}};  // headings 0..3; 4..7 opposite
constexpr int kBlock = 8;                                       // cells per re-evaluation block

struct AxisSamples {
  int along = 1;   // cells either side along the axis
  int across = 1;  // cells either side across it
  double step = 0.05;
};

AxisSamples samples_for(int axis, double resolution, const CrossabilityLimits& limits) {
  AxisSamples s;
  s.step = resolution * ((axis % 2) ? std::sqrt(2.0) : 1.0);
  s.along = std::max(1, static_cast<int>(std::lround(limits.baseline_along_m / 2 / s.step)));
  s.across = std::max(1, static_cast<int>(std::lround(limits.baseline_across_m / 2 / s.step)));
  return s;
}

int reach_cells(double resolution, const CrossabilityLimits& limits) {
  int reach = 0;
  for (int a = 0; a < 4; ++a) {
    const AxisSamples s = samples_for(a, resolution, limits);
    reach = std::max({reach, s.along * std::abs(kAxis[a][0]) + s.along * std::abs(kAxis[a][1]),
                      s.across * std::abs(kAxis[a][0]) + s.across * std::abs(kAxis[a][1])});
  }
  return reach;
}

std::int64_t block_key(std::int32_t bx, std::int32_t by) {
  return (static_cast<std::int64_t>(bx) << 32) | static_cast<std::uint32_t>(by);
}
std::int32_t floor_div(std::int32_t a, std::int32_t b) {
  return a >= 0 ? a / b : -((-a + b - 1) / b);
}
}  // namespace

CrossabilityMap::CrossabilityMap(const GridWindow& window, const CrossabilityLimits& limits)
    : window_(window), limits_(limits), bits_(window.cell_count(), 0) {}

std::uint16_t CrossabilityMap::evaluate(const HeightGrid& heights, CellIndex c,
                                        const CrossabilityLimits& limits) {
  const GridWindow& w = heights.window;
  const auto height = [&](int x, int y, bool& known) {
    const CellIndex q{x, y};
    if (!w.contains(q) || heights.state[w.index(q)] == HeightState::kUnknown) {
      known = false;
      return 0.0;
    }
    return double(heights.height[w.index(q)]);
  };
  const double tan_climb = std::tan(limits.climb_rad), tan_descent = std::tan(limits.descent_rad);
  const double tan_roll = std::tan(limits.roll_rad);
  std::uint16_t bits = 0;
  for (int a = 0; a < 4; ++a) {
    const AxisSamples s = samples_for(a, w.resolution(), limits);
    const int dx = kAxis[a][0], dy = kAxis[a][1];
    bool known = true;
    double rise = 0.0, drop = 0.0;  // along +axis
    double previous = height(c.x - s.along * dx, c.y - s.along * dy, known);
    const double first = previous;
    for (int k = -s.along + 1; k <= s.along && known; ++k) {
      const double h = height(c.x + k * dx, c.y + k * dy, known);
      rise = std::max(rise, h - previous);
      drop = std::max(drop, previous - h);
      previous = h;
    }
    const double left = height(c.x - s.across * dy, c.y + s.across * dx, known);
    const double right = height(c.x + s.across * dy, c.y - s.across * dx, known);
    if (!known) continue;  // both headings of the axis stay unknown
    const double along = (previous - first) / (2 * s.along * s.step);
    const double across = (left - right) / (2 * s.across * s.step);
    const bool rolls = std::abs(across) > tan_roll;
    const bool forward_ok = !rolls && along <= tan_climb && -along <= tan_descent &&
                            rise <= limits.step_up_m && drop <= limits.step_down_m;
    const bool backward_ok = !rolls && -along <= tan_climb && along <= tan_descent &&
                             drop <= limits.step_up_m && rise <= limits.step_down_m;
    const auto code = [](bool ok) { return static_cast<std::uint16_t>(ok ? 1 : 2); };
    bits |= static_cast<std::uint16_t>(code(forward_ok) << (2 * a));
    bits |= static_cast<std::uint16_t>(code(backward_ok) << (2 * (a + 4)));
  }
  return bits;
}

CrossingSummary CrossabilityMap::summary(CellIndex c) const {
  int traversable = 0, blocked = 0;
  for (int k = 0; k < kHeadings; ++k) {
    const Crossing x = at(c, k);
    traversable += x == Crossing::kTraversable;
    blocked += x == Crossing::kBlocked;
  }
  if (traversable == 0 && blocked == 0) return CrossingSummary::kUnknown;
  if (traversable == kHeadings) return CrossingSummary::kAllHeadings;
  return traversable > 0 ? CrossingSummary::kSomeHeadings : CrossingSummary::kNoHeading;
}

void CrossabilityMap::update_all(const HeightGrid& heights) {
  window_.move_origin(heights.window.origin(), [](std::size_t) {});
  for (int j = 0; j < window_.cells(); ++j) {
    for (int i = 0; i < window_.cells(); ++i) {
      const CellIndex c = window_.at(i, j);
      bits_[window_.index(c)] = evaluate(heights, c, limits_);
    }
  }
}

void CrossabilityMap::update(const HeightGrid& heights, std::span<const std::uint32_t> changed) {
  window_.move_origin(heights.window.origin(), [&](std::size_t i) { bits_[i] = 0; });
  const int reach = reach_cells(window_.resolution(), limits_);
  blocks_.clear();
  for (const std::uint32_t s : changed) {
    const CellIndex c = heights.window.cell_at_storage(s);
    for (std::int32_t by = floor_div(c.y - reach, kBlock); by <= floor_div(c.y + reach, kBlock);
         ++by) {
      for (std::int32_t bx = floor_div(c.x - reach, kBlock); bx <= floor_div(c.x + reach, kBlock);
           ++bx) {
        blocks_.push_back(block_key(bx, by));
      }
    }
  }
  std::sort(blocks_.begin(), blocks_.end());
  blocks_.erase(std::unique(blocks_.begin(), blocks_.end()), blocks_.end());
  for (const std::int64_t key : blocks_) {
    const std::int32_t bx = static_cast<std::int32_t>(key >> 32);
    const std::int32_t by = static_cast<std::int32_t>(static_cast<std::uint32_t>(key));
    for (int y = by * kBlock; y < (by + 1) * kBlock; ++y) {
      for (int x = bx * kBlock; x < (bx + 1) * kBlock; ++x) {
        const CellIndex c{x, y};
        if (window_.contains(c)) bits_[window_.index(c)] = evaluate(heights, c, limits_);
      }
    }
  }
}

}  // namespace crossbench::mapping
