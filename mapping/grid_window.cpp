#include "mapping/grid_window.hpp"

#include <algorithm>
#include <stdexcept>

namespace crossbench::mapping {

GridWindow::GridWindow(double resolution, int cells, const Eigen::Vector2d& centre)
    : resolution_(resolution), inverse_resolution_(1.0 / resolution), cells_(cells) {
  if (!(resolution > 0.0) || cells <= 0) {
    throw std::invalid_argument("grid window needs a positive resolution and cell count");
  }
  origin_ = origin_for(centre);
  origin_col_ = wrap(origin_.x);
  origin_row_ = wrap(origin_.y);
}

CellIndex GridWindow::origin_for(const Eigen::Vector2d& centre) const {
  const CellIndex c = cell_of(centre.x(), centre.y());
  return {c.x - cells_ / 2, c.y - cells_ / 2};
}

bool GridWindow::move_origin(CellIndex target, const std::function<void(std::size_t)>& reset) {
  const int dx = target.x - origin_.x;
  const int dy = target.y - origin_.y;
  if (dx == 0 && dy == 0) return false;
  if (std::abs(dx) >= cells_ || std::abs(dy) >= cells_) {
    for (std::size_t i = 0; i < cell_count(); ++i) reset(i);
    origin_ = target;
    origin_col_ = wrap(origin_.x);
    origin_row_ = wrap(origin_.y);
    return true;
  }
  // Columns that leave: x in [old, new) when moving +x, [new + n, old + n) when moving -x.
  const int x_from = dx > 0 ? origin_.x : target.x + cells_;
  const int x_to = dx > 0 ? target.x : origin_.x + cells_;
  for (int gx = x_from; gx < x_to; ++gx) {
    for (int row = 0; row < cells_; ++row) {
      reset(static_cast<std::size_t>(row) * cells_ + static_cast<std::size_t>(wrap(gx)));
    }
  }
  // Rows that leave, skipping the columns already reset.
  const int y_from = dy > 0 ? origin_.y : target.y + cells_;
  const int y_to = dy > 0 ? target.y : origin_.y + cells_;
  for (int gy = y_from; gy < y_to; ++gy) {
    for (int gx = origin_.x; gx < origin_.x + cells_; ++gx) {
      if (gx >= x_from && gx < x_to) continue;
      reset(static_cast<std::size_t>(wrap(gy)) * cells_ + static_cast<std::size_t>(wrap(gx)));
    }
  }
  origin_ = target;
  origin_col_ = wrap(origin_.x);
  origin_row_ = wrap(origin_.y);
  return true;
}

}  // namespace crossbench::mapping
