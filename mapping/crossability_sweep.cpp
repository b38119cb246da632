#include "mapping/crossability_sweep.hpp"

#include <algorithm>
#include <cmath>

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
  std::vector<float> h, median;
  std::vector<std::vector<float>> rises, drops;  // per pair distance, see evaluate_band
  std::vector<float> along_row, across_row, pitch_row, rise_row, drop_row;
  std::vector<std::uint8_t> unknown, along_unknown, across_unknown, occluded, along_occluded;
};

// What one row's per-cell passes need of an axis (see evaluate_band).
struct RowRules {
  std::ptrdiff_t s = 0, perp = 0, track = 0, along_first = 0;  // strides and offsets
  int na = 0, nc = 0;                                          // half-baselines in cells
  float along_scale = 0, across_scale = 0, half_scale = 0, tan_ramp = 0;
};

// The pitch and roll slopes of a row of `width` centres from hc[0] on, as evaluate()
// computes them, and its pitch line: the ramp's pitch where the centre line and the tracks
// are seen (ao: an occluded cell in the profile starting there), else none. The pointers
// are __restrict so that GCC vectorizes without run-time alias checks (too many otherwise).
void row_slopes(const float* __restrict hc, const std::uint8_t* __restrict ao, RowRules g,
                int width, float* __restrict along, float* __restrict across,
                float* __restrict pitch) {
  const std::ptrdiff_t s = g.s, p = g.perp, first = g.along_first;
  const int m = g.na + 1, mc = g.nc + 1;  // the profiles' half-lengths
  for (int i = 0; i < width; ++i) {
    const float rear_sum = hc[i - m * s] + hc[i - (m - 1) * s] + hc[i - (m - 2) * s];
    const float middle_sum = hc[i - s] + hc[i] + hc[i + s];
    const float front_sum = hc[i + m * s] + hc[i + (m - 1) * s] + hc[i + (m - 2) * s];
    along[i] = (front_sum - rear_sum) * g.along_scale;
    across[i] = ((hc[i + mc * p] + hc[i + (mc - 1) * p] + hc[i + (mc - 2) * p]) -
                 (hc[i - mc * p] + hc[i - (mc - 1) * p] + hc[i - (mc - 2) * p])) *
                g.across_scale;
    const float rear = (middle_sum - rear_sum) * g.half_scale;
    const float front = (front_sum - middle_sum) * g.half_scale;
    const float even = rear * front > 0.f ? (std::abs(rear) < std::abs(front) ? rear : front) : 0.f;
    const int occluded = ao[i + first] | ao[i + g.track + first] | ao[i - g.track + first];
    pitch[i] = (occluded || std::abs(even) <= g.tan_ramp) ? 0.f : even;
  }
}

