#include "mapping/crossability_sweep.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace crossbench::mapping {

namespace {
constexpr int kAxis[4][2] = {{1, 0}, {1, 1}, {0, 1}, {-1, 1}};  // as in crossability.cpp

double median3(double p, double q, double r) {
  return std::max(std::min(p, q), std::min(std::max(p, q), r));
}
}  // namespace

void evaluate_rectangle(const HeightGrid& heights, const CrossabilityMap::Rules& rules,
                        CellIndex lo, int width, int height, std::vector<std::uint16_t>& out) {
  out.assign(static_cast<std::size_t>(width) * height, 0);
  if (width <= 0 || height <= 0) return;
  // A dense copy of the rectangle and a margin that every profile of its cells stays in, so
  // that a profile is a run of constant stride: no window test, wrap or index per sample.
  const int margin = rules.reach + 1;
  const int dw = width + 2 * margin, dh = height + 2 * margin;
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(dw) * dh;
  std::vector<double> h(n, 0.0);
  std::vector<std::uint8_t> unknown(n, 1);
  const GridWindow& w = heights.window;
  for (int j = 0; j < dh; ++j) {
    for (int i = 0; i < dw; ++i) {
      const CellIndex c{lo.x - margin + i, lo.y - margin + j};
      if (!w.contains(c)) continue;
      const std::size_t k = w.index(c);
      if (heights.state[k] == HeightState::kUnknown) continue;
      h[static_cast<std::size_t>(j) * dw + i] = heights.height[k];
      unknown[static_cast<std::size_t>(j) * dw + i] = 0;
    }
  }
  std::ptrdiff_t stride[4];
  for (int a = 0; a < 4; ++a)
    stride[a] = kAxis[a][0] + static_cast<std::ptrdiff_t>(kAxis[a][1]) * dw;
  // Unknown cells counted along each axis's lines (every stride is positive): the count over
  // c - n s .. c + n s is a difference of two of them.
  std::vector<std::int32_t> count[4];
  for (int a = 0; a < 4; ++a) {
    count[a].resize(n);
    const std::ptrdiff_t s = stride[a];
    for (std::ptrdiff_t i = 0; i < n; ++i) {
      count[a][i] = unknown[i] + (i >= s ? count[a][i - s] : 0);
    }
  }
  const auto any_unknown = [&](int a, std::ptrdiff_t c, int half) {
    const std::ptrdiff_t s = stride[a];
    return count[a][c + half * s] != count[a][c - (half + 1) * s];
  };
  std::vector<double> median(n, 0.0), rise_from(n, 0.0), drop_from(n, 0.0);
  std::vector<double> rise(n, 0.0), drop(n, 0.0);
  const auto centre_of = [&](int i, int j) {
    return static_cast<std::ptrdiff_t>(j + margin) * dw + (i + margin);
  };
  for (int a = 0; a < 4; ++a) {
    const int na = rules.along[a], nc = rules.across[a], window = rules.window[a];
    const double step = rules.step[a];
    const int dx = kAxis[a][0], dy = kAxis[a][1];
    const std::ptrdiff_t s = stride[a];
    const std::ptrdiff_t perp = -dy + static_cast<std::ptrdiff_t>(dx) * dw;  // (-dy, dx)
    const int across_axis = (a + 2) % 4;                                     // its stride is |perp|
    // The 3-median at every cell, and the largest rise and drop from it to a cell at most
    // `window` further along the axis.
    for (std::ptrdiff_t i = s; i + s < n; ++i) median[i] = median3(h[i - s], h[i], h[i + s]);
    for (std::ptrdiff_t i = s; i + (window + 1) * s < n; ++i) {
      double up = median[i + s] - median[i], down = median[i] - median[i + s];
      for (int m = 2; m <= window; ++m) {
        up = std::max(up, median[i + m * s] - median[i]);
        down = std::max(down, median[i] - median[i + m * s]);
      }
      rise_from[i] = up;
      drop_from[i] = down;
    }
    // The rise and drop over the profile centred on each cell a track or less away from the
    // rectangle: the medians at offsets -na..na, pairs at most `window` apart. Pairs that
    // start `window` or more before the profile's end are whole in rise_from; the last few
    // starts see the profile end before their window does.
    const int whole_last = na - window;  // last start whose window fits
    const int tail_first = std::max(-na, whole_last + 1);
    for (int j = -nc; j < height + nc; ++j) {
      for (int i = -nc; i < width + nc; ++i) {
        const std::ptrdiff_t c = centre_of(i, j);
        double up = -std::numeric_limits<double>::infinity(), down = up;
        for (int k = -na; k <= whole_last; ++k) {
          up = std::max(up, rise_from[c + k * s]);
          down = std::max(down, drop_from[c + k * s]);
        }
        for (int k = tail_first; k < na; ++k) {
          for (int m = k + 1; m <= na; ++m) {
            up = std::max(up, median[c + m * s] - median[c + k * s]);
            down = std::max(down, median[c + k * s] - median[c + m * s]);
          }
        }
        rise[c] = up;
        drop[c] = down;
      }
    }
    const double tan_climb = rules.tan_climb, tan_descent = rules.tan_descent;
    const double tan_roll = rules.tan_roll, up_limit = rules.step_up, down_limit = rules.step_down;
    const std::ptrdiff_t track = nc * perp;
    for (int j = 0; j < height; ++j) {
      for (int i = 0; i < width; ++i) {
        const std::ptrdiff_t c = centre_of(i, j);
        // Unknown if a sample of the along, across or either track's profile is.
        if (any_unknown(a, c, na + 1) || any_unknown(across_axis, c, nc + 1) ||
            any_unknown(a, c + track, na + 1) || any_unknown(a, c - track, na + 1)) {
          continue;
        }
        // As evaluate(): the mean heights under the two ends over the baseline.
        const auto slope = [&](std::ptrdiff_t d, int half) {
          const double high =
              (h[c + half * d] + h[c + (half - 1) * d] + h[c + (half - 2) * d]) / 3.0;
          const double low =
              (h[c - half * d] + h[c - (half - 1) * d] + h[c - (half - 2) * d]) / 3.0;
          return (high - low) / (2 * (half - 1) * step);
        };
        const double along = slope(s, na + 1);
        const double across = slope(perp, nc + 1);
        const double r = std::max({0.0, rise[c], rise[c + track], rise[c - track]});
        const double d = std::max({0.0, drop[c], drop[c + track], drop[c - track]});
        const bool rolls = std::abs(across) > tan_roll;
        const bool forward_ok = !rolls && along <= tan_climb && -along <= tan_descent &&
                                r <= up_limit && d <= down_limit;
        const bool backward_ok = !rolls && -along <= tan_climb && along <= tan_descent &&
                                 d <= up_limit && r <= down_limit;
        const auto code = [](bool ok) { return static_cast<std::uint16_t>(ok ? 1 : 2); };
        std::uint16_t& bits = out[static_cast<std::size_t>(j) * width + i];
        bits |= static_cast<std::uint16_t>(code(forward_ok) << (2 * a));
        bits |= static_cast<std::uint16_t>(code(backward_ok) << (2 * (a + 4)));
      }
    }
  }
}

}  // namespace crossbench::mapping
