#include "mapping/mount_calibration.hpp"

#include <ceres/ceres.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <unordered_map>

namespace crossbench::mapping {
namespace {

constexpr double kNeighbourRadius = 0.12;  // [m]: beyond the largest doubling worth fixing
constexpr int kMinNeighbours = 8;
constexpr int kMaxNeighbours = 16;
// The plane's normal from a wider patch: from a few noisy returns it would tilt, and a turn
// moves points mostly along the surface, so a tilted normal turns that into a bias.
constexpr double kNormalRadius = 0.3;  // [m]
constexpr int kNormalPoints = 64;
constexpr double kMinRange = 1.2;  // [m]: nearer returns are mostly the robot itself
constexpr int kRounds = 8;
constexpr std::size_t kMaxQueries = 12000;

double mount_angle(const robot::LaserReturn& r, const MountGeometry& m) {
  return 2.0 * M_PI * m.rev_per_s * robot::to_seconds(r.stamp);
}

Eigen::Vector3d raw_point(const robot::LaserReturn& r) {
  const double ce = std::cos(r.elevation);
  return r.range *
         Eigen::Vector3d(ce * std::cos(r.azimuth), ce * std::sin(r.azimuth), std::sin(r.elevation));
}

// v turned by -delta about the unit axis k (Rodrigues), delta from the odd coefficients.
template <typename T>
Eigen::Matrix<T, 3, 1> undo(const Eigen::Vector3d& v, const Eigen::Vector3d& k, double phi,
                            const T* odd) {
  const T delta = odd[0] * std::sin(phi) + odd[1] * std::cos(phi);
  const T c = cos(-delta), s = sin(-delta);
  const Eigen::Matrix<T, 3, 1> vt = v.cast<T>();
  const Eigen::Matrix<T, 3, 1> kt = k.cast<T>();
  return vt * c + kt.cross(vt) * s + kt * (kt.dot(vt) * (T(1) - c));
}

// One return a against the plane of its neighbours from the other pass, along its normal.
// The neighbours come from a few consecutive lines, so their mean is corrected at their mean
// mount angle (the error is second order in the angles' spread).
struct PassResidual {
  Eigen::Vector3d a;
  double phi_a;
  Eigen::Vector3d b;  // mean of the neighbours, as reported
  double phi_b;
  Eigen::Vector3d normal;
  Eigen::Vector3d axis;
  template <typename T>
  bool operator()(const T* odd, T* residual) const {
    residual[0] = normal.cast<T>().dot(undo(a, axis, phi_a, odd) - undo(b, axis, phi_b, odd));
    return true;
  }
};

struct Point {
  Eigen::Vector3d raw;
  double phi;
};

std::int64_t cell_key(const Eigen::Vector3d& p) {
  const auto i = [](double v) {
    return static_cast<std::int64_t>(std::floor(v / kNormalRadius)) + (1 << 20);
  };
  return (i(p.z()) << 42) | (i(p.y()) << 21) | i(p.x());
}

// The two passes of one direction are half a turn apart.
bool other_pass(double phi_a, double phi_b) {
  return std::abs(std::remainder(phi_b - phi_a, 2.0 * M_PI)) > 0.5 * M_PI;
}

struct Match {
  std::size_t a;
  Eigen::Vector3d b_raw;  // the neighbours' mean, as reported
  double phi_b;           // their mean mount angle
  Eigen::Vector3d normal;
};

// Matches for the current estimate: each query return's nearest other-pass returns and the
// plane they make (flat enough: the smallest spread well under the next).
std::vector<Match> match(const std::vector<Point>& points, const std::vector<std::size_t>& queries,
                         const MountGeometry& mount, const double* odd) {
  std::vector<Eigen::Vector3d> corrected(points.size());
  std::unordered_map<std::int64_t, std::vector<std::size_t>> cells;
  for (std::size_t i = 0; i < points.size(); ++i) {
    corrected[i] = undo(points[i].raw, mount.axis, points[i].phi, odd);
    cells[cell_key(corrected[i])].push_back(i);
  }
  std::vector<Match> matches;
  std::vector<std::pair<double, std::size_t>> near;
  for (std::size_t q : queries) {
    const Eigen::Vector3d& a = corrected[q];
    near.clear();
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const auto it = cells.find(cell_key(a + kNormalRadius * Eigen::Vector3d(dx, dy, dz)));
          if (it == cells.end()) continue;
          for (std::size_t j : it->second) {
            if (!other_pass(points[q].phi, points[j].phi)) continue;
            const double d2 = (corrected[j] - a).squaredNorm();
            if (d2 < kNormalRadius * kNormalRadius) near.push_back({d2, j});
          }
        }
    const std::size_t n = std::min<std::size_t>(near.size(), kNormalPoints);
    std::partial_sort(near.begin(), near.begin() + n, near.end());
    std::size_t k = 0;  // the nearest, within kNeighbourRadius, for the mean
    while (k < std::min<std::size_t>(n, kMaxNeighbours) &&
           near[k].first < kNeighbourRadius * kNeighbourRadius)
      ++k;
    if (static_cast<int>(k) < kMinNeighbours || n < 2 * static_cast<std::size_t>(kMinNeighbours))
      continue;
    Match m;
    m.a = q;
    m.b_raw.setZero();
    const double phi0 = points[near[0].second].phi;
    double dphi = 0.0;
    for (std::size_t j = 0; j < k; ++j) {
      const std::size_t i = near[j].second;
      m.b_raw += points[i].raw;
      dphi += std::remainder(points[i].phi - phi0, 2.0 * M_PI);
    }
    m.b_raw /= static_cast<double>(k);
    m.phi_b = phi0 + dphi / static_cast<double>(k);
    Eigen::Vector3d patch_mean = Eigen::Vector3d::Zero();
    for (std::size_t j = 0; j < n; ++j) patch_mean += corrected[near[j].second];
    patch_mean /= static_cast<double>(n);
    Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
    for (std::size_t j = 0; j < n; ++j) {
      const Eigen::Vector3d d = corrected[near[j].second] - patch_mean;
      scatter += d * d.transpose();
    }
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(scatter);
    if (!(eig.eigenvalues()(0) < 0.2 * eig.eigenvalues()(1))) continue;  // not a plane
    m.normal = eig.eigenvectors().col(0);
    matches.push_back(std::move(m));
  }
  return matches;
}

double rms(const std::vector<Point>& points, const std::vector<Match>& matches,
           const MountGeometry& mount, const double* odd) {
  double sum = 0.0;
  for (const Match& m : matches) {
    const PassResidual r{points[m.a].raw, points[m.a].phi, m.b_raw, m.phi_b, m.normal, mount.axis};
    double e;
    r(odd, &e);
    sum += e * e;
  }
  return matches.empty() ? 0.0 : std::sqrt(sum / matches.size());
}

}  // namespace

