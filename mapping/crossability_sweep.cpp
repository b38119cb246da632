#include "mapping/crossability_sweep.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "mapping/combine_runs.hpp"

namespace crossbench::mapping {

namespace {
float median3(float p, float q, float r) {
  return std::max(std::min(p, q), std::min(std::max(p, q), r));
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
  // Row by row, the part of each row inside the window in its two storage runs (split where
  // the storage wraps), without a branch per cell.
  const int x0 = lo.x - margin - w.origin().x;  // window column of dense column 0
  const int i_begin = std::max(0, -x0), i_end = std::min(dw, w.cells() - x0);
  const int wrap_at = w.cells() - w.storage_column(0);  // the first window column stored at 0
  const HeightState* const stored_state = heights.state.data();
  const float* const stored_height = heights.height.data();
  const auto copy_run = [&](std::size_t d, std::size_t k, int count) {
    for (int q = 0; q < count; ++q) {
      const bool seen = stored_state[k + q] != HeightState::kUnknown;
      const float z = stored_height[k + q];  // loaded either way: a select, not a branch
      h[d + q] = seen ? z : 0.f;
      unknown[d + q] = !seen;
    }
  };
  for (int j = 0; j < dh; ++j) {
    const int y = lo.y - margin + j - w.origin().y;
    if (y < 0 || y >= w.cells() || i_begin >= i_end) continue;
    const std::size_t row = static_cast<std::size_t>(w.storage_row(y)) * w.cells();
    const std::size_t d = static_cast<std::size_t>(j) * dw;
    const int i_wrap = std::clamp(wrap_at - x0, i_begin, i_end);
    copy_run(d + i_begin, row + w.storage_column(x0 + i_begin), i_wrap - i_begin);
    if (i_wrap < i_end) copy_run(d + i_wrap, row + w.storage_column(x0 + i_wrap), i_end - i_wrap);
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
    const int forward_shift = 2 * a, backward_shift = 2 * (a + 4);
    for (int j = 0; j < height; ++j) {
      // One row as runs of constant offset from its first centre and without a branch, so
      // that GCC vectorizes it: planning_bench's sweep 3.16 -> 1.84 ms (the skip of unknown
      // cells, a branch per cell and a scalar loop, was most of the sweep's time).
      const std::ptrdiff_t c0 = centre_of(0, j);
      const float* const hc = h.data() + c0;
      const std::uint8_t* const au = along_unknown.data() + c0;
      const std::uint8_t* const cu = across_unknown.data() + c0;
      const float* const rs = rise.data() + c0 + first_start;
      const float* const rt = tail_rise.data() + c0 + first_tail;
      const float* const ds = drop.data() + c0 + first_start;
      const float* const dt = tail_drop.data() + c0 + first_tail;
      std::uint16_t* const row = out + static_cast<std::size_t>(j) * width;  // zeroed by the caller
      for (int i = 0; i < width; ++i) {
        // Unknown if a sample of the along, across or either track's profile is.
        const int unknown_here = au[i + along_first] | cu[i + across_first] |
                                 au[i + track + along_first] | au[i - track + along_first];
        // As evaluate(): the mean heights under the two ends over the baseline.
        const auto slope = [&](std::ptrdiff_t d, int half, float scale) {
          return ((hc[i + half * d] + hc[i + (half - 1) * d] + hc[i + (half - 2) * d]) -
                  (hc[i - half * d] + hc[i - (half - 1) * d] + hc[i - (half - 2) * d])) *
                 scale;
        };
        const float along = slope(s, na + 1, along_scale);
        const float across = slope(perp, nc + 1, across_scale);
        // rise: -inf where there are no starts. kMax by value: std::max's references kept
        // the loop from being vectorized.
        const float r =
            kMax(kMax(kMax(0.f, kMax(rs[i], rt[i])), kMax(rs[i + track], rt[i + track])),
                 kMax(rs[i - track], rt[i - track]));
        const float d =
            kMax(kMax(kMax(0.f, kMax(ds[i], dt[i])), kMax(ds[i + track], dt[i + track])),
                 kMax(ds[i - track], dt[i - track]));
        // In ints, not bools: the compiler turns a chain of bools back into branches.
        const int rolls = std::abs(across) > tan_roll;
        const int forward_ok = (1 - rolls) & (along <= tan_climb) & (-along <= tan_descent) &
                               (r <= up_limit) & (d <= down_limit);
        const int backward_ok = (1 - rolls) & (-along <= tan_climb) & (along <= tan_descent) &
                                (d <= up_limit) & (r <= down_limit);
        // Traversable 01, blocked 10, unknown 00 (all of a cell with an unknown sample).
        const int bits =
            ((2 - forward_ok) << forward_shift) | ((2 - backward_ok) << backward_shift);
        // A mask, not a select: behind a select GCC sinks the float work into a branch, and
        // float operations (which may trap) cannot be if-converted out of it.
        const int known_mask = (unknown_here != 0) - 1;  // 0 if unknown, all ones if not
        row[i] = static_cast<std::uint16_t>(row[i] | (bits & known_mask));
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
