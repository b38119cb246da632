#include "tools/map_truth.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "mapping/crossability_sweep.hpp"

namespace crossbench::tools {

namespace {
// Rasterizes triangles [first, last) of the mesh: each cell centre inside a triangle's
// footprint takes the triangle's height there if it is higher than what the cell holds.
void rasterize(const robot::TriangleMesh& mesh, std::size_t first, std::size_t last,
               const mapping::GridWindow& w, std::vector<float>& height,
               std::vector<std::uint8_t>& hit) {
  const double res = w.resolution();
  for (std::size_t t = first; t < last; ++t) {
    const auto& tri = mesh.triangles[t];
    const Eigen::Vector3d a = mesh.vertices[tri[0]].cast<double>(),
                          b = mesh.vertices[tri[1]].cast<double>(),
                          c = mesh.vertices[tri[2]].cast<double>();
    const double det = (b.x() - a.x()) * (c.y() - a.y()) - (c.x() - a.x()) * (b.y() - a.y());
    if (std::abs(det) < 1e-12) continue;  // vertical: seen from above it has no area
    const int x0 = static_cast<int>(std::floor(std::min({a.x(), b.x(), c.x()}) / res - 0.5));
    const int x1 = static_cast<int>(std::ceil(std::max({a.x(), b.x(), c.x()}) / res - 0.5));
    const int y0 = static_cast<int>(std::floor(std::min({a.y(), b.y(), c.y()}) / res - 0.5));
    const int y1 = static_cast<int>(std::ceil(std::max({a.y(), b.y(), c.y()}) / res - 0.5));
    for (int y = y0; y <= y1; ++y) {
      for (int x = x0; x <= x1; ++x) {
        const mapping::CellIndex cell{x, y};
        if (!w.contains(cell)) continue;
        const Eigen::Vector2d p = w.centre_of(cell);
        const double u =
            ((b.x() - p.x()) * (c.y() - p.y()) - (c.x() - p.x()) * (b.y() - p.y())) / det;
        const double v =
            ((c.x() - p.x()) * (a.y() - p.y()) - (a.x() - p.x()) * (c.y() - p.y())) / det;
        const double s = 1.0 - u - v;
        if (u < -1e-9 || v < -1e-9 || s < -1e-9) continue;
        const float z = static_cast<float>(u * a.z() + v * b.z() + s * c.z());
        const std::size_t i = w.index(cell);
        if (!hit[i] || z > height[i]) height[i] = z;
        hit[i] = 1;
      }
    }
  }
}
}  // namespace

MapTruth true_heights(const sim::World& world, const mapping::GridWindow& window) {
  MapTruth truth(window);
  const auto& mesh = world.static_mesh();
  const std::size_t terrain_triangles = world.terrain_triangle_count();
  std::vector<std::uint8_t> hit(window.cell_count(), 0);
  rasterize(mesh, 0, terrain_triangles, window, truth.ground, hit);
  truth.top.height = truth.ground;
  rasterize(mesh, terrain_triangles, mesh.triangles.size(), window, truth.top.height, hit);
  for (std::size_t i = 0; i < hit.size(); ++i) {
    truth.top.state[i] = hit[i] ? mapping::HeightState::kKnown : mapping::HeightState::kUnknown;
  }
  return truth;
}

std::vector<float> lowest_ground(const MapTruth& truth, double radius_m) {
  // The lowest of the cell and the samples every second cell of the square about it, as a
  // minimum over rows of the minimum along each: the samples that lie in the window are a
  // product of columns and rows, so the two passes give the square's minimum exactly, at
  // 2 (r + 1) reads a cell instead of (r + 1)^2.
  const mapping::GridWindow& w = truth.top.window;
  const int relief = static_cast<int>(std::lround(radius_m / w.resolution()));
  const int n = w.cells();
  const auto at = [&](const std::vector<float>& v, int i, int j) -> float {
    return v[w.index(w.at(i, j))];
  };
  // Along x: row-wise minima of the samples i + dx, dx = -relief, -relief + 2, ..., relief.
  std::vector<float> along(truth.ground.size(), std::numeric_limits<float>::infinity());
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      float low = std::numeric_limits<float>::infinity();
      for (int dx = -relief; dx <= relief; dx += 2) {
        if (i + dx >= 0 && i + dx < n) low = std::min(low, at(truth.ground, i + dx, j));
      }
      along[w.index(w.at(i, j))] = low;
    }
  }
  std::vector<float> lowest(truth.ground.size(), 0.f);
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      float low = at(truth.ground, i, j);
      for (int dy = -relief; dy <= relief; dy += 2) {
        if (j + dy >= 0 && j + dy < n) low = std::min(low, at(along, i, j + dy));
      }
      lowest[w.index(w.at(i, j))] = low;
    }
  }
  return lowest;
}

