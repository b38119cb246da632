#pragma once
// The mapping paper's local multiresolution surfel map: `levels` cubic grids of 2R cells per
// axis around one centre, cell size doubling per level, orientation fixed to the map frame.
// A point goes into every level whose window holds it; each cell keeps a ring buffer of its
// latest points and the incremental mean and covariance of what the buffer holds (a surfel,
// valid from `min_surfel_points`). Like GridWindow, each level is a circular buffer over the
// infinite grid: recentring re-labels storage and copies no cell; the cells that left the
// window are emptied, so what left is forgotten. A coarser cell that lies wholly inside the
// finer level's window is skipped by surfels() and the registration (the finer one is used).
#include <Eigen/Core>

#include <cstdint>
#include <vector>

namespace crossbench::mapping {

struct SurfelMapConfig {
  int levels = 3;
  int half_cells = 16;             // R: each level is 2R cells per axis
  double finest_cell_m = 0.5;      // level 0; level l has cells of finest_cell_m * 2^l
  int max_points_per_cell = 1000;  // ring buffer; 0 keeps no points (statistics only)
  int min_surfel_points = 10;
  // Beam-based occupancy per level (log-odds), the mapping paper's values.
  float hit_log_odds = 0.85f;
  float miss_log_odds = -0.4f;
  float min_log_odds = -2.0f;  // reaching it removes the cell's points (the dynamic leaves)
  float max_log_odds = 3.5f;
};

// One return of a scan: where the beam started and where it ended, and its range noise.
struct ScanBeam {
  Eigen::Vector3d origin;
  Eigen::Vector3d point;
  double sigma_m = 0.0;
};

struct Surfel {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  int points = 0;
  double range_variance = 0.0;  // the mean sigma^2 of its returns' range noise, 0 if not given
  int level = 0;
  Eigen::Vector3i cell = Eigen::Vector3i::Zero();  // global index at its level
};

class SurfelMap {
 public:
  // Throws std::invalid_argument for impossible parameters.
  explicit SurfelMap(const SurfelMapConfig& config,
                     const Eigen::Vector3d& centre = Eigen::Vector3d::Zero());

  const SurfelMapConfig& config() const { return config_; }
  double cell_size(int level) const { return levels_[static_cast<std::size_t>(level)].size; }
  Eigen::Vector3i cell_of(int level, const Eigen::Vector3d& p) const;
  bool in_window(int level, const Eigen::Vector3i& cell) const;
  // Whether the finer level's window covers this cell whole (so it is skipped here).
  bool covered_by_finer(int level, const Eigen::Vector3i& cell) const;

  // Moves every level's window so that `centre` lies in its middle cell.
  void recentre(const Eigen::Vector3d& centre);
  void insert(const Eigen::Vector3d& p);
  // A laser return with its range noise: `beam` is the unit direction from the sensor and
  // `sigma_m` the range noise's standard deviation. The cell also sums the noise's own
  // covariance (sigma^2 beam beam^T), which surfel() takes out of the points' scatter: on
  // grazing beams that scatter lies along the beam, and left in it tilts the surfel's normal
  // towards the sensor (a 6 cm bias between a noisy and an exact UTM scan of the lab).
  void insert(const Eigen::Vector3d& p, const Eigen::Vector3d& beam, double sigma_m);

  // A whole 3D scan: every return's point is inserted (with its noise) and, at every level,
  // its cell gets a hit; every cell that a beam passes through before its end gets a miss,
  // unless the same scan hit it. A cell that reaches min_log_odds loses its points, so what
  // moved away leaves the map. Only cells that exist (were ever hit) keep log-odds: free
  // space costs nothing. (3D DDA, surfel_occupancy.cpp.)
  void insert_scan(const std::vector<ScanBeam>& beams);
  // The occupancy half of insert_scan alone (hits and misses, no points), for a scan whose
  // points are already in.
  void update_occupancy(const std::vector<ScanBeam>& beams);
  float log_odds(int level, const Eigen::Vector3i& cell) const;
  bool occupied(int level, const Eigen::Vector3i& cell) const {
    return log_odds(level, cell) > 0.f;
  }

  // The surfel of a cell, when the cell is in the window and holds enough points.
  bool surfel(int level, const Eigen::Vector3i& cell, Surfel& out) const;
  // Every valid surfel of one level, by default skipping the cells the finer level covers.
  std::vector<Surfel> surfels(int level, bool skip_covered = true) const;
  // Every valid surfel of the map, each at the finest level that holds it.
  std::vector<Surfel> all_surfels() const;

  // Points held by one cell (its ring buffer, oldest first not guaranteed).
  const std::vector<Eigen::Vector3f>* points(int level, const Eigen::Vector3i& cell) const;
  // Every point of the map, each from the finest level that holds it (for export).
  std::vector<Eigen::Vector3f> all_points() const;
  std::size_t cells_with_points(int level) const;

  // The same windows holding only the cells with a surfel, their statistics without points
  // and occupancy (max_points_per_cell 0): what a key view keeps for registration.
  SurfelMap statistics_copy() const;

 private:
  struct Cell {
    Eigen::Vector3i key = Eigen::Vector3i::Constant(INT32_MIN);
    // Sums relative to the cell centre, so that the covariance from incremental sums keeps
    // its precision far from the origin.
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    Eigen::Matrix3d sum_outer = Eigen::Matrix3d::Zero();
    Eigen::Matrix3d sum_noise = Eigen::Matrix3d::Zero();  // of sigma^2 beam beam^T
    int count = 0;
    float log_odds = 0.f;
    std::uint32_t next = 0;      // ring buffer write position once full
    std::uint32_t hit_scan = 0;  // the last scan that hit it (update_occupancy's count)
    std::vector<Eigen::Vector3f> points;
  };
  struct Level {
    double size = 0.0;
    double inverse_size = 0.0;
    Eigen::Vector3i origin = Eigen::Vector3i::Zero();  // global index of the window's lower corner
    Eigen::Vector3i origin_slot = Eigen::Vector3i::Zero();  // the origin's slot per axis
    std::vector<std::int32_t> slot;  // (2R)^3 storage slots -> index into cells, -1 when empty
    std::vector<Cell> cells;
  };

  // The storage slot of a cell in the level's window (no division: the window spans one
  // period of the wrap).
  static std::size_t slot_of(const Level& level, int side, const Eigen::Vector3i& cell) {
    std::size_t slot = 0;
    for (int a = 2; a >= 0; --a) {
      int s = cell[a] - level.origin[a] + level.origin_slot[a];
      if (s >= side) s -= side;
      slot = slot * static_cast<std::size_t>(side) + static_cast<std::size_t>(s);
    }
    return slot;
  }
  Cell& claim(int level, const Eigen::Vector3i& key);  // the cell, created or reset if stale
  void traverse_misses(int level, const Eigen::Vector3d& from, const Eigen::Vector3d& to);
  const Cell* find(int level, const Eigen::Vector3i& cell) const;
  Eigen::Vector3d centre_of(int level, const Eigen::Vector3i& cell) const;
  void reset(Cell& cell, const Eigen::Vector3i& key);
  void add(Cell& cell, const Eigen::Vector3d& centre, const Eigen::Vector3f& p,
           const Eigen::Matrix3d& noise);

  SurfelMapConfig config_;
  int side_ = 0;  // 2R
  std::vector<Level> levels_;
  std::uint32_t scans_ = 0;  // update_occupancy calls, which stamp the cells they hit
};

}  // namespace crossbench::mapping
