#include "tools/prior_map.hpp"

#include <algorithm>
#include <cmath>

namespace crossbench::tools {

mapping::HeightGrid prior_map_from_terrain(const sim::Heightfield& terrain, double cell_m) {
  const Eigen::Vector2d lo = terrain.origin(), hi = terrain.max_corner();
  const double span = std::max(hi.x() - lo.x(), hi.y() - lo.y());
  const int cells = static_cast<int>(std::ceil(span / cell_m)) + 1;
  mapping::HeightGrid prior(mapping::GridWindow(cell_m, cells, 0.5 * (lo + hi)));
  const mapping::GridWindow& w = prior.window;
  const double r = terrain.resolution();
  w.for_each_position([&](int i, int j, std::size_t s) {
    const Eigen::Vector2d c = w.centre_of(w.at(i, j));
    const Eigen::Vector2d a = c - Eigen::Vector2d::Constant(0.5 * cell_m);
    const Eigen::Vector2d b = c + Eigen::Vector2d::Constant(0.5 * cell_m);
    if (a.x() < lo.x() || a.y() < lo.y() || b.x() > hi.x() || b.y() > hi.y()) return;
    double sum = 0.0;
    int n = 0;
    for (int iy = static_cast<int>(std::ceil((a.y() - lo.y()) / r));
         iy < terrain.ny() && terrain.node(0, iy).y() < b.y(); ++iy)
      for (int ix = static_cast<int>(std::ceil((a.x() - lo.x()) / r));
           ix < terrain.nx() && terrain.node(ix, 0).x() < b.x(); ++ix) {
        sum += terrain.at(ix, iy);
        ++n;
      }
    if (n == 0) return;
    prior.height[s] = static_cast<float>(sum / n);
    prior.state[s] = mapping::HeightState::kKnown;
  });
  return prior;
}

}  // namespace crossbench::tools