MapMetrics map_metrics(mapping::MapBuilder& maps, const sim::World& world,
                       const std::vector<Eigen::Vector2d>& path, double coverage_radius_m) {
  MapMetrics m;
  m.coverage_radius_m = coverage_radius_m;
  const mapping::HeightGrid& est = maps.composite_elevation().grid();
  const mapping::OccupancyGrid& occupancy = maps.composite_occupancy().grid();
  const auto& config = maps.config();
  const mapping::GridWindow& w = est.window;
  // Truth only where the composite knows something, plus the crossability baselines.
  int lo_x = std::numeric_limits<int>::max(), lo_y = lo_x, hi_x = std::numeric_limits<int>::min(),
      hi_y = hi_x;
  std::size_t known = 0;
  for (int j = 0; j < w.cells(); ++j) {
    for (int i = 0; i < w.cells(); ++i) {
      const mapping::CellIndex c = w.at(i, j);
      if (est.state[w.index(c)] == mapping::HeightState::kUnknown) continue;
      ++known;
      lo_x = std::min(lo_x, c.x), hi_x = std::max(hi_x, c.x);
      lo_y = std::min(lo_y, c.y), hi_y = std::max(hi_y, c.y);
    }
  }
  m.known_area_m2 = known * w.resolution() * w.resolution();
  if (known == 0) return m;
  const int margin =
      static_cast<int>(std::ceil(config.limits.baseline_across_m / w.resolution())) + 2;
  const int side = std::max(hi_x - lo_x, hi_y - lo_y) + 2 * margin + 1;
  const Eigen::Vector2d centre((lo_x + hi_x + 1) * 0.5 * w.resolution(),
                               (lo_y + hi_y + 1) * 0.5 * w.resolution());
  const mapping::GridWindow tw(w.resolution(), side, centre);
  const MapTruth truth = true_heights(world, tw);

  // Truly occupied: a static surface in the obstacle band above the lowest ground nearby.
  const std::vector<float> lowest = lowest_ground(truth, MapMetrics::kReliefRadius);
  // Cells within kEdgeMargin of an obstacle: range noise spreads an obstacle's returns over
  // them (the taller surface wins a cell), so they are kept out of the ground figure.
  const int edge = static_cast<int>(std::lround(MapMetrics::kEdgeMargin / w.resolution()));
  std::vector<std::uint8_t> near_obstacle(truth.ground.size(), 0);
  for (int j = 0; j < tw.cells(); ++j) {
    for (int i = 0; i < tw.cells(); ++i) {
      const mapping::CellIndex c = tw.at(i, j);
      if (truth.top.height[tw.index(c)] - lowest[tw.index(c)] <
          config.occupancy.obstacle_min_height_m)
        continue;
      for (int dy = -edge; dy <= edge; ++dy) {
        for (int dx = -edge; dx <= edge; ++dx) {
          const mapping::CellIndex q{c.x + dx, c.y + dy};
          if (tw.contains(q)) near_obstacle[tw.index(q)] = 1;
        }
      }
    }
  }
  const mapping::CrossabilityMap& crossability = maps.composite_crossability();
  const mapping::CrossabilityMap::Rules rules(w.resolution(), config.limits);
  // The true crossability of the whole compared rectangle in one sweep (the same bits as
  // evaluating each cell alone).
  std::vector<std::uint16_t> true_crossability;
  mapping::evaluate_rectangle(truth.top, rules, mapping::CellIndex{lo_x, lo_y}, hi_x - lo_x + 1,
                              hi_y - lo_y + 1, true_crossability);
  double sum2 = 0.0, sum_abs = 0.0, sum = 0.0, ground2 = 0.0;
  std::size_t decided = 0, agreed = 0;
  for (int y = lo_y; y <= hi_y; ++y) {
    for (int x = lo_x; x <= hi_x; ++x) {
      const mapping::CellIndex c{x, y};
      const std::size_t i = w.index(c), t = tw.index(c);
      if (truth.top.state[t] != mapping::HeightState::kKnown) continue;
      // Anything that rises into the band fills it from its foot up (the world's static
      // surfaces have no overhangs seen from above).
      const double rise = truth.top.height[t] - lowest[t];
      const bool occupied = rise >= config.occupancy.obstacle_min_height_m;
      if (est.state[i] == mapping::HeightState::kKnown) {
        const double e = est.height[i] - truth.top.height[t];
        sum2 += e * e;
        sum_abs += std::abs(e);
        sum += e;
        ++m.elevation_cells;
        if (!near_obstacle[t]) {
          ground2 += e * e;
          ++m.ground_cells;
        }
      }
      // Within one cell: an obstacle's edge falls inside a cell, and range noise moves its
      // returns by about a cell.
      const auto any_within_one = [&](auto&& predicate) {
        for (int dy = -1; dy <= 1; ++dy) {
          for (int dx = -1; dx <= 1; ++dx) {
            if (predicate(mapping::CellIndex{c.x + dx, c.y + dy})) return true;
          }
        }
        return false;
      };
      const auto truly_occupied = [&](mapping::CellIndex q) {
        return tw.contains(q) && truth.top.height[tw.index(q)] - lowest[tw.index(q)] >=
                                     config.occupancy.obstacle_min_height_m;
      };
      const auto mapped_occupied = [&](mapping::CellIndex q) {
        return w.contains(q) &&
               occupancy.state(q, config.occupancy) == mapping::CellState::kOccupied;
      };
      switch (occupancy.state(c, config.occupancy)) {
        case mapping::CellState::kOccupied:
          (any_within_one(truly_occupied) ? m.occupied_true_positive : m.occupied_false_positive)++;
          break;
        case mapping::CellState::kFree:
          if (occupied && !any_within_one(mapped_occupied)) {
            ++m.occupied_false_negative;
          } else if (!occupied) {
            ++m.free_true;
          }
          break;
        default:
          break;
      }
      if (est.state[i] == mapping::HeightState::kUnknown) continue;
      const std::uint16_t true_bits =
          true_crossability[static_cast<std::size_t>(y - lo_y) * (hi_x - lo_x + 1) + (x - lo_x)];
      for (int h = 0; h < mapping::kHeadings; ++h) {
        const int truth_code = (true_bits >> (2 * h)) & 3;
        if (truth_code == 0) continue;
        const int est_code = static_cast<int>(crossability.at(c, h));
        ++m.crossability[truth_code - 1][est_code];
        if (est_code != 0) {
          ++decided;
          agreed += est_code == truth_code;
        }
      }
    }
  }
  if (m.elevation_cells > 0) {
    m.elevation_rmse_m = std::sqrt(sum2 / m.elevation_cells);
    m.elevation_mean_abs_m = sum_abs / m.elevation_cells;
    m.elevation_mean_error_m = sum / m.elevation_cells;
  }
  if (m.ground_cells > 0) {
    m.ground_elevation_rmse_m = std::sqrt(ground2 / m.ground_cells);
  }
  const double tp = double(m.occupied_true_positive);
  if (tp + m.occupied_false_positive > 0)
    m.occupancy_precision = tp / (tp + m.occupied_false_positive);
  if (tp + m.occupied_false_negative > 0)
    m.occupancy_recall = tp / (tp + m.occupied_false_negative);
  if (decided > 0) m.crossability_agreement = double(agreed) / decided;

  // Coverage near the path: cells within the radius of any path sample.
  std::vector<std::uint8_t> near(w.cell_count(), 0);
  const int r = static_cast<int>(std::ceil(coverage_radius_m / w.resolution()));
  std::size_t near_cells = 0, near_known = 0;
  for (std::size_t k = 0; k < path.size(); ++k) {
    if (k > 0 && (path[k] - path[k - 1]).norm() < 0.25 && k + 1 < path.size()) continue;
    const mapping::CellIndex pc = w.cell_of(path[k].x(), path[k].y());
    for (int dy = -r; dy <= r; ++dy) {
      for (int dx = -r; dx <= r; ++dx) {
        if (dx * dx + dy * dy > r * r) continue;
        const mapping::CellIndex c{pc.x + dx, pc.y + dy};
        if (!w.contains(c)) continue;
        const std::size_t i = w.index(c);
        if (near[i]) continue;
        near[i] = 1;
        ++near_cells;
        near_known += est.state[i] != mapping::HeightState::kUnknown;
      }
    }
  }
  if (near_cells > 0) m.coverage_near_path = double(near_known) / near_cells;
  return m;
}

}  // namespace crossbench::tools
