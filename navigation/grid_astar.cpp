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
using OpenList = std::priority_queue<Open, std::vector<Open>, std::greater<Open>>;

// Takes the best node not yet closed off the open list into `top`, closes and counts it;
// false when the list is empty.
bool next_to_expand(OpenList& open, std::vector<std::uint8_t>& closed, std::size_t& expanded,
                    Open& top) {
  while (!open.empty()) {
    top = open.top();
    open.pop();
    if (closed[top.index]) continue;
    closed[top.index] = 1;
    ++expanded;
    return true;
  }
  return false;
}

// A step's length in cells along heading k: diagonals are sqrt(2).
double step_length(int k) { return k % 2 ? std::sqrt(2.0) : 1.0; }

// The map in window order with a border of cells that allow nothing: a step is one offset,
// with no window test or storage index per neighbour.
struct PaddedMap {
  explicit PaddedMap(const CostMap& map) : w(map.window()), pw(w.cells() + 2) {
    const std::size_t n = static_cast<std::size_t>(pw) * pw;
    cost.assign(n, kLethal);
    allowed.assign(n, 0);
    const std::span<const float> stored_cost = map.stored_costs();
    const std::span<const std::uint8_t> stored_allowed = map.stored_headings();
    w.for_each_position([&](int i, int j, std::size_t s) {
      const std::size_t p = static_cast<std::size_t>(j + 1) * pw + (i + 1);
      cost[p] = stored_cost[s];
      allowed[p] = stored_allowed[s];
    });
    for (int k = 0; k < 8; ++k)
      offset[k] = kStep[k][0] + static_cast<std::ptrdiff_t>(kStep[k][1]) * pw;
  }
  std::size_t size() const { return static_cast<std::size_t>(pw) * pw; }
  std::uint32_t position(mapping::CellIndex c) const {
    return static_cast<std::uint32_t>((c.y - w.origin().y + 1) * pw + (c.x - w.origin().x + 1));
  }
  mapping::CellIndex cell(std::uint32_t p) const {
    return mapping::CellIndex{w.origin().x + static_cast<std::int32_t>(p % pw) - 1,
                              w.origin().y + static_cast<std::int32_t>(p / pw) - 1};
  }

  const mapping::GridWindow& w;
  const int pw;
  std::vector<float> cost;
  std::vector<std::uint8_t> allowed;
  std::ptrdiff_t offset[8];
};

double path_length(const std::vector<mapping::CellIndex>& cells, double res) {
  double length = 0.0;
  for (std::size_t i = 1; i < cells.size(); ++i)
    length += std::hypot(cells[i].x - cells[i - 1].x, cells[i].y - cells[i - 1].y) * res;
  return length;
}

}  // namespace

