#include "mapping/occupancy_map.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>

#include "mapping/beam_cells.hpp"

namespace crossbench::mapping {

namespace {
// Beam parameters where a linear height profile h0 -> h1 is at or below `limit`.
bool below_interval(double h0, double h1, double limit, double& ta, double& tb) {
  ta = 0.0;
  tb = 1.0;
  if (h0 <= limit && h1 <= limit) return true;
  if (h0 > limit && h1 > limit) return false;
  const double t = (limit - h0) / (h1 - h0);
  if (h0 > limit)
    ta = t;
  else
    tb = t;
  return true;
}
}  // namespace

OccupancyGrid::OccupancyGrid(const GridWindow& window, OccupancyLevel initial)
    : window_(window), level_(window.cell_count(), initial), flags_(window.cell_count(), 0) {}

CellState OccupancyGrid::state(CellIndex c, const OccupancyConfig& config) const {
  const std::size_t i = window_.index(c);
  const double p = OccupancyTable::probability(level_[i]);
  if (flags_[i] & cell_flag::kUpdated) {
    if (p >= config.occupied_above) return CellState::kOccupied;
    if (p <= config.free_below) return CellState::kFree;
    return CellState::kUnknown;
  }
  return (flags_[i] & cell_flag::kShadowed) ? CellState::kOccluded : CellState::kUnknown;
}

LocalOccupancyMap::LocalOccupancyMap(const OccupancyConfig& config, const Eigen::Vector2d& centre)
    : config_(config),
      table_(config.p_hit, config.p_pass, config.p_min, config.p_max),
      grid_(GridWindow(config.resolution_m,
                       GridWindow::cells_for(config.local_size_m, config.resolution_m), centre)),
      projected_(grid_.window().cell_count(), OccupancyTable::kUnknown) {}

void LocalOccupancyMap::move_to(const Eigen::Vector2d& centre) {
  auto& level = grid_.levels();
  auto& flags = grid_.flags();
  grid_.window().move_to(centre, [&](std::size_t i) {
    level[i] = OccupancyTable::kUnknown;
    flags[i] = 0;  // a stale entry in dirty_ is skipped: its flag is gone
    projected_[i] = OccupancyTable::kUnknown;
  });
}

void LocalOccupancyMap::touch(std::size_t i) {
  auto& flags = grid_.flags();
  if (!(flags[i] & cell_flag::kDirty)) {
    flags[i] |= cell_flag::kDirty;
    dirty_.push_back(static_cast<std::uint32_t>(i));
  }
}

void LocalOccupancyMap::insert(std::span<const Beam> beams) {
  const GridWindow& window = grid_.window();
  auto& level = grid_.levels();
  auto& flags = grid_.flags();
  const double clear = config_.clear_height_m;
  for (const Beam& b : beams) {
    const double h0 = b.origin_height, h1 = b.end_height;
    const bool obstacle =
        h1 >= config_.obstacle_min_height_m && h1 <= config_.obstacle_max_height_m;
    const bool ground = h1 < config_.obstacle_min_height_m;
    const CellIndex end_cell = window.cell_of(b.end.x(), b.end.y());
    const double x0 = b.origin.x(), y0 = b.origin.y(), x1 = b.end.x(), y1 = b.end.y();

    double ta, tb;
    if (below_interval(h0, h1, clear, ta, tb) && clip_to_window(window, x0, y0, x1, y1, ta, tb)) {
      for_each_beam_cell(window, x0, y0, x1, y1, ta, tb, [&](CellIndex c, double, double) {
        if (c == end_cell && !ground) return false;
        if (!window.contains(c)) return true;
        const std::size_t i = window.index(c);
        level[i] = table_.pass(level[i]);
        flags[i] |= cell_flag::kUpdated;
        touch(i);
        return true;
      });
    }
    if (!obstacle) continue;
    if (window.contains(end_cell)) {
      const std::size_t i = window.index(end_cell);
      level[i] = table_.hit(level[i]);
      flags[i] |= cell_flag::kUpdated;
      touch(i);
    }
    // The shadow: the beam's extension until it comes down to the clearing height.
    const double length = std::hypot(x1 - x0, y1 - y0);
    if (length <= 0.0) continue;
    double t_shadow = config_.shadow_max_range_m / length;
    if (h1 < h0 && h1 > clear) t_shadow = std::min(t_shadow, (clear - h0) / (h1 - h0));
    double ts = 1.0;
    if (t_shadow <= 1.0 || !clip_to_window(window, x0, y0, x1, y1, ts, t_shadow)) continue;
    for_each_beam_cell(window, x0, y0, x1, y1, ts, t_shadow, [&](CellIndex c, double, double) {
      if (c == end_cell || !window.contains(c)) return true;
      const std::size_t i = window.index(c);
      if (!(flags[i] & cell_flag::kShadowed)) {
        flags[i] |= cell_flag::kShadowed;
        touch(i);
      }
      return true;
    });
  }
}

void LocalOccupancyMap::mark_projected() {
  auto& flags = grid_.flags();
  for (const std::uint32_t i : dirty_) {
    projected_[i] = grid_.levels()[i];
    flags[i] &= static_cast<std::uint8_t>(~cell_flag::kDirty);
  }
  dirty_.clear();
}

CompositeOccupancyMap::CompositeOccupancyMap(const OccupancyConfig& config,
                                             const Eigen::Vector2d& centre)
    : config_(config),
      table_(config.p_hit, config.p_pass, config.p_min, config.p_max),
      grid_(GridWindow(config.resolution_m,
                       GridWindow::cells_for(config.composite_size_m, config.resolution_m),
                       centre)) {}

std::vector<CompositeOccupancyMap::Tap> CompositeOccupancyMap::kernel(
    const Eigen::Matrix2d& covariance) const {
  const double res = config_.resolution_m;
  const Eigen::Matrix2d cells = covariance / (res * res);
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(cells);
  // Below a quarter of a cell the error ellipse fits in the cell itself.
  if (eig.eigenvalues().maxCoeff() < 0.0625) return {{0, 0, OccupancyTable::kWeights}};
  const Eigen::Matrix2d information = (cells + 1e-3 * Eigen::Matrix2d::Identity()).inverse();
  const int reach =
      std::min(config_.max_spread_cells,
               static_cast<int>(std::ceil(2.0 * std::sqrt(eig.eigenvalues().maxCoeff()))));
  std::vector<Tap> taps;
  for (int dy = -reach; dy <= reach; ++dy) {
    for (int dx = -reach; dx <= reach; ++dx) {
      const Eigen::Vector2d d(dx, dy);
      const double m2 = d.dot(information * d);
      if (m2 > 4.0) continue;  // outside the 2-sigma ellipse
      const int w = static_cast<int>(std::lround(OccupancyTable::kWeights * std::exp(-0.5 * m2)));
      if (w > 0) taps.push_back({dx, dy, w});
    }
  }
  return taps;
}

void CompositeOccupancyMap::project(LocalOccupancyMap& local, const Eigen::Vector2d& robot_xy,
                                    const Eigen::Matrix3d& covariance_xy_yaw) {
  // The yaw error moves a cell at distance r by r * sigma_yaw across its bearing; one kernel
  // per band of distance, taken at the band's far edge (isotropic: an upper bound).
  const Eigen::Matrix2d cov_xy = covariance_xy_yaw.topLeftCorner<2, 2>();
  const double var_yaw = std::max(0.0, covariance_xy_yaw(2, 2));
  constexpr double kBandEdges[] = {1.0, 2.0, 4.0, 8.0, 16.0, 1e9};
  std::vector<Tap> kernels[6];
  for (int k = 0; k < 6; ++k) {
    const double r = std::min(kBandEdges[k], 0.75 * config_.local_size_m);
    kernels[k] = kernel(cov_xy + var_yaw * r * r * Eigen::Matrix2d::Identity());
  }
  const GridWindow& lw = local.grid().window();
  const GridWindow& gw = grid_.window();
  const auto& local_levels = local.grid().levels();
  const auto& local_flags = local.grid().flags();
  auto& level = grid_.levels();
  auto& flags = grid_.flags();
  for (const std::uint32_t i : local.dirty()) {
    if (!(local_flags[i] & cell_flag::kDirty)) continue;  // dropped by a scroll
    const CellIndex c = lw.cell_at_storage(i);
    const OccupancyLevel m = table_.change(local.projected_level(i), local_levels[i]);
    const Eigen::Vector2d d = lw.centre_of(c) - robot_xy;
    const double r = d.norm();
    int band = 0;
    while (r > kBandEdges[band]) ++band;
    if (m < OccupancyTable::kUnknown && gw.contains(c)) {
      // Free evidence stays in its cell: spread over the error ellipse it would eat into
      // the obstacles beside it (a wall 20 cm thick vanished at 10 cm of pose sigma).
      const std::size_t j = gw.index(c);
      level[j] = table_.fuse(level[j], m);
      flags[j] |= cell_flag::kUpdated;
    } else if (m > OccupancyTable::kUnknown) {
      for (const Tap& tap : kernels[band]) {
        const CellIndex g{c.x + tap.dx, c.y + tap.dy};
        if (!gw.contains(g)) continue;
        const std::size_t j = gw.index(g);
        const OccupancyLevel weak = table_.weaken(tap.weight, m);
        if (weak == OccupancyTable::kUnknown) continue;
        level[j] = table_.fuse(level[j], weak);
        flags[j] |= cell_flag::kUpdated;
      }
    }
    if ((local_flags[i] & cell_flag::kShadowed) && gw.contains(c)) {
      flags[gw.index(c)] |= cell_flag::kShadowed;
    }
    local.note_projected(i);  // a duplicate entry of this cell then changes nothing
  }
  local.mark_projected();
}

}  // namespace crossbench::mapping
