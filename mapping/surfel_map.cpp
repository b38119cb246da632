#include "mapping/surfel_map.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace crossbench::mapping {

namespace {

int wrap(int v, int side) {
  const int m = v % side;
  return m < 0 ? m + side : m;
}

}  // namespace

SurfelMap::SurfelMap(const SurfelMapConfig& config, const Eigen::Vector3d& centre)
    : config_(config), side_(2 * config.half_cells) {
  if (config.levels < 1 || config.levels > 16)
    throw std::invalid_argument("surfel map: levels must be 1..16, not " +
                                std::to_string(config.levels));
  if (config.half_cells < 1 || config.half_cells > 256)
    throw std::invalid_argument("surfel map: half_cells must be 1..256");
  if (!(config.finest_cell_m > 0.0) || !std::isfinite(config.finest_cell_m))
    throw std::invalid_argument("surfel map: finest_cell_m must be positive");
  if (config.max_points_per_cell < 0 || config.min_surfel_points < 3)
    throw std::invalid_argument(
        "surfel map: max_points_per_cell must be >= 0 and min_surfel_points >= 3");
  if (config.max_points_per_cell > 0 && config.max_points_per_cell < config.min_surfel_points)
    throw std::invalid_argument(
        "surfel map: max_points_per_cell is below min_surfel_points: no surfel could form");
  levels_.resize(static_cast<std::size_t>(config.levels));
  const std::size_t slots = static_cast<std::size_t>(side_) * side_ * side_;
  for (int l = 0; l < config.levels; ++l) {
    Level& level = levels_[static_cast<std::size_t>(l)];
    level.size = config.finest_cell_m * std::ldexp(1.0, l);
    level.inverse_size = 1.0 / level.size;
    level.slot.assign(slots, -1);
  }
  recentre(centre);
}

namespace {
// floor() for the cell indices. Without SSE4.1's roundsd, std::floor inlines as a longer
// sequence that serves every double; the indices of every point and beam end at every level
// go through here, and they fit an int (update_occupancy: 4.3 against 4.7 ms).
int floor_to_int(double v) {
  const int i = static_cast<int>(v);
  return i - static_cast<int>(v < static_cast<double>(i));
}
}  // namespace

Eigen::Vector3i SurfelMap::cell_of(int level, const Eigen::Vector3d& p) const {
  const double inv = levels_[static_cast<std::size_t>(level)].inverse_size;
  return {floor_to_int(p.x() * inv), floor_to_int(p.y() * inv), floor_to_int(p.z() * inv)};
}

bool SurfelMap::in_window(int level, const Eigen::Vector3i& cell) const {
  const Eigen::Vector3i d = cell - levels_[static_cast<std::size_t>(level)].origin;
  return static_cast<unsigned>(d.x()) < static_cast<unsigned>(side_) &&
         static_cast<unsigned>(d.y()) < static_cast<unsigned>(side_) &&
         static_cast<unsigned>(d.z()) < static_cast<unsigned>(side_);
}

bool SurfelMap::covered_by_finer(int level, const Eigen::Vector3i& cell) const {
  if (level == 0) return false;
  // Cell k of this level spans cells 2k and 2k + 1 of the finer one.
  return in_window(level - 1, 2 * cell) && in_window(level - 1, 2 * cell + Eigen::Vector3i::Ones());
}

void SurfelMap::recentre(const Eigen::Vector3d& centre) {
  for (int l = 0; l < config_.levels; ++l) {
    Level& lv = levels_[static_cast<std::size_t>(l)];
    const Eigen::Vector3i origin =
        cell_of(l, centre) - Eigen::Vector3i::Constant(config_.half_cells);
    if (origin == lv.origin && !lv.cells.empty()) continue;
    lv.origin = origin;
    lv.origin_slot = {wrap(origin.x(), side_), wrap(origin.y(), side_), wrap(origin.z(), side_)};
    // What left the window is forgotten, so that it cannot come back when the window does.
    // The slot table and the cells' storage stay; only the departed cells are emptied.
    for (Cell& c : lv.cells)
      if ((c.count > 0 || c.log_odds != 0.f) && !in_window(l, c.key)) reset(c, c.key);
  }
}

void SurfelMap::reset(Cell& cell, const Eigen::Vector3i& key) {
  cell.key = key;
  cell.sum.setZero();
  cell.sum_outer.setZero();
  cell.sum_noise.setZero();
  cell.count = 0;
  cell.log_odds = 0.f;
  cell.next = 0;
  cell.points.clear();
}

const SurfelMap::Cell* SurfelMap::find(int level, const Eigen::Vector3i& cell) const {
  if (!in_window(level, cell)) return nullptr;
  const Level& lv = levels_[static_cast<std::size_t>(level)];
  const std::int32_t i = lv.slot[slot_of(lv, side_, cell)];
  if (i < 0) return nullptr;
  const Cell& c = lv.cells[static_cast<std::size_t>(i)];
  return c.key == cell ? &c : nullptr;  // a stale slot belongs to a cell that left
}

Eigen::Vector3d SurfelMap::centre_of(int level, const Eigen::Vector3i& cell) const {
  return (cell.cast<double>() + Eigen::Vector3d::Constant(0.5)) * cell_size(level);
}