MountCalibration calibrate_mount(const std::vector<robot::LaserReturn>& returns,
                                 const MountGeometry& geometry) {
  MountGeometry mount = geometry;
  mount.axis.normalize();
  std::vector<Point> points;
  double phi_min = 1e300, phi_max = -1e300;
  for (const auto& r : returns) {
    if (!(r.range > kMinRange)) continue;
    points.push_back({raw_point(r), mount_angle(r, mount)});
    phi_min = std::min(phi_min, points.back().phi);
    phi_max = std::max(phi_max, points.back().phi);
  }
  if (points.empty() || phi_max - phi_min < 2.0 * M_PI * 0.999)
    throw std::invalid_argument("mount calibration needs returns over at least one mount turn");
  // Queries spread evenly over the returns.
  std::vector<std::size_t> queries;
  const std::size_t stride = std::max<std::size_t>(1, points.size() / kMaxQueries);
  for (std::size_t i = 0; i < points.size(); i += stride) queries.push_back(i);

  MountCalibration result;
  double odd[2] = {0.0, 0.0};
  std::vector<Match> matches;
  for (int round = 0; round < kRounds; ++round) {
    matches = match(points, queries, mount, odd);
    if (matches.size() < 100)
      throw std::invalid_argument(
          "mount calibration: too few returns seen by both passes on a surface (" +
          std::to_string(matches.size()) + "); scan a scene with walls around the scanner");
    if (round == 0) {
      const double zero[2] = {0.0, 0.0};
      result.rms_before_m = rms(points, matches, mount, zero);
    }
    ceres::Problem problem;
    for (const Match& m : matches) {
      auto* residual = new PassResidual{points[m.a].raw, points[m.a].phi, m.b_raw,
                                        m.phi_b,         m.normal,        mount.axis};
      // Huber at 5 cm: a wrong match (an edge, a corner) must not pull the estimate.
      problem.AddResidualBlock(new ceres::AutoDiffCostFunction<PassResidual, 1, 2>(residual),
                               new ceres::HuberLoss(0.05), odd);
    }
    ceres::Solver::Options options;
    options.linear_solver_type = ceres::DENSE_QR;
    options.num_threads = 1;  // results never depend on the machine
    options.max_num_iterations = 20;
    ceres::Solver::Summary summary;
    const double previous[2] = {odd[0], odd[1]};
    ceres::Solve(options, &problem, &summary);
    result.iterations = round + 1;
    if (round == kRounds - 1 || std::hypot(odd[0] - previous[0], odd[1] - previous[1]) < 1e-6) {
      ceres::Covariance::Options covariance_options;
      ceres::Covariance covariance(covariance_options);
      std::vector<std::pair<const double*, const double*>> blocks{{odd, odd}};
      if (covariance.Compute(blocks, &problem)) {
        covariance.GetCovarianceBlock(odd, odd, result.covariance.data());
        // Ceres assumes residuals of unit variance; these are metres: scale by their own.
        const double dof = std::max<double>(1.0, static_cast<double>(matches.size()) - 2.0);
        result.covariance *= 2.0 * summary.final_cost / dof;
      }
      break;
    }
  }
  result.characteristic = {odd[0], odd[1], 0.0, 0.0};
  result.matches = matches.size();
  result.rms_after_m = rms(points, matches, mount, odd);
  return result;
}

Eigen::Vector3d corrected_direction(const robot::LaserReturn& r, const MountGeometry& mount,
                                    const MountCharacteristic& c) {
  const double phi = mount_angle(r, mount);
  const double delta = c[0] * std::sin(phi) + c[1] * std::cos(phi) + c[2] * std::sin(2 * phi) +
                       c[3] * std::cos(2 * phi);
  const double ce = std::cos(r.elevation);
  const Eigen::Vector3d d(ce * std::cos(r.azimuth), ce * std::sin(r.azimuth),
                          std::sin(r.elevation));
  return Eigen::AngleAxisd(-delta, mount.axis.normalized()) * d;
}

}  // namespace crossbench::mapping
