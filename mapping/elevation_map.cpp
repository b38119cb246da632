#include "mapping/elevation_map.hpp"

#include <algorithm>
#include <limits>

#include "mapping/beam_cells.hpp"

namespace crossbench::mapping {

namespace {
constexpr float kNoBound = std::numeric_limits<float>::infinity();
constexpr std::uint8_t kShadowed = 1;
constexpr std::uint8_t kDirty = 2;
constexpr std::uint8_t kRestarted = 4;  // the cell's estimate started afresh since projection

enum class Update { kRejected, kFused, kReplaced };

// The gated Kalman update shared by local and composite maps. A return above the gate is
// kept as a candidate; `confirm` consistent candidates in a row, with no return of the old
// surface between them, replace the cell (something taller stands there now). With a 3 sigma
// gate one return in 740 is above it: replacing on each, or on any two in a cell's lifetime,
// left a few percent of well-observed cells 3 sigma high.
Update gated_update(float& height, float& variance, HeightState& state, float& candidate,
                    std::uint8_t& candidates, float z, float var, float gate_sigma, int confirm) {
  if (state != HeightState::kKnown) {
    height = z;
    variance = var;
    state = HeightState::kKnown;
    candidates = 0;
    return Update::kReplaced;
  }
  const float gate2 = gate_sigma * gate_sigma;
  const float d = z - height;
  if (d * d <= gate2 * (variance + var)) {
    const float k = variance / (variance + var);
    height += k * d;
    variance *= 1.f - k;
    candidates = 0;  // the surface is still there: the taller returns were outliers
    return Update::kFused;
  }
  if (d < 0.f)
    return Update::kRejected;  // lower than the surface seen: a side, or ground beside it
  const float dc = z - candidate;
  if (candidates > 0 && dc * dc <= gate2 * 2.f * var) {
    candidate += dc / static_cast<float>(candidates + 1);
    ++candidates;
  } else {
    candidate = z;
    candidates = 1;
  }
  if (candidates < confirm) return Update::kRejected;
  height = candidate;
  variance = var / static_cast<float>(candidates);
  candidates = 0;
  return Update::kReplaced;
}
}  // namespace

std::vector<std::uint32_t> ChangeLog::take(const std::vector<float>& heights) {
  for (const std::uint32_t i : changed_) {
    reported_[i] = heights[i];
    listed_[i] = 0;
  }
  std::vector<std::uint32_t> out;
  out.swap(changed_);
  return out;
}

LocalElevationMap::LocalElevationMap(const ElevationConfig& config, const Eigen::Vector2d& centre)
    : config_(config),
      grid_(GridWindow(config.resolution_m,
                       GridWindow::cells_for(config.local_size_m, config.resolution_m), centre)),
      bound_(grid_.window.cell_count(), kNoBound),
      flags_(grid_.window.cell_count(), 0),
      new_info_(grid_.window.cell_count(), 0.f),
      new_weighted_(grid_.window.cell_count(), 0.f),
      candidate_(grid_.window.cell_count(), 0.f),
      candidates_(grid_.window.cell_count(), 0),
      changes_(grid_.window.cell_count()) {}

void LocalElevationMap::move_to(const Eigen::Vector2d& centre) {
  grid_.window.move_to(centre, [&](std::size_t i) {
    grid_.height[i] = 0.f;
    grid_.variance[i] = 0.f;
    grid_.state[i] = HeightState::kUnknown;
    bound_[i] = kNoBound;
    flags_[i] = 0;
    new_info_[i] = 0.f;
    new_weighted_[i] = 0.f;
    candidates_[i] = 0;
    changes_.reset(i);
  });
}

void LocalElevationMap::touch(std::size_t i) {
  if (!(flags_[i] & kDirty)) {
    flags_[i] |= kDirty;
    dirty_.push_back(static_cast<std::uint32_t>(i));
  }
}

void LocalElevationMap::fuse(std::size_t i, float z, float var) {
  const HeightState before = grid_.state[i];
  const Update update = gated_update(
      grid_.height[i], grid_.variance[i], grid_.state[i], candidate_[i], candidates_[i], z, var,
      static_cast<float>(config_.gate_sigma), config_.confirm_taller);
  if (update == Update::kRejected) return;
  if (update == Update::kReplaced) {
    // What was fused before (if anything) no longer describes the cell: the new surface is.
    new_info_[i] = 1.f / grid_.variance[i];
    new_weighted_[i] = grid_.height[i] / grid_.variance[i];
    flags_[i] |= kRestarted;
  } else {
    new_info_[i] += 1.f / var;
    new_weighted_[i] += z / var;
  }
  touch(i);
  changes_.note(i, grid_.height[i], before != HeightState::kKnown,
                static_cast<float>(config_.change_threshold_m));
}

void LocalElevationMap::insert(std::span<const Beam> beams) {
  const GridWindow& window = grid_.window;
  const float min_var = static_cast<float>(config_.min_height_sigma_m * config_.min_height_sigma_m);
  // A cell on a slope spans heights: its own spread adds to each return's.
  const float cell_var =
      static_cast<float>(std::pow(config_.resolution_m * config_.cell_slope, 2) / 12.0);
  const bool bound_beams = config_.fill == OcclusionFill::kMinimum;
  for (const Beam& b : beams) {
    const CellIndex end_cell = window.cell_of(b.end.x(), b.end.y());
    if (window.contains(end_cell)) {
      fuse(window.index(end_cell), b.end.z(),
           std::max(b.height_sigma * b.height_sigma + cell_var, min_var));
    }
    const double x0 = b.origin.x(), y0 = b.origin.y(), x1 = b.end.x(), y1 = b.end.y();
    const double z0 = b.origin.z(), z1 = b.end.z();
    if (bound_beams) {
      double ta = 0.0, tb = 1.0;
      if (clip_to_window(window, x0, y0, x1, y1, ta, tb)) {
        for_each_beam_cell(
            window, x0, y0, x1, y1, ta, tb, [&](CellIndex c, double t_in, double t_out) {
              if (c == end_cell) return false;
              if (!window.contains(c)) return true;
              const std::size_t i = window.index(c);
              const float z = static_cast<float>(z0 + (z1 - z0) * std::max(t_in, t_out));
              if (z < bound_[i]) {
                bound_[i] = z;
                if ((flags_[i] & kShadowed) && grid_.state[i] != HeightState::kKnown) touch(i);
              }
              return true;
            });
      }
    }
    // The shadow of a return that stands above the ground: until the beam's extension comes
    // down to the robot's ground plane.
    if (b.end_height < config_.shadow_min_height_m) continue;
    const double length = std::hypot(x1 - x0, y1 - y0);
    if (length <= 0.0) continue;
    double t_shadow = config_.shadow_max_range_m / length;
    if (b.end_height < b.origin_height) {
      t_shadow = std::min(t_shadow, double(b.origin_height) / (b.origin_height - b.end_height));
    }
    double ts = 1.0;
    if (t_shadow <= 1.0 || !clip_to_window(window, x0, y0, x1, y1, ts, t_shadow)) continue;
    for_each_beam_cell(window, x0, y0, x1, y1, ts, t_shadow, [&](CellIndex c, double, double) {
      if (c == end_cell || !window.contains(c)) return true;
      const std::size_t i = window.index(c);
      if (!(flags_[i] & kShadowed)) {
        flags_[i] |= kShadowed;
        if (grid_.state[i] != HeightState::kKnown) touch(i);
      }
      return true;
    });
  }
}

float LocalElevationMap::linear_fill(CellIndex c, const Eigen::Vector2d& sensor_xy,
                                     bool& found) const {
  const GridWindow& w = grid_.window;
  const Eigen::Vector2d p = w.centre_of(c);
  Eigen::Vector2d u = p - sensor_xy;
  found = false;
  if (u.norm() < 1e-9) return 0.f;
  u.normalize();
  const double step = w.resolution();
  const int steps = static_cast<int>(config_.fill_search_m / step);
  double near_d = 0.0, far_d = 0.0;
  float near_h = 0.f, far_h = 0.f;
  bool near = false, far = false;
  for (int k = 1; k <= steps && !(near && far); ++k) {
    const Eigen::Vector2d back = p - u * (k * step), ahead = p + u * (k * step);
    const CellIndex cb = w.cell_of(back.x(), back.y()), ca = w.cell_of(ahead.x(), ahead.y());
    if (!near && grid_.state_at(cb) == HeightState::kKnown) {
      near = true;
      near_d = k * step;
      near_h = grid_.height[w.index(cb)];
    }
    if (!far && grid_.state_at(ca) == HeightState::kKnown) {
      far = true;
      far_d = k * step;
      far_h = grid_.height[w.index(ca)];
    }
  }
  found = near || far;
  if (near && far) return static_cast<float>((near_h * far_d + far_h * near_d) / (near_d + far_d));
  return near ? near_h : far_h;
}

void LocalElevationMap::fill_occluded(const Eigen::Vector2d& sensor_xy) {
  for (const std::uint32_t i : dirty_) {
    if (!(flags_[i] & kShadowed) || grid_.state[i] == HeightState::kKnown) continue;
    bool found = false;
    float h = 0.f;
    if (config_.fill == OcclusionFill::kMinimum && bound_[i] != kNoBound) {
      h = bound_[i];
      found = true;
    } else {
      h = linear_fill(grid_.window.cell_at_storage(i), sensor_xy, found);
    }
    if (!found) continue;
    const bool state_changed = grid_.state[i] != HeightState::kOccluded;
    grid_.state[i] = HeightState::kOccluded;
    grid_.height[i] = h;
    grid_.variance[i] = 0.f;
    changes_.note(i, h, state_changed, static_cast<float>(config_.change_threshold_m));
  }
}

CompositeElevationMap::CompositeElevationMap(const ElevationConfig& config,
                                             const Eigen::Vector2d& centre)
    : config_(config),
      grid_(GridWindow(config.resolution_m,
                       GridWindow::cells_for(config.composite_size_m, config.resolution_m),
                       centre)),
      info_(grid_.window.cell_count(), 0.f),
      weighted_(grid_.window.cell_count(), 0.f),
      changes_(grid_.window.cell_count()) {}

void CompositeElevationMap::project(LocalElevationMap& local) {
  const GridWindow& lw = local.grid_.window;
  const GridWindow& gw = grid_.window;
  const float threshold = static_cast<float>(config_.change_threshold_m);
  for (const std::uint32_t i : local.dirty_) {
    if (!(local.flags_[i] & kDirty)) continue;  // dropped by a scroll
    local.flags_[i] &= static_cast<std::uint8_t>(~kDirty);
    const CellIndex c = lw.cell_at_storage(i);
    if (!gw.contains(c)) continue;
    const std::size_t j = gw.index(c);
    const HeightState before = grid_.state[j];
    const HeightState local_state = local.grid_.state[i];
    if (local_state == HeightState::kKnown && local.new_info_[i] > 0.f) {
      const float info = local.new_info_[i], weighted = local.new_weighted_[i];
      const bool restarted = local.flags_[i] & kRestarted;
      if (before != HeightState::kKnown) {
        info_[j] = info;
        weighted_[j] = weighted;
      } else if (!restarted) {
        // Returns that the local map fused onto the surface it already had: it gated them.
        info_[j] += info;
        weighted_[j] += weighted;
      } else {
        // A new surface in the local cell (or the cell seen afresh after it scrolled out):
        // the same gate as for returns, with the local estimate as one measurement.
        const float d = weighted / info - weighted_[j] / info_[j];
        const float gate = static_cast<float>(config_.gate_sigma);
        if (d * d <= gate * gate * (1.f / info + 1.f / info_[j])) {
          info_[j] += info;
          weighted_[j] += weighted;
        } else if (d > 0.f) {
          info_[j] = info;
          weighted_[j] = weighted;
        }
      }
      grid_.state[j] = HeightState::kKnown;
      grid_.height[j] = weighted_[j] / info_[j];
      grid_.variance[j] = 1.f / info_[j];
    } else if (local_state == HeightState::kOccluded) {
      const float h = local.grid_.height[i];
      if (before == HeightState::kUnknown) {
        grid_.state[j] = HeightState::kOccluded;
        grid_.height[j] = h;
      } else if (before == HeightState::kOccluded) {
        grid_.height[j] =
            config_.fill == OcclusionFill::kMinimum ? std::min(grid_.height[j], h) : h;
      }
    }
    local.new_info_[i] = 0.f;
    local.new_weighted_[i] = 0.f;
    local.flags_[i] &= static_cast<std::uint8_t>(~kRestarted);
    changes_.note(j, grid_.height[j], grid_.state[j] != before, threshold);
  }
  local.dirty_.clear();
}

}  // namespace crossbench::mapping
