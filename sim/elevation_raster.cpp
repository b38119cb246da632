#include "sim/elevation_raster.hpp"

#include <algorithm>
#include <cmath>
#include <deque>

namespace crossbench::sim {

std::size_t ElevationRaster::no_data_count() const {
  return static_cast<std::size_t>(
      std::count_if(heights.begin(), heights.end(), [](float h) { return std::isnan(h); }));
}

bool ElevationRaster::fill_no_data() {
  std::deque<std::size_t> frontier;
  for (std::size_t i = 0; i < heights.size(); ++i)
    if (!std::isnan(heights[i])) frontier.push_back(i);
  if (frontier.empty()) return false;
  while (!frontier.empty()) {
    const std::size_t i = frontier.front();
    frontier.pop_front();
    const int c = static_cast<int>(i % width), r = static_cast<int>(i / width);
    const int neighbours[4][2] = {{c - 1, r}, {c + 1, r}, {c, r - 1}, {c, r + 1}};
    for (const auto& n : neighbours) {
      if (n[0] < 0 || n[1] < 0 || n[0] >= width || n[1] >= height) continue;
      const std::size_t j = static_cast<std::size_t>(n[1]) * width + n[0];
      if (!std::isnan(heights[j])) continue;
      heights[j] = heights[i];
      frontier.push_back(j);
    }
  }
  return true;
}

double ElevationRaster::sample(const Eigen::Vector2d& p) const {
  const double u = std::clamp((p.x() - x0) / dx, 0.0, width - 1.0);
  const double v = std::clamp((p.y() - y0) / dy, 0.0, height - 1.0);
  const int c = std::min(static_cast<int>(u), width - 2);
  const int r = std::min(static_cast<int>(v), height - 2);
  const double fu = u - c, fv = v - r;
  const double top = at(c, r) + fu * (at(c + 1, r) - at(c, r));
  const double bottom = at(c, r + 1) + fu * (at(c + 1, r + 1) - at(c, r + 1));
  return top + fv * (bottom - top);
}

}  // namespace crossbench::sim
