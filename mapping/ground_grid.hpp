#pragma once
// A fine 2.5D grid of the ground round the robot, in the SLAM's local frame: per cell the
// moments of the points that fell in it (count, sums and second moments about the cell's
// centre), in a window that scrolls with the robot without copying (GridWindow). A cell's
// local plane, its height through its own points and its slope fitted over the 3x3 cells
// about it, is what a scan's points are registered against (ground_refinement.hpp): the
// 0.5 m surfels keep a cell's mean and spread only, which on rough open ground fixes the
// horizontal position to 15 cm a scan (summary.json's slam.scan_fix), while the slopes
// inside the cells, point by point, fix it to about 2 cm (GroundFromTruth, below).
#include <Eigen/Core>

#include <vector>

#include "mapping/grid_window.hpp"
#include "mapping/surfel_map.hpp"

namespace crossbench::mapping {

struct GroundGridConfig {
  // Registered from their true poses (tools/bench/sequence_bench's GroundFromTruth), before
  // the fit took the range noise out, the sequence's scans ended along the track, on
  // average / RMS, at 0.05 m cells -38 / 48 mm,
  // 0.1 m -20 / 34, 0.2 m -6 / 16, 0.3 m -3 / 17, 0.5 m -1 / 29 (heading 0.23 deg RMS at
  // 0.2 m; the surfel registration's -31 / 48 mm, 1.04 deg). Finer cells hold too few points
  // for a slope against the range noise, which moves grazing returns along their beams.
  double resolution_m = 0.2;
  double size_m = 24.0;  // the window's side, centred on the robot
  // A cell forgets: past this many points its moments are scaled down before each new point,
  // so that what moved (a person walking by) or what drifted fades.
  double max_points = 100.0;
};

// A cell's plane: z = height + slope . (xy - centre), with the fit's residual variance.
struct GroundPlane {
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  double height = 0.0;
  Eigen::Vector2d slope = Eigen::Vector2d::Zero();
  double residual_variance = 0.0;
};

class GroundGrid {
 public:
  explicit GroundGrid(const GroundGridConfig& config = {});

  const GroundGridConfig& config() const { return config_; }
  // Moves the window so that `centre` (local frame, metres) is in its middle.
  void recentre(const Eigen::Vector2d& centre);
  // Returns in the local frame, with the scanner's range noise (one sigma); those outside the
  // window are skipped. The noise moves a return along its beam, and a grazing beam's point
  // lower as it moves out: fitted as it is, a cell seen from one place would slope down away
  // from it. So each cell also sums its returns' noise covariance, which the fit takes out.
  void insert(const std::vector<ScanBeam>& beams, double range_sigma_m);
  // The plane of the cell under (x, y): false where the cell holds fewer than 2 points or
  // its 3x3 neighbourhood too few to fit a slope. Fitted planes are cached until the next
  // insert.
  bool plane_at(double x, double y, GroundPlane& out) const;

 private:
  struct Moments {
    double n = 0.0;
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();  // of (x, y, z) less the cell centre's xy
    // xx, xy, yy, xz, yz, zz of the same
    Eigen::Matrix<double, 6, 1> second = Eigen::Matrix<double, 6, 1>::Zero();
    Eigen::Matrix<double, 6, 1> noise = Eigen::Matrix<double, 6, 1>::Zero();  // sigma^2 u u'
  };
  struct CachedPlane {
    unsigned version = 0;  // of the grid when fitted; 0 never
    bool valid = false;
    GroundPlane plane;
  };
  bool fit(CellIndex cell, GroundPlane& out) const;

  GroundGridConfig config_;
  GridWindow window_;
  std::vector<Moments> cells_;
  mutable std::vector<CachedPlane> cache_;
  unsigned version_ = 1;
};

}  // namespace crossbench::mapping
