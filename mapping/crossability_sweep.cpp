#include "mapping/crossability_sweep.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace crossbench::mapping {

namespace {
float median3(float p, float q, float r) {
  return std::max(std::min(p, q), std::min(std::max(p, q), r));
}

// In place, v[i] becomes the combination (max, or) of v[i + t * stride], t = 0..length-1, by
// doubling runs: log2(length) passes over contiguous memory, which the compiler vectorizes,
// instead of `length` scattered reads per cell. The last entries, whose run would leave the
// array, are left partial; callers read only cells whose runs stay inside.
template <class T, class Op>
void combine_runs(std::vector<T>& v, std::ptrdiff_t stride, int length, Op op) {
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(v.size());
  T* x = v.data();
  int have = 1;
  const auto pass = [&](std::ptrdiff_t offset) {
    for (std::ptrdiff_t i = 0; i + offset < n; ++i) x[i] = op(x[i], x[i + offset]);
  };
  while (2 * have <= length) {
    pass(have * stride);
    have *= 2;
  }
  if (have < length) pass((length - have) * stride);  // overlapping runs: max and or allow it
}

const auto kMax = [](float a, float b) { return std::max(a, b); };
const auto kOr = [](std::uint8_t a, std::uint8_t b) { return static_cast<std::uint8_t>(a | b); };
// Scratch arrays of one band, kept between bands.
struct Scratch {
  // In float, as the heights are and as CrossabilityMap::evaluate computes: the same bits.
  std::vector<float> h, median, rise, drop, tail_rise, tail_drop;
  std::vector<std::uint8_t> unknown, along_unknown, across_unknown;
};

// The rows [lo.y, lo.y + height) of the rectangle, into out (rows of `width`).
void evaluate_band(const HeightGrid& heights, const CrossabilityMap::Rules& rules, CellIndex lo,
                   int width, int height, std::uint16_t* out, Scratch& scratch) {
  // A dense copy of the rectangle and a margin that every profile of its cells stays in, so
  // that a profile is a run of constant stride: no window test, wrap or index per sample.
  const int margin = rules.reach + 1;
  const int dw = width + 2 * margin, dh = height + 2 * margin;
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(dw) * dh;
  std::vector<float>& h = scratch.h;
  std::vector<std::uint8_t>& unknown = scratch.unknown;
  h.assign(n, 0.f);
  unknown.assign(n, 1);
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
  for (int a = 0; a < 4; ++a) {
    stride[a] =
        kAxisStep[a][0] + static_cast<std::ptrdiff_t>(kAxisStep[a][1]) * dw;  // all positive
  }
  const auto centre_of = [&](int i, int j) {
    return static_cast<std::ptrdiff_t>(j + margin) * dw + (i + margin);
  };
  std::vector<float>&median = scratch.median, &rise = scratch.rise, &drop = scratch.drop;
  std::vector<float>&tail_rise = scratch.tail_rise, &tail_drop = scratch.tail_drop;
  std::vector<std::uint8_t>&along_unknown = scratch.along_unknown,
  &across_unknown = scratch.across_unknown;
  for (auto* v : {&median, &rise, &drop, &tail_rise, &tail_drop}) v->resize(n);
  for (int a = 0; a < 4; ++a) {
    const int na = rules.along[a], nc = rules.across[a], window = rules.window[a];
    const int dx = kAxisStep[a][0], dy = kAxisStep[a][1];
    const std::ptrdiff_t s = stride[a];
    const std::ptrdiff_t perp = -dy + static_cast<std::ptrdiff_t>(dx) * dw;  // (-dy, dx)
    // along_unknown[c - (na + 1) s]: an unknown cell among c - (na + 1) s .. c + (na + 1) s;
    // across_unknown the same across the axis, whose stride is |perp|.
    along_unknown = unknown;
    combine_runs(along_unknown, s, 2 * na + 3, kOr);
    across_unknown = unknown;
    combine_runs(across_unknown, stride[(a + 2) % 4], 2 * nc + 3, kOr);
    // The profile centred on c has 3-medians at c + k s, k = -na..na, and its rise is the
    // largest median[m] - median[k] over k < m <= k + window, both in that range (its drop
    // the same, reversed). Starts k <= na - window have their whole window inside: the
    // largest rise from each start (rise[]), combined over the 2 na - window + 1 such starts.
    // The later starts' pairs all lie within the profile's last `tail` medians, a run
    // shorter than the window, whose every pair counts (tail_rise[]).
    for (std::ptrdiff_t i = s; i + s < n; ++i) median[i] = median3(h[i - s], h[i], h[i + s]);
    const int starts = 2 * na - window + 1;
    const int tail = std::min(window, 2 * na + 1);
    // The first offset assigns, the later ones take the max: no -inf fill of whole arrays
    // first (which was a tenth of the time). Entries the first pass leaves alone (the last
    // ones, whose runs would leave the array) feed no cell that is read.
    const float none = -std::numeric_limits<float>::infinity();
    if (starts > 0 && window > 0) {
      for (int m = 1; m <= window; ++m) {
        const std::ptrdiff_t off = m * s;
        if (m == 1) {
          for (std::ptrdiff_t i = 0; i + off < n; ++i) {
            rise[i] = median[i + off] - median[i];
            drop[i] = median[i] - median[i + off];
          }
          continue;
        }
        for (std::ptrdiff_t i = 0; i + off < n; ++i) {
          rise[i] = std::max(rise[i], median[i + off] - median[i]);
          drop[i] = std::max(drop[i], median[i] - median[i + off]);
        }
      }
      combine_runs(rise, s, starts, kMax);
      combine_runs(drop, s, starts, kMax);
    } else {
      std::fill(rise.begin(), rise.end(), none);
      std::fill(drop.begin(), drop.end(), none);
    }
    if (tail < 2) {
      std::fill(tail_rise.begin(), tail_rise.end(), none);
      std::fill(tail_drop.begin(), tail_drop.end(), none);
    }
    for (int k = 0; k + 1 < tail; ++k) {
      for (int m = k + 1; m < tail; ++m) {
        const std::ptrdiff_t from = k * s, to = m * s;
        if (k == 0 && m == 1) {
          for (std::ptrdiff_t i = 0; i + to < n; ++i) {
            tail_rise[i] = median[i + to] - median[i + from];
            tail_drop[i] = median[i + from] - median[i + to];
          }
          continue;
        }
        for (std::ptrdiff_t i = 0; i + to < n; ++i) {
          tail_rise[i] = std::max(tail_rise[i], median[i + to] - median[i + from]);
          tail_drop[i] = std::max(tail_drop[i], median[i + from] - median[i + to]);
        }
      }
    }
    const std::ptrdiff_t first_start = -na * s, first_tail = (na - tail + 1) * s;
    const auto profile_rise = [&](std::ptrdiff_t c) {
      return std::max(rise[c + first_start], tail_rise[c + first_tail]);  // rise: -inf if no starts
    };
    const auto profile_drop = [&](std::ptrdiff_t c) {
      return std::max(drop[c + first_start], tail_drop[c + first_tail]);
    };
    const float tan_climb = static_cast<float>(rules.tan_climb);
    const float tan_descent = static_cast<float>(rules.tan_descent);
    const float tan_roll = static_cast<float>(rules.tan_roll);
    const float up_limit = static_cast<float>(rules.step_up);
    const float down_limit = static_cast<float>(rules.step_down);
    const float along_scale = static_cast<float>(rules.along_scale[a]);
    const float across_scale = static_cast<float>(rules.across_scale[a]);
    const std::ptrdiff_t track = nc * perp;
    const std::ptrdiff_t along_first = -(na + 1) * s,
                         across_first = -(nc + 1) * stride[(a + 2) % 4];
    for (int j = 0; j < height; ++j) {
      for (int i = 0; i < width; ++i) {
        const std::ptrdiff_t c = centre_of(i, j);
        // Unknown if a sample of the along, across or either track's profile is.
        if (along_unknown[c + along_first] || across_unknown[c + across_first] ||
            along_unknown[c + track + along_first] || along_unknown[c - track + along_first]) {
          continue;
        }
        // As evaluate(): the mean heights under the two ends over the baseline.
        const auto slope = [&](std::ptrdiff_t d, int half, float scale) {
          return ((h[c + half * d] + h[c + (half - 1) * d] + h[c + (half - 2) * d]) -
                  (h[c - half * d] + h[c - (half - 1) * d] + h[c - (half - 2) * d])) *
                 scale;
        };
        const float along = slope(s, na + 1, along_scale);
        const float across = slope(perp, nc + 1, across_scale);
        const float r =
            std::max({0.f, profile_rise(c), profile_rise(c + track), profile_rise(c - track)});
        const float d =
            std::max({0.f, profile_drop(c), profile_drop(c + track), profile_drop(c - track)});
        const bool rolls = std::abs(across) > tan_roll;
        const bool forward_ok = !rolls && along <= tan_climb && -along <= tan_descent &&
                                r <= up_limit && d <= down_limit;
        const bool backward_ok = !rolls && -along <= tan_climb && along <= tan_descent &&
                                 d <= up_limit && r <= down_limit;
        const auto code = [](bool ok) { return static_cast<std::uint16_t>(ok ? 1 : 2); };
        std::uint16_t& bits = out[static_cast<std::size_t>(j) * width + i];  // zeroed by the caller
        bits |= static_cast<std::uint16_t>(code(forward_ok) << (2 * a));
        bits |= static_cast<std::uint16_t>(code(backward_ok) << (2 * (a + 4)));
      }
    }
  }
}

}  // namespace

void evaluate_rectangle(const HeightGrid& heights, const CrossabilityMap::Rules& rules,
                        CellIndex lo, int width, int height, std::vector<std::uint16_t>& out) {
  out.assign(static_cast<std::size_t>(width) * height, 0);
  if (width <= 0 || height <= 0) return;
  // In bands of rows, so that the scratch arrays stay small however large the rectangle (a
  // 100 m composite at 5 cm would need about 200 MB at once). Measured on planning_bench:
  // bands of 32 or 64 rows run as fast as one band; 16 rows are slower (more margin rows).
  constexpr int kBandRows = 64;
  Scratch scratch;
  for (int y = 0; y < height; y += kBandRows) {
    evaluate_band(heights, rules, CellIndex{lo.x, lo.y + y}, width, std::min(kBandRows, height - y),
                  out.data() + static_cast<std::size_t>(y) * width, scratch);
  }
}

}  // namespace crossbench::mapping
