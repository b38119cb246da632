#include "mapping/crossability.hpp"

#include <algorithm>
#include <cmath>

#include "mapping/crossability_sweep.hpp"

namespace crossbench::mapping {

namespace {
constexpr int kBlock = 4;  // cells per re-evaluation block

std::int64_t block_key(std::int32_t bx, std::int32_t by) {
  return (static_cast<std::int64_t>(bx) << 32) | static_cast<std::uint32_t>(by);
}
std::int32_t floor_div(std::int32_t a, std::int32_t b) {
  return a >= 0 ? a / b : -((-a + b - 1) / b);
}
}  // namespace

CrossabilityMap::Rules::Rules(double resolution, const CrossabilityLimits& limits)
    : tan_climb(std::tan(limits.climb_rad)),
      tan_descent(std::tan(limits.descent_rad)),
      tan_roll(std::tan(limits.roll_rad)),
      tan_ramp(std::tan(limits.ramp_rad)),
      step_up(limits.step_up_m),
      step_down(limits.step_down_m) {
  constexpr int kMaxHalf = 64;  // profiles of up to 2 * 64 + 1 samples
  for (int a = 0; a < 4; ++a) {
    step[a] = resolution * ((a % 2) ? std::sqrt(2.0) : 1.0);
    const auto cells = [&](double m) {
      return std::clamp(static_cast<int>(std::lround(m / step[a])), 1, kMaxHalf - 1);
    };
    along[a] = cells(limits.baseline_along_m / 2);
    across[a] = cells(limits.baseline_across_m / 2);
    window[a] = std::max(2, cells(limits.step_window_m));
    along_scale[a] = 1.0 / (3.0 * 2 * along[a] * step[a]);
    half_scale[a] = 1.0 / (3.0 * along[a] * step[a]);
    across_scale[a] = 1.0 / (3.0 * 2 * across[a] * step[a]);
    // The profiles reach one cell beyond each baseline; the tracks' run a track out.
    reach = std::max(reach, along[a] + across[a] + 1);
  }
}

CrossabilityMap::CrossabilityMap(const GridWindow& window, const CrossabilityLimits& limits)
    : window_(window),
      limits_(limits),
      rules_(window.resolution(), limits),
      bits_(window.cell_count(), 0) {}

std::uint16_t CrossabilityMap::evaluate(const HeightGrid& heights, CellIndex c,
                                        const CrossabilityLimits& limits) {
  return evaluate(heights, c, Rules(heights.window.resolution(), limits));
}

std::uint16_t CrossabilityMap::evaluate(const HeightGrid& heights, CellIndex c,
                                        const Rules& rules) {
  const GridWindow& w = heights.window;
  // Heights at c + k (dx, dy), k = -n..n, into out[0..2n]; false if one is unknown.
  // Far from the window's edges no profile can leave it: skip the per-sample check.
  const int margin = rules.reach + 1;
  const bool inside = w.contains(CellIndex{c.x - margin, c.y - margin}) &&
                      w.contains(CellIndex{c.x + margin, c.y + margin});
  // `occluded` (if given) is set when a sample is occluded.
  const auto profile = [&](int dx, int dy, int n, float* out, int ox = 0, int oy = 0,
                           bool* occluded = nullptr) {
    for (int k = -n; k <= n; ++k) {
      const CellIndex q{c.x + ox + k * dx, c.y + oy + k * dy};
      if (!inside && !w.contains(q)) return false;
      const std::size_t i = w.index(q);
      if (heights.state[i] == HeightState::kUnknown) return false;
      if (occluded && heights.state[i] == HeightState::kOccluded) *occluded = true;
      out[k + n] = heights.height[i];
    }
    return true;
  };
  // The attitude the robot would take over a profile of 2n + 1 samples `step` apart, sampled
  // one cell beyond its baseline of 2(n - 1) steps: the difference of the mean heights under
  // its two ends (three cells each, about a tyre's contact), over the baseline (`scale`). A
  // lone outlier then moves it a third as much as a single-cell difference would.
  const auto slope = [](const float* h, int n, float scale) {
    return ((h[2 * n] + h[2 * n - 1] + h[2 * n - 2]) - (h[0] + h[1] + h[2])) * scale;
  };
  // The pitch a profile shares over both halves of its baseline (the slopes from the rear
  // three cells to the middle three and from those to the front three, `half` = 1 / their
  // run): the smaller when both are steeper than a ramp's least slope the same way, else none.
  const float tan_ramp = static_cast<float>(rules.tan_ramp);
  const auto ramp_pitch = [tan_ramp](const float* h, int n, float half) {
    const float rear = ((h[n - 1] + h[n] + h[n + 1]) - (h[0] + h[1] + h[2])) * half;
    const float front =
        ((h[2 * n] + h[2 * n - 1] + h[2 * n - 2]) - (h[n - 1] + h[n] + h[n + 1])) * half;
    const float even = rear * front > 0.f ? (std::abs(rear) < std::abs(front) ? rear : front) : 0.f;
    return std::abs(even) > tan_ramp ? even : 0.f;
  };
  // In float, as the heights are, and as the sweep (crossability_sweep.cpp) computes them:
  // bit for bit the same, and twice as many lanes per vector there.
  const float tan_climb = static_cast<float>(rules.tan_climb);
  const float tan_descent = static_cast<float>(rules.tan_descent);
  const float tan_roll = static_cast<float>(rules.tan_roll);
  constexpr int kMaxSamples = 131;
  float along_h[kMaxSamples], across_h[kMaxSamples], left_h[kMaxSamples], right_h[kMaxSamples],
      median[kMaxSamples];
  std::uint16_t bits = 0;
  for (int a = 0; a < 4; ++a) {
    const int na = rules.along[a], nc = rules.across[a];
    const int dx = kAxisStep[a][0], dy = kAxisStep[a][1];
    bool occluded = false;  // under the centre line or a track
    if (!profile(dx, dy, na + 1, along_h, 0, 0, &occluded) || !profile(-dy, dx, nc + 1, across_h)) {
      continue;  // both headings of the axis stay unknown
    }
    // A track over unknown cells: both headings stay unknown.
    if (!profile(dx, dy, na + 1, left_h, dy * nc, -dx * nc, &occluded) ||
        !profile(dx, dy, na + 1, right_h, -dy * nc, dx * nc, &occluded)) {
      continue;
    }
    const float along = slope(along_h, na + 1, static_cast<float>(rules.along_scale[a]));
    const float across = slope(across_h, nc + 1, static_cast<float>(rules.across_scale[a]));
    // Steps are judged under the centre line and under both tracks (the wheels meet them
    // there), on each profile's 3-median, which has no value at the two ends: a one-cell
    // spike (range noise at an edge, a lone outlier) is not a step, while an edge, which is
    // monotone, survives it.
    const int count = 2 * na + 3;
    const int window = rules.window[a];
    // Rises and drops from the robot's pitch line on a ramp over seen cells (see the header).
    const float pitch =
        occluded ? 0.f : ramp_pitch(along_h, na + 1, static_cast<float>(rules.half_scale[a]));
    float rise = 0.f, drop = 0.f;  // along +axis, from the pitch line
    for (const float* h : {left_h, along_h, right_h}) {
      for (int k = 1; k + 1 < count; ++k) {
        const float p = h[k - 1], q = h[k], r = h[k + 1];
        median[k] = std::max(std::min(p, q), std::min(std::max(p, q), r));
      }
      for (int k = 1; k + 2 < count; ++k) {
        for (int m = k + 1; m + 1 < count && m <= k + window; ++m) {
          const float pitch_rise = pitch * rules.pitch_run(a, m - k);
          rise = std::max(rise, (median[m] - median[k]) - pitch_rise);
          drop = std::max(drop, (median[k] - median[m]) + pitch_rise);
        }
      }
    }
    const bool rolls = std::abs(across) > tan_roll;
    const float up = static_cast<float>(rules.step_up);
    const float down = static_cast<float>(rules.step_down);
    const bool forward_ok =
        !rolls && along <= tan_climb && -along <= tan_descent && rise <= up && drop <= down;
    const bool backward_ok =
        !rolls && -along <= tan_climb && along <= tan_descent && drop <= up && rise <= down;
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
  follow(heights);
  // A cell whose own height is unknown is unknown for every heading (its profiles pass
  // through it): only the known cells' box needs evaluating, taken per band of rows, as the
  // known area is a blob (the sensor's reach) rather than a square.
  const GridWindow& w = heights.window;
  const int n = w.cells();
  std::vector<int> first(static_cast<std::size_t>(n), n), last(static_cast<std::size_t>(n), -1);
  const HeightState* const state = heights.state.data();
  w.for_each_position([&](int i, int j, std::size_t s) {
    if (state[s] == HeightState::kUnknown) return;
    first[j] = std::min(first[j], i);
    last[j] = std::max(last[j], i);
  });
  std::fill(bits_.begin(), bits_.end(), std::uint16_t{0});
  constexpr int kBandRows = 32;
  for (int j0 = 0; j0 < n; j0 += kBandRows) {
    const int j1 = std::min(n, j0 + kBandRows);
    int i0 = n, i1 = -1, k0 = j1, k1 = -1;  // the band's known box: columns i, rows k
    for (int j = j0; j < j1; ++j) {
      if (last[j] < 0) continue;
      i0 = std::min(i0, first[j]), i1 = std::max(i1, last[j]);
      k0 = std::min(k0, j), k1 = j;
    }
    if (i1 >= 0) store_rectangle(heights, w.at(i0, k0), i1 - i0 + 1, k1 - k0 + 1);
  }
}

void CrossabilityMap::store_rectangle(const HeightGrid& heights, CellIndex lo, int width,
                                      int height) {
  evaluate_rectangle(heights, rules_, lo, width, height, rectangle_);
  const int i0 = lo.x - window_.origin().x, j0 = lo.y - window_.origin().y;
  for (int j = 0; j < height; ++j) {
    const std::size_t row = static_cast<std::size_t>(window_.storage_row(j0 + j)) * window_.cells();
    const std::uint16_t* from = rectangle_.data() + static_cast<std::size_t>(j) * width;
    for (int i = 0; i < width; ++i)
      bits_[row + static_cast<std::size_t>(window_.storage_column(i0 + i))] = from[i];
  }
}

void CrossabilityMap::mark(const HeightGrid& heights, std::span<const std::uint32_t> changed) {
  follow(heights);
  const int reach = rules_.reach;
  // Blocks are marked in a small wrapped grid: every block that overlaps the window has its
  // own slot, so a flag per slot dedups them without sorting. Only blocks that overlap the
  // window are marked: one beyond it could share a slot with one inside and hide its mark.
  const int slots = window_.cells() / kBlock + 2;
  const std::size_t slot_count = static_cast<std::size_t>(slots) * slots;
  if (pending_slot_.empty()) pending_slot_.assign(slot_count, 0);
  if (changed_slot_.empty()) changed_slot_.assign(slot_count, 0);
  const auto slot_of = [&](std::int32_t b) { return ((b % slots) + slots) % slots; };
  const CellIndex o = window_.origin();
  const std::int32_t first_bx = floor_div(o.x, kBlock),
                     last_bx = floor_div(o.x + window_.cells() - 1, kBlock);
  const std::int32_t first_by = floor_div(o.y, kBlock),
                     last_by = floor_div(o.y + window_.cells() - 1, kBlock);
  // The blocks that hold a changed cell, once each: many changed cells share a block, and
  // every cell of a block reaches the same blocks but for its own offset within it.
  changed_blocks_.clear();
  for (const std::uint32_t s : changed) {
    const CellIndex c = heights.window.cell_at_storage(s);
    const std::int32_t bx = floor_div(c.x, kBlock), by = floor_div(c.y, kBlock);
    std::uint8_t& flag = changed_slot_[slot_of(by) * slots + slot_of(bx)];
    if (flag) continue;
    flag = 1;
    changed_blocks_.push_back(block_key(bx, by));
  }
  for (const std::int64_t key : changed_blocks_) {
    const std::int32_t cbx = static_cast<std::int32_t>(key >> 32);
    const std::int32_t cby = static_cast<std::int32_t>(static_cast<std::uint32_t>(key));
    changed_slot_[slot_of(cby) * slots + slot_of(cbx)] = 0;
    // The block's cells span [cb * kBlock, cb * kBlock + kBlock - 1]; each reaches `reach`.
    const std::int32_t by0 = std::max(first_by, floor_div(cby * kBlock - reach, kBlock));
    const std::int32_t by1 =
        std::min(last_by, floor_div(cby * kBlock + kBlock - 1 + reach, kBlock));
    const std::int32_t bx0 = std::max(first_bx, floor_div(cbx * kBlock - reach, kBlock));
    const std::int32_t bx1 =
        std::min(last_bx, floor_div(cbx * kBlock + kBlock - 1 + reach, kBlock));
    mark_blocks(bx0, bx1, by0, by1);
  }
}

void CrossabilityMap::mark_blocks(std::int32_t bx0, std::int32_t bx1, std::int32_t by0,
                                  std::int32_t by1) {
  const int slots = window_.cells() / kBlock + 2;
  if (pending_slot_.empty()) pending_slot_.assign(static_cast<std::size_t>(slots) * slots, 0);
  const auto slot_of = [&](std::int32_t b) { return ((b % slots) + slots) % slots; };
  // Slots stepped along with the blocks, wrapped by hand, not two modulos per block: the
  // flagship's samples in mark_blocks 116 -> 43.
  const int first_sx = slot_of(bx0);
  for (std::int32_t by = by0, sy = slot_of(by0); by <= by1;
       ++by, sy = sy + 1 == slots ? 0 : sy + 1) {
    std::uint8_t* const row = pending_slot_.data() + static_cast<std::size_t>(sy) * slots;
    for (std::int32_t bx = bx0, sx = first_sx; bx <= bx1; ++bx, sx = sx + 1 == slots ? 0 : sx + 1) {
      if (row[sx]) continue;
      row[sx] = 1;
      pending_.push_back(block_key(bx, by));
    }
  }
}

void CrossabilityMap::follow(const HeightGrid& heights) {
  const CellIndex before = window_.origin();
  if (!window_.move_origin(heights.window.origin(), [&](std::size_t i) { bits_[i] = 0; })) return;
  // Pending blocks that left the window are dropped: a block entering later may take the
  // same slot, and its mark must not be mistaken for theirs.
  const int slots = window_.cells() / kBlock + 2;
  const auto slot_of = [&](std::int32_t b) { return ((b % slots) + slots) % slots; };
  const CellIndex o = window_.origin();
  const int n = window_.cells();
  const auto overlaps = [&](std::int32_t b, std::int32_t lo) {
    return (b + 1) * kBlock > lo && b * kBlock < lo + n;
  };
  std::erase_if(pending_, [&](std::int64_t key) {
    const std::int32_t bx = static_cast<std::int32_t>(key >> 32);
    const std::int32_t by = static_cast<std::int32_t>(static_cast<std::uint32_t>(key));
    if (overlaps(bx, o.x) && overlaps(by, o.y)) return false;
    pending_slot_[slot_of(by) * slots + slot_of(bx)] = 0;
    return true;
  });
  // A profile that reached a cell which scrolled out now reads it as unknown, as
  // update_all would: the cells within reach of the side the window left are evaluated again.
  const int reach = rules_.reach;
  const std::int32_t first_bx = floor_div(o.x, kBlock), last_bx = floor_div(o.x + n - 1, kBlock);
  const std::int32_t first_by = floor_div(o.y, kBlock), last_by = floor_div(o.y + n - 1, kBlock);
  if (o.x > before.x)
    mark_blocks(first_bx, floor_div(std::min(o.x + reach, before.x + n) - 1, kBlock), first_by,
                last_by);
  if (o.x < before.x)
    mark_blocks(floor_div(std::max(o.x + n - reach, before.x), kBlock), last_bx, first_by, last_by);
  if (o.y > before.y)
    mark_blocks(first_bx, last_bx, first_by,
                floor_div(std::min(o.y + reach, before.y + n) - 1, kBlock));
  if (o.y < before.y)
    mark_blocks(first_bx, last_bx, floor_div(std::max(o.y + n - reach, before.y), kBlock), last_by);
}

void CrossabilityMap::refresh(const HeightGrid& heights) {
  follow(heights);
  if (pending_.empty()) return;
  const int slots = window_.cells() / kBlock + 2;
  const auto slot_of = [&](std::int32_t b) { return ((b % slots) + slots) % slots; };
  // Blocks that fill a good part of their bounding box are evaluated as one rectangle, which
  // costs a fraction of evaluating cell by cell; a few scattered ones cell by cell.
  const CellIndex o = window_.origin();
  const int n = window_.cells();
  std::int32_t x0 = o.x + n, y0 = o.y + n, x1 = o.x, y1 = o.y;
  for (const std::int64_t key : pending_) {
    const std::int32_t bx = static_cast<std::int32_t>(key >> 32);
    const std::int32_t by = static_cast<std::int32_t>(static_cast<std::uint32_t>(key));
    pending_slot_[slot_of(by) * slots + slot_of(bx)] = 0;
    x0 = std::min(x0, std::max(o.x, bx * kBlock));
    y0 = std::min(y0, std::max(o.y, by * kBlock));
    x1 = std::max(x1, std::min(o.x + n, (bx + 1) * kBlock));
    y1 = std::max(y1, std::min(o.y + n, (by + 1) * kBlock));
  }
  const double box = static_cast<double>(x1 - x0) * (y1 - y0);
  if (box <= 4.0 * kBlock * kBlock * static_cast<double>(pending_.size())) {
    store_rectangle(heights, CellIndex{x0, y0}, x1 - x0, y1 - y0);
  } else {
    for (const std::int64_t key : pending_) {
      const std::int32_t bx = static_cast<std::int32_t>(key >> 32);
      const std::int32_t by = static_cast<std::int32_t>(static_cast<std::uint32_t>(key));
      for (int y = by * kBlock; y < (by + 1) * kBlock; ++y) {
        for (int x = bx * kBlock; x < (bx + 1) * kBlock; ++x) {
          const CellIndex c{x, y};
          if (window_.contains(c)) bits_[window_.index(c)] = evaluate(heights, c, rules_);
        }
      }
    }
  }
  pending_.clear();
}

}  // namespace crossbench::mapping
