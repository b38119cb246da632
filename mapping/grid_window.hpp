#pragma once
// A square window of cells onto the infinite grid of the map frame, stored as a circular
// buffer (grid_map's idea): moving the window re-labels storage instead of copying it, and
// only the rows and columns that scroll out are reset. A composite map is a window that
// never moves. Cells are addressed by their global integer index (gx, gy); cell (gx, gy)
// covers [gx * res, (gx + 1) * res) x [gy * res, (gy + 1) * res) in the map frame.
#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <functional>

namespace crossbench::mapping {

struct CellIndex {
  std::int32_t x = 0;
  std::int32_t y = 0;
  bool operator==(const CellIndex&) const = default;
};

class GridWindow {
 public:
  GridWindow() = default;
  // `cells` per side; the window starts centred on `centre` (map frame, metres).
  GridWindow(double resolution, int cells, const Eigen::Vector2d& centre);

  // Cells per side for a window of `size_m` (rounded up).
  static int cells_for(double size_m, double resolution_m) {
    return static_cast<int>(std::ceil(size_m / resolution_m - 1e-9));
  }

  double resolution() const { return resolution_; }
  int cells() const { return cells_; }
  std::size_t cell_count() const { return static_cast<std::size_t>(cells_) * cells_; }
  CellIndex origin() const { return origin_; }  // global index of the lower-left cell

  CellIndex cell_of(double x, double y) const {
    return {static_cast<std::int32_t>(std::floor(x * inverse_resolution_)),
            static_cast<std::int32_t>(std::floor(y * inverse_resolution_))};
  }
  Eigen::Vector2d centre_of(CellIndex c) const {
    return {(c.x + 0.5) * resolution_, (c.y + 0.5) * resolution_};
  }
  bool contains(CellIndex c) const {
    return static_cast<std::uint32_t>(c.x - origin_.x) < static_cast<std::uint32_t>(cells_) &&
           static_cast<std::uint32_t>(c.y - origin_.y) < static_cast<std::uint32_t>(cells_);
  }
  // Storage index of a contained cell: the origin's storage position plus the offset, wrapped
  // once (no modulo in the hot loops).
  std::size_t index(CellIndex c) const {
    int col = origin_col_ + (c.x - origin_.x), row = origin_row_ + (c.y - origin_.y);
    if (col >= cells_) col -= cells_;
    if (row >= cells_) row -= cells_;
    return static_cast<std::size_t>(row) * cells_ + static_cast<std::size_t>(col);
  }
  // Global index of the cell stored at `storage` (the inverse of index()).
  CellIndex cell_at_storage(std::size_t storage) const {
    const int col = static_cast<int>(storage % cells_), row = static_cast<int>(storage / cells_);
    int i = col - origin_col_, j = row - origin_row_;
    if (i < 0) i += cells_;
    if (j < 0) j += cells_;
    return {origin_.x + i, origin_.y + j};
  }
  // Global index of the cell at window position (column i, row j), 0 <= i, j < cells.
  CellIndex at(int i, int j) const { return {origin_.x + i, origin_.y + j}; }
  // index(at(i, j)) is storage_row(j) * cells() + storage_column(i), 0 <= i, j < cells.
  int storage_column(int i) const {
    const int col = origin_col_ + i;
    return col >= cells_ ? col - cells_ : col;
  }
  int storage_row(int j) const {
    const int row = origin_row_ + j;
    return row >= cells_ ? row - cells_ : row;
  }
  // f(i, j, index(at(i, j))) for every window position (column i, row j): row by row, each
  // row in two runs split where its storage row wraps, so that whole-grid passes need no
  // index() per cell.
  template <typename F>
  void for_each_position(F&& f) const {
    const int split = cells_ - origin_col_;
    for (int j = 0; j < cells_; ++j) {
      const std::size_t storage = static_cast<std::size_t>(storage_row(j)) * cells_;
      for (int i = 0; i < split; ++i) f(i, j, storage + static_cast<std::size_t>(origin_col_ + i));
      for (int i = split; i < cells_; ++i) f(i, j, storage + static_cast<std::size_t>(i - split));
    }
  }
  // Moves the window so that `centre` is in its middle cell; calls `reset(storage_index)` for
  // every cell that leaves (its storage is reused by a cell that enters). Returns whether the
  // window moved.
  bool move_to(const Eigen::Vector2d& centre, const std::function<void(std::size_t)>& reset) {
    return move_origin(origin_for(centre), reset);
  }
  // The same with the lower-left cell given, to keep two windows in step.
  bool move_origin(CellIndex target, const std::function<void(std::size_t)>& reset);

 private:
  int wrap(std::int32_t v) const {
    const int m = static_cast<int>(v % cells_);
    return m < 0 ? m + cells_ : m;
  }
  CellIndex origin_for(const Eigen::Vector2d& centre) const;

  double resolution_ = 0.05;
  double inverse_resolution_ = 20.0;
  int cells_ = 0;
  CellIndex origin_;
  int origin_col_ = 0, origin_row_ = 0;  // storage column and row of the origin cell
};

}  // namespace crossbench::mapping
