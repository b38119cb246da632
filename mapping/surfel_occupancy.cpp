// SurfelMap's beam-based occupancy: hits and misses per level by 3D DDA, and the removal of
// the points of cells that the beams show to be free (the mapping paper's dynamics).
#include <algorithm>
#include <cmath>
#include <limits>

#include "mapping/surfel_map.hpp"

namespace crossbench::mapping {

namespace {

std::uint64_t pack(const Eigen::Vector3i& c) {
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(c.x()) & 0x1FFFFF) << 42) |
         (static_cast<std::uint64_t>(static_cast<std::uint32_t>(c.y()) & 0x1FFFFF) << 21) |
         (static_cast<std::uint64_t>(static_cast<std::uint32_t>(c.z()) & 0x1FFFFF));
}

}  // namespace

void SurfelMap::insert_scan(const std::vector<ScanBeam>& beams) {
  for (const ScanBeam& b : beams) {
    const Eigen::Vector3d d = b.point - b.origin;
    const double range = d.norm();
    insert(b.point, range > 0.0 ? Eigen::Vector3d(d / range) : Eigen::Vector3d::Zero(), b.sigma_m);
  }
  for (int l = 0; l < config_.levels; ++l) {
    // The cells this scan hit, each once: a hit each, and no miss from this scan.
    std::vector<std::pair<std::uint64_t, Eigen::Vector3i>> hit;
    hit.reserve(beams.size());
    for (const ScanBeam& b : beams) {
      const Eigen::Vector3i key = cell_of(l, b.point.cast<float>().cast<double>());
      if (in_window(l, key)) hit.emplace_back(pack(key), key);
    }
    std::sort(hit.begin(), hit.end(),
              [](const auto& x, const auto& y) { return x.first < y.first; });
    hit.erase(std::unique(hit.begin(), hit.end(),
                          [](const auto& x, const auto& y) { return x.first == y.first; }),
              hit.end());
    std::vector<std::uint64_t> hit_keys;
    hit_keys.reserve(hit.size());
    for (const auto& [packed, key] : hit) {
      hit_keys.push_back(packed);
      if (Cell* c = const_cast<Cell*>(find(l, key)))
        c->log_odds = std::min(c->log_odds + config_.hit_log_odds, config_.max_log_odds);
    }
    for (const ScanBeam& b : beams) traverse_misses(l, b.origin, b.point, hit_keys);
  }
}

void SurfelMap::traverse_misses(int level, const Eigen::Vector3d& from, const Eigen::Vector3d& to,
                                const std::vector<std::uint64_t>& hit_cells) {
  const double size = cell_size(level);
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
  const int max_steps = 3 * 2 * config_.half_cells * 4;
  for (int n = 0; n < max_steps && cell != end; ++n) {
    if (in_window(level, cell)) {
      Cell* c = const_cast<Cell*>(find(level, cell));
      if (c && !std::binary_search(hit_cells.begin(), hit_cells.end(), pack(cell))) {
        c->log_odds += config_.miss_log_odds;
        if (c->log_odds <= config_.min_log_odds) {
          reset(*c, cell);  // free: its points were something that has gone
          c->log_odds = config_.min_log_odds;
        }
      }
    }
    int a = 0;
    if (t_max[1] < t_max[a]) a = 1;
    if (t_max[2] < t_max[a]) a = 2;
    if (t_max[a] > 1.0) break;  // past the end point
    cell[a] += step[a];
    t_max[a] += t_delta[a];
  }
}

}  // namespace crossbench::mapping