void SurfelMap::add(Cell& cell, const Eigen::Vector3d& centre, const Eigen::Vector3f& p,
                    const Eigen::Matrix3d& noise) {
  const Eigen::Vector3d local = p.cast<double>() - centre;
  const auto capacity = static_cast<std::size_t>(config_.max_points_per_cell);
  if (capacity > 0) {
    if (cell.points.size() < capacity) {
      cell.points.push_back(p);
    } else {
      // The buffer is full: the oldest point makes room, and leaves the statistics.
      Eigen::Vector3f& old = cell.points[cell.next];
      const Eigen::Vector3d old_local = old.cast<double>() - centre;
      cell.sum -= old_local;
      cell.sum_outer -= old_local * old_local.transpose();
      // The buffer keeps no beams, so the noise sum loses an average point's share.
      cell.sum_noise *= (cell.count - 1.0) / cell.count;
      --cell.count;
      old = p;
      cell.next = static_cast<std::uint32_t>((cell.next + 1) % capacity);
    }
  }
  cell.sum += local;
  cell.sum_outer += local * local.transpose();
  cell.sum_noise += noise;
  ++cell.count;
}

SurfelMap::Cell& SurfelMap::claim(int level, const Eigen::Vector3i& key) {
  Level& lv = levels_[static_cast<std::size_t>(level)];
  std::int32_t& slot = lv.slot[slot_of(lv, side_, key)];
  if (slot < 0) {
    slot = static_cast<std::int32_t>(lv.cells.size());
    lv.cells.emplace_back();
  }
  Cell& cell = lv.cells[static_cast<std::size_t>(slot)];
  if (cell.key != key) reset(cell, key);  // empty, or left behind by a cell that scrolled out
  return cell;
}

void SurfelMap::insert(const Eigen::Vector3d& point) {
  insert(point, Eigen::Vector3d::Zero(), 0.0);
}

void SurfelMap::insert(const Eigen::Vector3d& point, const Eigen::Vector3d& beam, double sigma_m) {
  const Eigen::Matrix3d noise = sigma_m * sigma_m * beam * beam.transpose();
  const Eigen::Vector3f p = point.cast<float>();
  const Eigen::Vector3d stored = p.cast<double>();  // the statistics see what the buffer keeps
  for (int l = 0; l < config_.levels; ++l) {
    const Eigen::Vector3i key = cell_of(l, stored);
    if (!in_window(l, key)) continue;
    add(claim(l, key), centre_of(l, key), p, noise);
  }
}

bool SurfelMap::surfel(int level, const Eigen::Vector3i& cell, Surfel& out) const {
  const Cell* c = find(level, cell);
  if (!c || c->count < config_.min_surfel_points) return false;
  const double n = c->count;
  const Eigen::Vector3d mean_local = c->sum / n;
  out.mean = mean_local + centre_of(level, cell);
  // The scatter less the range noise's share, but for the uncertainty that the noise leaves
  // in the mean (1/n of it): what the surface spans, and how well its place is known. It may
  // lose positive definiteness along the normal; users shape it (registration clamps it).
  out.covariance = (c->sum_outer - n * mean_local * mean_local.transpose()) / (n - 1.0) -
                   c->sum_noise * ((n - 1.0) / (n * n));
  out.points = c->count;
  out.range_variance = c->sum_noise.trace() / n;
  out.level = level;
  out.cell = cell;
  return true;
}

std::vector<Surfel> SurfelMap::surfels(int level, bool skip_covered) const {
  std::vector<Surfel> out;
  const Level& lv = levels_[static_cast<std::size_t>(level)];
  Surfel s;
  for (const Cell& c : lv.cells) {
    // A cell whose key is out of the window, or whose slot another cell took, is stale.
    if (c.count == 0 || find(level, c.key) != &c) continue;
    if (skip_covered && covered_by_finer(level, c.key)) continue;
    if (surfel(level, c.key, s)) out.push_back(s);
  }
  return out;
}

std::vector<Surfel> SurfelMap::all_surfels() const {
  std::vector<Surfel> out;
  for (int l = 0; l < config_.levels; ++l) {
    auto level = surfels(l);
    out.insert(out.end(), level.begin(), level.end());
  }
  return out;
}

const std::vector<Eigen::Vector3f>* SurfelMap::points(int level,
                                                      const Eigen::Vector3i& cell) const {
  const Cell* c = find(level, cell);
  return c ? &c->points : nullptr;
}

std::vector<Eigen::Vector3f> SurfelMap::all_points() const {
  std::vector<Eigen::Vector3f> out;
  for (int l = 0; l < config_.levels; ++l) {
    for (const Cell& c : levels_[static_cast<std::size_t>(l)].cells) {
      if (c.count == 0 || find(l, c.key) != &c || covered_by_finer(l, c.key)) continue;
      out.insert(out.end(), c.points.begin(), c.points.end());
    }
  }
  return out;
}

float SurfelMap::log_odds(int level, const Eigen::Vector3i& cell) const {
  const Cell* c = find(level, cell);
  return c ? c->log_odds : 0.f;
}

std::size_t SurfelMap::cells_with_points(int level) const {
  std::size_t n = 0;
  for (const Cell& c : levels_[static_cast<std::size_t>(level)].cells)
    if (c.count > 0 && find(level, c.key) == &c) ++n;
  return n;
}

SurfelMap SurfelMap::statistics_copy() const {
  SurfelMapConfig config = config_;
  config.max_points_per_cell = 0;
  SurfelMap out(config);
  for (int l = 0; l < config_.levels; ++l) {
    const Level& from = levels_[static_cast<std::size_t>(l)];
    Level& to = out.levels_[static_cast<std::size_t>(l)];
    to.origin = from.origin;
    to.origin_slot = from.origin_slot;
    std::fill(to.slot.begin(), to.slot.end(), -1);
    to.cells.clear();
    for (const Cell& c : from.cells) {
      if (c.count < config_.min_surfel_points || find(l, c.key) != &c) continue;
      Cell& copy = out.claim(l, c.key);
      copy.sum = c.sum;
      copy.sum_outer = c.sum_outer;
      copy.sum_noise = c.sum_noise;
      copy.count = c.count;
    }
  }
  return out;
}

}  // namespace crossbench::mapping
