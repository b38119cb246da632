#pragma once
// A grid of heights with its georeferencing, as elevation files give it (GeoTIFF, PNG): the
// coordinates of the top-left pixel's centre and the step per column and per row (a north-up
// raster's rows run south, dy < 0). No-data pixels are NaN.
#include <Eigen/Core>
#include <cstddef>
#include <vector>

namespace crossbench::sim {

struct ElevationRaster {
  int width = 0;
  int height = 0;
  double x0 = 0.0, y0 = 0.0;   // [m] centre of pixel (column 0, row 0)
  double dx = 1.0, dy = -1.0;  // [m] per column, per row
  std::vector<float> heights;  // row-major, top row first

  float at(int column, int row) const {
    return heights[static_cast<std::size_t>(row) * width + column];
  }
  Eigen::Vector2d centre() const {
    return {x0 + 0.5 * (width - 1) * dx, y0 + 0.5 * (height - 1) * dy};
  }
  std::size_t no_data_count() const;
  // Gives each no-data pixel the height of its nearest valid pixel (4-connected breadth
  // first), so that holes and a ragged border become plateaus rather than cliffs to zero.
  // Returns false when no pixel is valid.
  bool fill_no_data();
  // Bilinear between pixel centres; beyond the outermost centres the edge pixels continue.
  double sample(const Eigen::Vector2d& p) const;
};

}  // namespace crossbench::sim
