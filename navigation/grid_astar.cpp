#include "navigation/grid_astar.hpp"

#include <algorithm>
#include <cmath>
#include <queue>
#include <span>

namespace crossbench::navigation {

namespace {
// Headings 0..7 as the crossability maps number them: +x, then counter-clockwise by 45 deg.
constexpr int kStep[8][2] = {{1, 0}, {1, 1}, {0, 1}, {-1, 1}, {-1, 0}, {-1, -1}, {0, -1}, {1, -1}};

double octile(mapping::CellIndex a, mapping::CellIndex b) {
  const double dx = std::abs(a.x - b.x), dy = std::abs(a.y - b.y);
  return (std::max(dx, dy) + (std::sqrt(2.0) - 1.0) * std::min(dx, dy));
}

struct Open {
  double f;
  double g;
  std::uint32_t index;
  bool operator>(const Open& o) const { return f > o.f || (f == o.f && g < o.g); }
};
}  // namespace

std::optional<GridPath> plan_grid_path(const CostMap& map, mapping::CellIndex start,
                                       mapping::CellIndex goal, const AStarOptions& options) {
  const mapping::GridWindow& w = map.window();
  if (!w.contains(start) || !w.contains(goal) || std::isinf(map.cost(goal))) return std::nullopt;
  const double res = w.resolution();
  // The map in window order with a border of cells that allow nothing: a step is one offset,
  // with no window test or storage index per neighbour.
  const int pw = w.cells() + 2;
  const std::size_t n = static_cast<std::size_t>(pw) * pw;
  std::vector<float> cost(n, kLethal);
  std::vector<std::uint8_t> allowed(n, 0);
  const std::span<const float> stored_cost = map.stored_costs();
  const std::span<const std::uint8_t> stored_allowed = map.stored_headings();
  w.for_each_position([&](int i, int j, std::size_t s) {
    const std::size_t p = static_cast<std::size_t>(j + 1) * pw + (i + 1);
    cost[p] = stored_cost[s];
    allowed[p] = stored_allowed[s];
  });
  std::ptrdiff_t offset[8];
  for (int k = 0; k < 8; ++k)
    offset[k] = kStep[k][0] + static_cast<std::ptrdiff_t>(kStep[k][1]) * pw;
  const auto position = [&](mapping::CellIndex c) {
    return static_cast<std::uint32_t>((c.y - w.origin().y + 1) * pw + (c.x - w.origin().x + 1));
  };
  const auto cell = [&](std::uint32_t p) {
    return mapping::CellIndex{w.origin().x + static_cast<std::int32_t>(p % pw) - 1,
                              w.origin().y + static_cast<std::int32_t>(p / pw) - 1};
  };
  std::vector<double> g(n, std::numeric_limits<double>::infinity());
  std::vector<std::int32_t> parent(n, -1);
  std::vector<std::uint8_t> closed(n, 0);
  std::priority_queue<Open, std::vector<Open>, std::greater<Open>> open;
  const auto h = [&](mapping::CellIndex c) {
    return options.dijkstra ? 0.0 : octile(c, goal) * res;
  };
  const std::uint32_t s = position(start);
  const std::uint32_t t = position(goal);
  g[s] = 0.0;
  open.push({h(start), 0.0, s});
  GridPath path;
  while (!open.empty()) {
    const Open top = open.top();
    open.pop();
    if (closed[top.index]) continue;
    closed[top.index] = 1;
    ++path.expanded;
    if (top.index == t) break;
    if (options.max_expansions > 0 && path.expanded >= options.max_expansions) return std::nullopt;
    const mapping::CellIndex c = cell(top.index);
    for (int k = 0; k < 8; ++k) {
      const auto qi = static_cast<std::uint32_t>(top.index + offset[k]);
      if (!((allowed[qi] >> k) & 1)) continue;
      const float step_cost = cost[qi];
      if (std::isinf(step_cost)) continue;
      if (closed[qi]) continue;
      const double step = (k % 2 ? std::sqrt(2.0) : 1.0) * res * (1.0 + step_cost);
      const double gq = top.g + step;
      if (gq < g[qi]) {
        g[qi] = gq;
        parent[qi] = static_cast<std::int32_t>(top.index);
        open.push({gq + h({c.x + kStep[k][0], c.y + kStep[k][1]}), gq, qi});
      }
    }
  }
  if (!closed[t]) return std::nullopt;
  for (std::int64_t i = t; i >= 0; i = parent[i])
    path.cells.push_back(cell(static_cast<std::uint32_t>(i)));
  std::reverse(path.cells.begin(), path.cells.end());
  path.cost = g[t];
  for (std::size_t i = 1; i < path.cells.size(); ++i) {
    const double dx = path.cells[i].x - path.cells[i - 1].x,
                 dy = path.cells[i].y - path.cells[i - 1].y;
    path.length_m += std::hypot(dx, dy) * res;
  }
  return path;
}

std::optional<double> grid_path_cost(const CostMap& map,
                                     const std::vector<mapping::CellIndex>& cells) {
  double total = 0.0;
  const double res = map.window().resolution();
  for (std::size_t i = 1; i < cells.size(); ++i) {
    const int dx = cells[i].x - cells[i - 1].x, dy = cells[i].y - cells[i - 1].y;
    int k = -1;
    for (int j = 0; j < 8; ++j) {
      if (kStep[j][0] == dx && kStep[j][1] == dy) k = j;
    }
    if (k < 0 || !map.allows(cells[i], k)) return std::nullopt;
    const float cost = map.cost(cells[i]);
    if (std::isinf(cost)) return std::nullopt;
    total += (k % 2 ? std::sqrt(2.0) : 1.0) * res * (1.0 + cost);
  }
  return total;
}

}  // namespace crossbench::navigation
