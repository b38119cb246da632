// SurfelMap's beam-based occupancy: hits and misses per level by 3D DDA, and the removal of
// the points of cells that the beams show to be free (the mapping paper's dynamics).
#include <algorithm>
#include <limits>

#include "mapping/surfel_map.hpp"

namespace crossbench::mapping {

void SurfelMap::insert_scan(const std::vector<ScanBeam>& beams) {
  for (const ScanBeam& b : beams) {
    const Eigen::Vector3d d = b.point - b.origin;
    const double range = d.norm();
    insert(b.point, range > 0.0 ? Eigen::Vector3d(d / range) : Eigen::Vector3d::Zero(), b.sigma_m);
  }
  update_occupancy(beams);
}

void SurfelMap::update_occupancy(const std::vector<ScanBeam>& beams) {
  // Each scan stamps the cells it hit: a hit each, once, and no miss from this scan. (A
  // stamp instead of a sorted set of the hit cells: one comparison per cell a beam passes.)
  const std::uint32_t scan = ++scans_;
  for (int l = 0; l < config_.levels; ++l) {
    for (const ScanBeam& b : beams) {
      const Eigen::Vector3i key = cell_of(l, b.point.cast<float>().cast<double>());
      Cell* c = const_cast<Cell*>(find(l, key));
      if (!c || c->hit_scan == scan) continue;
      c->hit_scan = scan;
      c->log_odds = std::min(c->log_odds + config_.hit_log_odds, config_.max_log_odds);
    }
    for (const ScanBeam& b : beams) traverse_misses(l, b.origin, b.point);
  }
}

void SurfelMap::traverse_misses(int level, const Eigen::Vector3d& from, const Eigen::Vector3d& to) {
  Level& lv = levels_[static_cast<std::size_t>(level)];
  const double size = lv.size;
  const Eigen::Vector3i end = cell_of(level, to.cast<float>().cast<double>());
  Eigen::Vector3i cell = cell_of(level, from);
  const Eigen::Vector3d d = to - from;
  // Amanatides and Woo: the ray parameter at the next boundary per axis, and its step.
  Eigen::Vector3i step;
  Eigen::Vector3d t_max, t_delta;
  for (int a = 0; a < 3; ++a) {
    if (d[a] > 0) {
      step[a] = 1;
      t_max[a] = ((cell[a] + 1) * size - from[a]) / d[a];
      t_delta[a] = size / d[a];
    } else if (d[a] < 0) {
      step[a] = -1;
      t_max[a] = (cell[a] * size - from[a]) / d[a];
      t_delta[a] = -size / d[a];
    } else {
      step[a] = 0;
      t_max[a] = t_delta[a] = std::numeric_limits<double>::infinity();
    }
  }
  // The walk in scalars: the cell relative to the window (whether it is inside) and its
  // wrapped slot per axis, both stepped with the cell, so that no step divides or indexes
  // by axis. Ties go to x, then y, as Amanatides and Woo's argmin does.
  const int side = side_;
  const std::uint32_t scan = scans_;
  int rel[3], wrapped[3];
  for (int a = 0; a < 3; ++a) {
    rel[a] = cell[a] - lv.origin[a];
    wrapped[a] = ((cell[a] % side) + side) % side;
  }
  double tx = t_max[0], ty = t_max[1], tz = t_max[2];
  const int max_steps = 3 * 2 * config_.half_cells * 4;
  for (int n = 0; n < max_steps && cell != end; ++n) {
    if (static_cast<unsigned>(rel[0]) < static_cast<unsigned>(side) &&
        static_cast<unsigned>(rel[1]) < static_cast<unsigned>(side) &&
        static_cast<unsigned>(rel[2]) < static_cast<unsigned>(side)) {
      const std::int32_t i =
          lv.slot[(static_cast<std::size_t>(wrapped[2]) * side + wrapped[1]) * side + wrapped[0]];
      if (i >= 0) {
        Cell& c = lv.cells[static_cast<std::size_t>(i)];
        if (c.key == cell && c.hit_scan != scan) {
          c.log_odds += config_.miss_log_odds;
          if (c.log_odds <= config_.min_log_odds) {
            reset(c, cell);  // free: its points were something that has gone
            c.log_odds = config_.min_log_odds;
          }
        }
      }
    }
    int a = 0;
    double t = tx;
    if (ty < t) a = 1, t = ty;
    if (tz < t) a = 2, t = tz;
    if (t > 1.0) break;  // past the end point
    (a == 0 ? tx : a == 1 ? ty : tz) += t_delta[a];
    cell[a] += step[a];
    rel[a] += step[a];
    wrapped[a] += step[a];
    if (wrapped[a] == side) wrapped[a] = 0;
    if (wrapped[a] < 0) wrapped[a] = side - 1;
  }
}

}  // namespace crossbench::mapping