// out[i] = max(out[i], the largest of r[i] and r[i +- track] (centre line and tracks) plus
// pitch[i] * run); the first call takes 0 for out[i], as evaluate() starts from.
void add_rises(const float* __restrict r, std::ptrdiff_t track, const float* __restrict pitch,
               float run, int width, bool first, float* __restrict out) {
  for (int i = 0; i < width; ++i) {
    const float v = kMax(kMax(r[i], r[i + track]), r[i - track]) + pitch[i] * run;
    out[i] = kMax(first ? 0.f : out[i], v);
  }
}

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
  std::vector<std::uint8_t>& occluded = scratch.occluded;
  h.assign(n, 0.f);
  unknown.assign(n, 1);
  occluded.assign(n, 0);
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
      const HeightState state = stored_state[k + q];
      const bool seen = state != HeightState::kUnknown;
      const float z = stored_height[k + q];  // loaded either way: a select, not a branch
      h[d + q] = seen ? z : 0.f;
      unknown[d + q] = !seen;
      occluded[d + q] = state == HeightState::kOccluded;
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
  std::vector<float>& median = scratch.median;
  std::vector<std::uint8_t>&along_unknown = scratch.along_unknown,
  &across_unknown = scratch.across_unknown, &along_occluded = scratch.along_occluded;
  median.resize(n);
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
    along_occluded = occluded;
    combine_runs(along_occluded, s, 2 * na + 3, kOr);
    // The profile centred on c has 3-medians at c + k s, k = -na..na. Its rise over d cells
    // is the largest median[k + d] - median[k] with both in that range, 2 na - d + 1 starts:
    // per distance d up to the window (rises[d - 1]), the difference from each start,
    // combined over the starts. Per distance, because evaluate() measures each from the
    // robot's pitch line, d cells of it, which the cell's own slope sets.
    for (std::ptrdiff_t i = s; i + s < n; ++i) median[i] = median3(h[i - s], h[i], h[i + s]);
    const int longest = std::min(window, 2 * na);
    if (scratch.rises.size() < static_cast<std::size_t>(longest)) {
      scratch.rises.resize(longest);
      scratch.drops.resize(longest);
    }
    for (int d = 1; d <= longest; ++d) {
      std::vector<float>&rise = scratch.rises[d - 1], &drop = scratch.drops[d - 1];
      rise.resize(n);
      drop.resize(n);
      // Entries this leaves alone (the last ones, whose pairs would leave the array) feed no
      // cell that is read.
      const std::ptrdiff_t off = d * s;
      for (std::ptrdiff_t i = 0; i + off < n; ++i) {
        rise[i] = median[i + off] - median[i];
        drop[i] = median[i] - median[i + off];
      }
      combine_runs(rise, s, 2 * na - d + 1, kMax);
      combine_runs(drop, s, 2 * na - d + 1, kMax);
    }
    const std::ptrdiff_t first_start = -na * s;
    const float tan_climb = static_cast<float>(rules.tan_climb);
    const float tan_descent = static_cast<float>(rules.tan_descent);
    const float tan_roll = static_cast<float>(rules.tan_roll);
    const float tan_ramp = static_cast<float>(rules.tan_ramp);
    const float up_limit = static_cast<float>(rules.step_up);
    const float down_limit = static_cast<float>(rules.step_down);
    const float along_scale = static_cast<float>(rules.along_scale[a]);
    const float across_scale = static_cast<float>(rules.across_scale[a]);
    const float half_scale = static_cast<float>(rules.half_scale[a]);
    const std::ptrdiff_t track = nc * perp;
    const std::ptrdiff_t along_first = -(na + 1) * s,
                         across_first = -(nc + 1) * stride[(a + 2) % 4];
    const int forward_shift = 2 * a, backward_shift = 2 * (a + 4);
    const RowRules row_rules{s,  perp,        track,        along_first, na,
                             nc, along_scale, across_scale, half_scale,  tan_ramp};
    for (auto* v : {&scratch.along_row, &scratch.across_row, &scratch.pitch_row, &scratch.rise_row,
                    &scratch.drop_row})
      v->resize(width);
    float* const along_at = scratch.along_row.data();
    float* const across_at = scratch.across_row.data();
    float* const pitch_at = scratch.pitch_row.data();
    float* const rise_at = scratch.rise_row.data();
    float* const drop_at = scratch.drop_row.data();
    for (int j = 0; j < height; ++j) {
      // One row in passes of constant offsets from its first centre and without a branch,
      // so that GCC vectorizes each: planning_bench's sweep 3.16 -> 1.84 ms (the skip of
      // unknown cells, a branch per cell and a scalar loop, was most of the sweep's time).
      const std::ptrdiff_t c0 = centre_of(0, j);
      row_slopes(h.data() + c0, along_occluded.data() + c0, row_rules, width, along_at, across_at,
                 pitch_at);
      // The rises and drops under the centre line and both tracks, from the pitch line.
      for (int d = 1; d <= longest; ++d) {
        const float run = rules.pitch_run(a, d);
        add_rises(scratch.rises[d - 1].data() + c0 + first_start, track, pitch_at, -run, width,
                  d == 1, rise_at);
        add_rises(scratch.drops[d - 1].data() + c0 + first_start, track, pitch_at, run, width,
                  d == 1, drop_at);
      }
      const std::uint8_t* const au = along_unknown.data() + c0;
      const std::uint8_t* const cu = across_unknown.data() + c0;
      std::uint16_t* const row = out + static_cast<std::size_t>(j) * width;  // zeroed by the caller
      for (int i = 0; i < width; ++i) {
        // Unknown if a sample of the along, across or either track's profile is.
        const int unknown_here = au[i + along_first] | cu[i + across_first] |
                                 au[i + track + along_first] | au[i - track + along_first];
        const float along = along_at[i], r = rise_at[i], d = drop_at[i];
        // In ints, not bools: the compiler turns a chain of bools back into branches.
        const int rolls = std::abs(across_at[i]) > tan_roll;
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
