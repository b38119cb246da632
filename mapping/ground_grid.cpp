#include "mapping/ground_grid.hpp"

#include <Eigen/Cholesky>

#include <cmath>
#include <stdexcept>

namespace crossbench::mapping {

namespace {

// A slope needs points spread over the neighbourhood both ways: at least this fraction of a
// cell, one sigma, along the xy spread's weaker axis.
constexpr double kMinSpreadCells = 0.3;
constexpr double kMinFitPoints = 6.0;

}  // namespace

GroundGrid::GroundGrid(const GroundGridConfig& config)
    : config_(config),
      window_(config.resolution_m, GridWindow::cells_for(config.size_m, config.resolution_m),
              Eigen::Vector2d::Zero()),
      cells_(window_.cell_count()),
      cache_(window_.cell_count()) {
  if (!(config.max_points >= 2.0))
    throw std::invalid_argument("ground grid: max_points must be at least 2");
}

void GroundGrid::recentre(const Eigen::Vector2d& centre) {
  if (window_.move_to(centre, [this](std::size_t i) { cells_[i] = Moments{}; })) ++version_;
}

void GroundGrid::insert(const std::vector<ScanBeam>& beams, double range_sigma_m) {
  const double variance = range_sigma_m * range_sigma_m;
  const double keep = (config_.max_points - 1.0) / config_.max_points;
  for (const ScanBeam& b : beams) {
    const Eigen::Vector3d& p = b.point;
    const CellIndex c = window_.cell_of(p.x(), p.y());
    if (!window_.contains(c)) continue;
    Moments& m = cells_[window_.index(c)];
    if (m.n >= config_.max_points) {
      m.n *= keep;
      m.sum *= keep;
      m.second *= keep;
      m.noise *= keep;
    }
    const Eigen::Vector2d centre = window_.centre_of(c);
    const double x = p.x() - centre.x(), y = p.y() - centre.y(), z = p.z();
    m.n += 1.0;
    m.sum += Eigen::Vector3d(x, y, z);
    m.second +=
        (Eigen::Matrix<double, 6, 1>() << x * x, x * y, y * y, x * z, y * z, z * z).finished();
    if (variance > 0.0) {
      const Eigen::Vector3d u = (b.point - b.origin).normalized();
      m.noise += variance * (Eigen::Matrix<double, 6, 1>() << u.x() * u.x(), u.x() * u.y(),
                             u.y() * u.y(), u.x() * u.z(), u.y() * u.z(), u.z() * u.z())
                                .finished();
    }
  }
  ++version_;
}

bool GroundGrid::plane_at(double x, double y, GroundPlane& out) const {
  const CellIndex c = window_.cell_of(x, y);
  if (!window_.contains(c)) return false;
  CachedPlane& cached = cache_[window_.index(c)];
  if (cached.version != version_) {
    cached.version = version_;
    cached.valid = fit(c, cached.plane);
  }
  if (cached.valid) out = cached.plane;
  return cached.valid;
}

bool GroundGrid::fit(CellIndex cell, GroundPlane& out) const {
  const Moments& own = cells_[window_.index(cell)];
  if (own.n < 2.0) return false;
  // The 3x3 neighbourhood's moments about this cell's centre.
  double n = 0, sx = 0, sy = 0, sz = 0, xx = 0, xy = 0, yy = 0, xz = 0, yz = 0, zz = 0;
  const double res = window_.resolution();
  for (int j = -1; j <= 1; ++j) {
    for (int i = -1; i <= 1; ++i) {
      const CellIndex nb{cell.x + i, cell.y + j};
      if (!window_.contains(nb)) continue;
      const Moments& m = cells_[window_.index(nb)];
      if (m.n <= 0.0) continue;
      const double dx = i * res, dy = j * res;
      n += m.n;
      sx += m.sum.x() + m.n * dx;
      sy += m.sum.y() + m.n * dy;
      sz += m.sum.z();
      // Less the noise's own second moments: the fit is of the surface, not of its noise.
      xx += m.second[0] - m.noise[0] + 2 * dx * m.sum.x() + m.n * dx * dx;
      xy += m.second[1] - m.noise[1] + dx * m.sum.y() + dy * m.sum.x() + m.n * dx * dy;
      yy += m.second[2] - m.noise[2] + 2 * dy * m.sum.y() + m.n * dy * dy;
      xz += m.second[3] - m.noise[3] + dx * m.sum.z();
      yz += m.second[4] - m.noise[4] + dy * m.sum.z();
      zz += m.second[5] - m.noise[5];
    }
  }
  if (n < kMinFitPoints) return false;
  // The xy spread must hold a slope both ways.
  const double mx = sx / n, my = sy / n;
  Eigen::Matrix2d spread;
  spread << xx / n - mx * mx, xy / n - mx * my, xy / n - mx * my, yy / n - my * my;
  const double least = 0.5 * (spread.trace() - std::sqrt(std::pow(spread(0, 0) - spread(1, 1), 2) +
                                                         4 * spread(0, 1) * spread(0, 1)));
  if (least < std::pow(kMinSpreadCells * res, 2)) return false;
  // Least squares of z = a + b x + c y.
  Eigen::Matrix3d A;
  A << xx, xy, sx, xy, yy, sy, sx, sy, n;
  const Eigen::Vector3d rhs(xz, yz, sz);
  const Eigen::Vector3d theta = A.ldlt().solve(rhs);
  if (!theta.allFinite()) return false;
  const double sse = zz - theta.dot(rhs);
  out.centre = window_.centre_of(cell);
  out.slope = theta.head<2>();
  // The height through the cell's own points, at their centroid, carried along the slope.
  out.height = (own.sum.z() - out.slope.dot(own.sum.head<2>())) / own.n;
  out.residual_variance = std::max(sse, 0.0) / std::max(n - 3.0, 1.0);
  return true;
}

}  // namespace crossbench::mapping