std::optional<GridPath> plan_grid_path(const CostMap& map, mapping::CellIndex start,
                                       mapping::CellIndex goal, const AStarOptions& options) {
  const mapping::GridWindow& w = map.window();
  if (!w.contains(start) || !w.contains(goal) || std::isinf(map.cost(goal))) return std::nullopt;
  const double res = w.resolution();
  const PaddedMap m(map);
  const std::size_t n = m.size();
  const std::vector<float>& cost = m.cost;
  const std::vector<std::uint8_t>& allowed = m.allowed;
  std::vector<double> g(n, std::numeric_limits<double>::infinity());
  std::vector<std::int32_t> parent(n, -1);
  std::vector<std::uint8_t> closed(n, 0);
  OpenList open;
  const auto h = [&](mapping::CellIndex c) {
    return options.dijkstra ? 0.0 : octile(c, goal) * res;
  };
  const std::uint32_t s = m.position(start);
  const std::uint32_t t = m.position(goal);
  g[s] = 0.0;
  open.push({h(start), 0.0, s});
  GridPath path;
  Open top;
  while (next_to_expand(open, closed, path.expanded, top)) {
    if (top.index == t) break;
    if (options.max_expansions > 0 && path.expanded >= options.max_expansions) return std::nullopt;
    const mapping::CellIndex c = m.cell(top.index);
    for (int k = 0; k < 8; ++k) {
      const auto qi = static_cast<std::uint32_t>(top.index + m.offset[k]);
      if (!((allowed[qi] >> k) & 1)) continue;
      const float step_cost = cost[qi];
      if (std::isinf(step_cost)) continue;
      if (closed[qi]) continue;
      const double step = step_length(k) * res * (1.0 + step_cost);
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
    path.cells.push_back(m.cell(static_cast<std::uint32_t>(i)));
  std::reverse(path.cells.begin(), path.cells.end());
  path.cost = g[t];
  path.length_m = path_length(path.cells, res);
  return path;
}

std::optional<GridPath> plan_heading_path(const CostMap& map, mapping::CellIndex start,
                                          int start_heading, mapping::CellIndex goal,
                                          double turn_cost_m, const AStarOptions& options) {
  const mapping::GridWindow& w = map.window();
  if (!w.contains(start) || !w.contains(goal) || std::isinf(map.cost(goal))) return std::nullopt;
  const double res = w.resolution();
  PaddedMap m(map);
  const std::uint32_t s_cell = m.position(start);
  m.allowed[s_cell] |= static_cast<std::uint8_t>(1u << start_heading);
  // State = position * 8 + heading.
  const std::size_t n = m.size() * 8;
  std::vector<double> g(n, std::numeric_limits<double>::infinity());
  std::vector<std::int32_t> parent(n, -1);
  std::vector<std::uint8_t> closed(n, 0);
  OpenList open;
  const auto h = [&](std::uint32_t p) {
    return options.dijkstra ? 0.0 : octile(m.cell(p), goal) * res;
  };
  const std::uint32_t t_cell = m.position(goal);
  const auto s = static_cast<std::uint32_t>(s_cell * 8 + start_heading);
  g[s] = 0.0;
  open.push({h(s_cell), 0.0, s});
  GridPath path;
  std::int64_t reached = -1;
  const auto relax = [&](const Open& from, std::uint32_t to, double step, std::uint32_t to_cell) {
    if (closed[to]) return;
    const double gq = from.g + step;
    if (gq < g[to]) {
      g[to] = gq;
      parent[to] = static_cast<std::int32_t>(from.index);
      open.push({gq + h(to_cell), gq, to});
    }
  };
  Open top;
  while (next_to_expand(open, closed, path.expanded, top)) {
    const std::uint32_t p = top.index / 8;
    const int k = static_cast<int>(top.index % 8);
    if (p == t_cell) {
      reached = top.index;
      break;
    }
    if (options.max_expansions > 0 && path.expanded >= options.max_expansions) return std::nullopt;
    // Ahead, along the heading.
    const auto q = static_cast<std::uint32_t>(p + m.offset[k]);
    if (((m.allowed[q] >> k) & 1) && !std::isinf(m.cost[q]))
      relax(top, q * 8 + static_cast<std::uint32_t>(k), step_length(k) * res * (1.0 + m.cost[q]),
            q);
    // A turn in place by 45 deg either way, into a heading this cell allows.
    for (const int turn : {1, 7}) {
      const int k2 = (k + turn) % 8;
      if ((m.allowed[p] >> k2) & 1)
        relax(top, p * 8 + static_cast<std::uint32_t>(k2), turn_cost_m * (1.0 + m.cost[p]), p);
    }
  }
  if (reached < 0) return std::nullopt;
  for (std::int64_t i = reached; i >= 0; i = parent[i]) {
    const mapping::CellIndex c = m.cell(static_cast<std::uint32_t>(i / 8));
    if (path.cells.empty() || !(path.cells.back() == c)) path.cells.push_back(c);
  }
  std::reverse(path.cells.begin(), path.cells.end());
  path.cost = g[static_cast<std::size_t>(reached)];
  path.length_m = path_length(path.cells, res);
  return path;
}

namespace {
int step_heading(mapping::CellIndex from, mapping::CellIndex to) {
  for (int j = 0; j < 8; ++j)
    if (kStep[j][0] == to.x - from.x && kStep[j][1] == to.y - from.y) return j;
  return -1;
}
}  // namespace

bool turns_through_forbidden(const CostMap& map, const std::vector<mapping::CellIndex>& cells,
                             int start_heading) {
  int heading = start_heading;
  for (std::size_t i = 0; i + 1 < cells.size(); ++i) {
    const int next = step_heading(cells[i], cells[i + 1]);
    if (next < 0) return true;
    // Either way round, every heading swept after the first must be allowed where it turns
    // (at the start the robot already stands in its heading).
    bool one_way_clear = false;
    for (const int dir : {1, 7}) {
      bool clear = true;
      for (int k = heading; k != next && clear;) {
        k = (k + dir) % 8;
        clear = map.allows(cells[i], k);
      }
      one_way_clear = one_way_clear || clear;
    }
    if (!one_way_clear) return true;
    heading = next;
  }
  return false;
}

std::optional<double> grid_path_cost(const CostMap& map,
                                     const std::vector<mapping::CellIndex>& cells) {
  double total = 0.0;
  const double res = map.window().resolution();
  for (std::size_t i = 1; i < cells.size(); ++i) {
    const int k = step_heading(cells[i - 1], cells[i]);
    if (k < 0 || !map.allows(cells[i], k)) return std::nullopt;
    const float cost = map.cost(cells[i]);
    if (std::isinf(cost)) return std::nullopt;
    total += step_length(k) * res * (1.0 + cost);
  }
  return total;
}

}  // namespace crossbench::navigation
